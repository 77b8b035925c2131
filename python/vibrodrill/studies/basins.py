"""Basins of attraction: which attractor the drill settles on from each initial state of a grid.

Every cell of a grid over two components of the initial state ``(x1, x2, x1', x2')`` is simulated (in parallel
through :func:`vibrodrill._support.parallel.parallel_map`) and its settled tail read exactly as a sweep point is read
(``sweeps`` reduces it: the one classifier ``analysis.classify``, the one period detector
``analysis.signal.detect_period``). Cells are then grouped into attractors: the same regime, the same period on
the Poincare section and the same section points. Motion with impacts is read on the section of
:mod:`vibrodrill.studies.orbits` (the striker's first touch of the bit, ``z = (x1, x1', x2')``); motion without
impacts on the sweep's ``stick_x1`` section (``x1`` at each stick end, or at each upward zero crossing of ``x1'``).

>>> import vibrodrill as vd
>>> b = vd.basins(vd.Params(), {"x1'": (-1.5, 0.0), "x2": (-0.05, 0.05)}, resolution=10)   # doctest: +SKIP
>>> b.table()                                                                                 # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import functools
import math
import threading
import time
import warnings
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._support.checks import check_range, check_resolution, positive_real, require, to_state
from .._support.display import html_repr, short_repr, text
from .._support.frozen import ReadOnlyArrays
from .._support.parallel import ProgressArg, check_workers, parallel_map
from ..analysis.measures import section_period
from ..core.params import Params
from .orbits import first_touches
from .sweep import (
    PERIOD_RTOL,
    PERIOD_WINDOW,
    POINT_BYTES,
    POINT_FAILURES,
    TAIL_SAMPLE_INTERVAL,
    PointTask,
    check_solver,
    check_tail,
    error_text,
    reduce_point,
    simulate_point,
)

#: The components of the state a basin's axes can be, in the state's order ``y = (x1, x2, x1', x2')``
#: (relative to the drive: the bit's absolute velocity is ``x1' + v``).
STATE_COMPONENTS: tuple[str, ...] = ("x1", "x2", "x1'", "x2'")
#: Two cells reach the same periodic attractor when their section points agree to this fraction of the scale
#: ``v`` (velocities) or ``v / omega1`` (displacements): ten times the sweep's periodicity tolerance
#: (``sweeps.PERIOD_RTOL``), so an orbit still converging at the end of one run matches the same orbit reached
#: sooner from another cell.
MATCH_RTOL = 10 * PERIOD_RTOL
#: Regimes without a section point to tell one attractor from another: each forms one attractor of the map.
SECTIONLESS: tuple[str, ...] = ("irregular", "quasi_periodic", "chaotic", "unsettled", "failed")
#: Label of a cell that failed (its run raised) or was not reached (Ctrl-C).
NO_LABEL = -1


@dataclass(frozen=True, eq=False)
class Attractor(ReadOnlyArrays):
    """One attractor of a basin map (read-only arrays).

    Attributes
    ----------
    label : int
        Its label in ``Basins.labels`` (0 the largest basin).
    regime : str
        Its regime (``analysis.REGIMES``).
    period : int
        Points per period on its section (0: none repeats up to ``sweeps.PERIOD_MAX``, as for irregular motion).
    section_kind : {"contact", "stick_x1", "none"}
        ``"contact"``: ``section`` holds first-touch points ``(x1, x1', x2')`` [m, m/s, m/s] (the section of
        ``limit_cycle``); ``"stick_x1"``: the bit's ``x1`` [m] at each stick end (or upward zero crossing of
        ``x1'``); ``"none"``: no section (steady sliding, irregular motion, a failed run).
    section : ndarray, shape (period, 3), (period, 1) or (0, 0)
        The section points of one period, sorted by their first velocity component (contact) or value.
    share : float
        Fraction of the grid's computed cells in its basin [-].
    cells : int
        Number of cells in its basin.
    y0 : ndarray, shape (4,)
        The initial state of one cell of its basin (the first in grid order): re-simulate it to see the attractor.
    """

    label: int
    regime: str
    period: int
    section_kind: str
    section: np.ndarray
    share: float
    cells: int
    y0: np.ndarray

    __repr__ = short_repr
    _repr_html_ = html_repr

    @property
    def description(self) -> str:
        """``"periodic vibro impact, period 1 (62 %)"``: what a legend says."""
        period = f", period {self.period}" if self.period > 0 else ""
        return f"{self.regime.replace('_', ' ')}{period} ({100 * self.share:.0f} %)"


@dataclass(frozen=True)
class _CellTask:
    index: int
    params: Params
    y0: tuple[float, ...]
    t_end: float
    t_settle: float
    sample_interval: float
    solver: tuple[tuple[str, Any], ...]
    lyapunov: bool = False


@dataclass(frozen=True)
class _CellOutcome:
    index: int
    regime: str
    period: int
    section_kind: str
    section: np.ndarray
    error: str
    #: The last first touch of the tail ``(x1, x1', x2')`` [m, m/s, m/s] (empty without one): where shooting
    #: for a periodic orbit starts from (:mod:`vibrodrill.census`).
    z_last: np.ndarray = dataclasses.field(default_factory=lambda: np.empty(0))


def _sorted_section(points: np.ndarray) -> np.ndarray:
    """The points of one period in a canonical order (by their velocity, else their value), so that two cells on
    the same orbit, reached at different phases, give the same array."""
    key = points[:, 1] if points.shape[1] == 3 else points[:, 0]
    return points[np.argsort(key, kind="stable")]


def _joint_period(z: np.ndarray, p: Params) -> int:
    """The period (in returns) of the section points ``z`` (rows ``(x1, x1', x2')`` at successive first touches):
    the least common multiple of its columns' periods (0 when one does not repeat), since all three must repeat."""
    scales = (p.v / p.omega1, p.v, p.v)
    periods = [section_period(z[:, j], PERIOD_RTOL * s) for j, s in enumerate(scales)]
    return 0 if min(periods) == 0 else math.lcm(*periods)


def _evaluate_cell(task: _CellTask, cancel: threading.Event | None = None) -> _CellOutcome:
    """Simulate one cell and read its attractor (picklable in and out; failures recorded, Ctrl-C propagates)."""
    p = task.params
    try:
        point = PointTask(task.index, p, task.t_end, task.t_settle, task.sample_interval, PERIOD_WINDOW, task.y0,
                           task.solver, (), task.lyapunov)
        r = simulate_point(point, cancel)
        o = reduce_point(point, r)
    except KeyboardInterrupt:
        raise
    except POINT_FAILURES as e:
        return _CellOutcome(task.index, "failed", 0, "none", np.empty((0, 0)), error_text(e))
    touches = first_touches(r, p)
    touches = touches[r.events.t[touches] >= task.t_settle][-PERIOD_WINDOW:]
    z = r.events.state[touches][:, [0, 2, 3]]
    z_last = z[-1].copy() if touches.size else np.empty(0)
    if o.regime in SECTIONLESS:
        return _CellOutcome(task.index, o.regime, 0, "none", np.empty((0, 0)), "", z_last)
    if touches.size:
        q = _joint_period(z, p)
        if q == 0 or z.shape[0] < q:
            return _CellOutcome(task.index, o.regime, 0, "none", np.empty((0, 0)), "", z_last)
        return _CellOutcome(task.index, o.regime, q, "contact", _sorted_section(z[-q:]), "", z_last)
    x1 = o.sections["stick_x1"]
    q = int(o.ints["section_period"])
    if q == 0 or x1.size < q:  # steady sliding: no section point to tell it by
        return _CellOutcome(task.index, o.regime, 0, "none", np.empty((0, 0)), "")
    return _CellOutcome(task.index, o.regime, q, "stick_x1", _sorted_section(x1[-q:].reshape(-1, 1)), "")


def _same(a: _CellOutcome, b: _CellOutcome, p: Params, rtol: float) -> bool:
    if (a.regime, a.period, a.section_kind) != (b.regime, b.period, b.section_kind):
        return False
    if a.section_kind == "none":
        return True
    scale = np.array([p.v / p.omega1, p.v, p.v]) if a.section_kind == "contact" else np.array([p.v / p.omega1])
    return bool(np.all(np.abs(a.section - b.section) <= rtol * scale))


@dataclass(frozen=True, eq=False, repr=False)
class Basins(ReadOnlyArrays):
    """The outcome of :func:`basins` (every array read-only).

    Attributes
    ----------
    params : Params
        The parameters of every run.
    axes : tuple of (str, str)
        The two varied components of the initial state (``STATE_COMPONENTS``): first along the grid's rows.
    values : tuple of (ndarray, ndarray)
        Their grid values [m or m/s].
    y0 : ndarray, shape (4,)
        The initial state's other components (the varied two are overwritten per cell).
    labels : ndarray of int, shape (n_0, n_1)
        The attractor reached from each cell (``Attractor.label``); ``NO_LABEL`` (-1) where the run failed or
        Ctrl-C stopped the map before it.
    regimes : ndarray of str, shape (n_0, n_1)
        Each cell's regime (``"failed"`` where the run raised, ``""`` where not reached).
    errors : ndarray of str, shape (n_0, n_1)
        The error of each failed cell (``"interrupted"`` where not reached, ``""`` where ok).
    attractors : tuple of Attractor
        The attractors found, by decreasing basin size.
    interrupted : bool
        Ctrl-C stopped the map; the finished cells are kept.
    settings : dict
        ``t_end``, ``t_settle``, ``sample_interval``, ``resolution``, ``match_rtol``, the solver options, the
        executor and workers.
    wall_time : float
        Elapsed time [s].
    """

    params: Params
    axes: tuple[str, str]
    values: tuple[np.ndarray, np.ndarray]
    y0: np.ndarray
    labels: np.ndarray
    regimes: np.ndarray
    errors: np.ndarray
    attractors: tuple[Attractor, ...]
    interrupted: bool
    settings: dict[str, Any]
    wall_time: float

    def __repr__(self) -> str:
        return (
            f"Basins(axes={self.axes}, shape={self.labels.shape}, attractors={len(self.attractors)}, "
            f"interrupted={self.interrupted}, wall_time={self.wall_time:.3g})"
        )

    _repr_html_ = html_repr

    def _display_rows(self) -> list[tuple[str, Any]]:
        return [("axes", self.axes), ("shape", self.labels.shape),
                ("attractors", text("; ".join(a.description for a in self.attractors) or "none")),
                ("failed cells", int(np.sum(self.errors != ""))), ("interrupted", self.interrupted),
                ("wall_time", text(f"{self.wall_time:.3g} s")), ("params", self.params)]

    def table(self) -> dict[str, np.ndarray]:
        """The attractors as columns: ``label``, ``regime``, ``period``, ``share``, ``cells``, ``section_kind`` and
        ``section`` (each attractor's section points flattened, as text)."""
        a = self.attractors
        return {
            "label": np.array([x.label for x in a], dtype=np.int64),
            "regime": np.array([x.regime for x in a], dtype="<U32"),
            "period": np.array([x.period for x in a], dtype=np.int64),
            "share": np.array([x.share for x in a], dtype=float),
            "cells": np.array([x.cells for x in a], dtype=np.int64),
            "section_kind": np.array([x.section_kind for x in a], dtype="<U8"),
            "section": np.array([" ".join(f"{v:.6g}" for v in x.section.ravel()) for x in a], dtype=str),
        }

    def initial_state(self, i: int, j: int) -> np.ndarray:
        """The initial state of cell ``(i, j)`` [m, m, m/s, m/s]."""
        y = np.array(self.y0, dtype=float)
        y[STATE_COMPONENTS.index(self.axes[0])] = self.values[0][i]
        y[STATE_COMPONENTS.index(self.axes[1])] = self.values[1][j]
        return y

    def identify(self, y0: Sequence[float] | np.ndarray) -> int:
        """Simulate from ``y0`` as every cell was and return the label of the attractor reached (``NO_LABEL`` if it
        is none of ``attractors``): a check of a cell, or the basin of any other initial state."""
        y = [float(v) for v in to_state("y0", y0, finite=True)]
        s = self.settings
        o = _evaluate_cell(_CellTask(0, self.params, tuple(y), s["t_end"], s["t_settle"], s["sample_interval"],
                                     tuple(sorted(s["solver"].items())), s["lyapunov"]))
        for a in self.attractors:
            ref = _CellOutcome(0, a.regime, a.period, a.section_kind, a.section, "")
            if not o.error and _same(o, ref, self.params, s["match_rtol"]):
                return a.label
        return NO_LABEL


def check_state_axes(axes: Any) -> dict[str, tuple[float, float]]:
    if not isinstance(axes, Mapping) or len(axes) != 2:
        raise ValueError(
            f"axes = {axes!r} is out of range: must be a dict of two state components -> (low, high), the "
            f"components among {list(STATE_COMPONENTS)}"
        )
    out: dict[str, tuple[float, float]] = {}
    for name, rng in axes.items():
        if name not in STATE_COMPONENTS:
            raise ValueError(f"axes key {name!r} is out of range: must be one of {list(STATE_COMPONENTS)}")
        out[name] = check_range(f"axes[{name!r}]", rng)
    return out


def basins(
    params: Params,
    axes: Mapping[str, tuple[float, float]],
    resolution: int | tuple[int, int] = 20,
    t_end: float = 60.0,
    *,
    y0: Sequence[float] | np.ndarray | None = None,
    t_settle: float | None = None,
    sample_interval: float = TAIL_SAMPLE_INTERVAL,
    match_rtol: float = MATCH_RTOL,
    lyapunov: bool = False,
    solver: Mapping[str, Any] | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg = None,
) -> Basins:
    """Basins of attraction over a grid of initial states: the attractor reached from each, and their table.

    Parameters
    ----------
    params : Params
        The parameters of every run.
    axes : dict of two str to (float, float)
        Two components of the initial state -> ``(low, high)``: ``"x1"``, ``"x2"`` [m], ``"x1'"``, ``"x2'"``
        [m/s], relative to the drive (``x1' = -v``: the bit at rest). The first varies along the grid's rows.
    resolution : int or (int, int)
        Values per axis, evenly spaced over each range, ends included (>= 2).
    t_end : float
        Simulated time of every cell [s] (> 0).
    y0 : array_like of 4 floats, optional
        The other components of the initial state (default zeros, the paper's launch).
    t_settle : float, optional
        Start of the tail the attractor is read on [s] (default ``t_end / 2``).
    sample_interval : float
        Sample spacing over the tail [s] (the sweep's default, 2 ms).
    match_rtol : float
        Section points of two cells on one attractor agree to this fraction of ``v`` (velocities) or
        ``v / omega1`` (displacements) (default ``MATCH_RTOL``, > 0).
    lyapunov : bool
        Also integrate the variational equations (as ``sweep(lyapunov=True)``), so that motion whose section does
        not repeat reads ``"chaotic"`` or ``"quasi_periodic"`` instead of ``"irregular"`` (default False: about
        twice the cost).
    solver : dict, optional
        Solver options of every run, as for :func:`vibrodrill.sweep`.
    executor, workers, progress
        Where the cells run and what is shown, as for :func:`vibrodrill.sweep`.

    Returns
    -------
    Basins

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        For a bad argument: the message names it, its value and the valid range (an axis that is not a state
        component, a range with ``low >= high``, a resolution below 2).

    Notes
    -----
    Periodic attractors are told apart by their period and section points (the first touch of the striker for
    motion with impacts, the bit's ``x1`` at each stick end without). Irregular motion (chaotic, quasi-periodic,
    or not settled within ``t_end``) has no section point to tell it by: the cells of each such regime
    (``SECTIONLESS``) form one attractor, as do all cells sliding steadily. A cell whose run raises is labelled
    ``NO_LABEL`` with its error.

    Ctrl-C stops the map cleanly, as it stops a sweep: the finished cells keep their labels, the others are
    ``NO_LABEL`` with error ``"interrupted"``, ``interrupted`` is True and a ``RuntimeWarning`` says how many
    cells were done.
    """
    wall_start = time.perf_counter()
    p = require("params", params, Params)
    ranges = check_state_axes(axes)
    names: tuple[str, str] = tuple(ranges)  # type: ignore[assignment]
    n0, n1 = check_resolution(resolution, POINT_BYTES)
    t_end_f, t_settle_f, dt = check_tail(t_end, t_settle, sample_interval)
    rtol = positive_real("match_rtol", match_rtol)
    if not isinstance(lyapunov, bool):
        raise ValueError(f"lyapunov = {lyapunov!r} is out of range: must be True or False")
    base_y = np.zeros(4) if y0 is None else to_state("y0", y0, finite=True)
    solver_d, _ = check_solver(solver, p)
    solver_items = tuple(sorted(solver_d.items()))
    check_workers(executor, workers)

    v0 = np.linspace(*ranges[names[0]], n0)
    v1 = np.linspace(*ranges[names[1]], n1)
    tasks = [_CellTask(k, p, y, t_end_f, t_settle_f, dt, solver_items, lyapunov)
             for k, y in enumerate(_initial_states(base_y, names, v0, v1))]
    in_process = executor is None or isinstance(executor, ThreadPoolExecutor)
    cancel = threading.Event() if in_process else None
    fn = _evaluate_cell if cancel is None else functools.partial(_evaluate_cell, cancel=cancel)
    mapped = parallel_map(fn, tasks, executor=executor, workers=workers, progress=progress, desc="basins",
                          unit="cells", failed=lambda o: bool(o.error), cancel=cancel)
    outcomes = mapped.results
    labels, attractors = _label(outcomes, group_outcomes(outcomes, p, rtol), tasks)
    regimes = np.array([("" if o is None else o.regime) for o in outcomes], dtype="<U32")
    errors = np.array([("interrupted" if o is None else o.error) for o in outcomes], dtype=str)
    if mapped.interrupted:
        done = sum(o is not None for o in outcomes)
        warnings.warn(f"basins interrupted: {done} of {len(tasks)} cells done, the others labelled {NO_LABEL} "
                      "with error 'interrupted'", RuntimeWarning, stacklevel=2)
    return Basins(
        params=p, axes=names, values=(v0, v1), y0=base_y, labels=labels.reshape(n0, n1),
        regimes=regimes.reshape(n0, n1), errors=errors.reshape(n0, n1), attractors=tuple(attractors),
        interrupted=mapped.interrupted,
        settings={"t_end": t_end_f, "t_settle": t_settle_f, "sample_interval": dt, "resolution": (n0, n1),
                  "match_rtol": rtol, "lyapunov": lyapunov, "solver": dict(solver_items),
                  "executor": mapped.executor, "workers": mapped.workers},
        wall_time=time.perf_counter() - wall_start,
    )


def _initial_states(base_y: np.ndarray, names: tuple[str, str], v0: np.ndarray,
                    v1: np.ndarray) -> list[tuple[float, ...]]:
    """The initial state of every cell, in grid order: ``base_y`` with the two axes' components set."""
    k0, k1 = STATE_COMPONENTS.index(names[0]), STATE_COMPONENTS.index(names[1])
    states = []
    for a in v0:
        for b in v1:
            y = base_y.copy()
            y[k0], y[k1] = a, b
            states.append(tuple(float(c) for c in y))
    return states


def group_outcomes(outcomes: Sequence[_CellOutcome | None], p: Params,
                   rtol: float) -> list[tuple[list[int], _CellOutcome]]:
    """The runs read the same way grouped into attractors, in order: the same regime, period and section points
    (``_same`` to ``rtol``); each group's indices and its first reading. Failed and missing runs are left out."""
    groups: list[tuple[list[int], _CellOutcome]] = []
    for k, o in enumerate(outcomes):
        if o is None or o.error:
            continue
        for members, ref in groups:
            if _same(o, ref, p, rtol):
                members.append(k)
                break
        else:
            groups.append(([k], o))
    return groups


def _label(outcomes: Sequence[_CellOutcome | None], groups: list[tuple[list[int], _CellOutcome]],
           tasks: Sequence[_CellTask]) -> tuple[np.ndarray, list[Attractor]]:
    """Each cell's label, the attractors by decreasing basin size (ties: the first in grid order)."""
    order = sorted(groups, key=lambda g: (-len(g[0]), g[0][0]))
    computed = sum(len(m) for m, _ in groups)
    labels = np.full(len(outcomes), NO_LABEL, dtype=np.int64)
    attractors = []
    for label, (members, ref) in enumerate(order):
        labels[members] = label
        attractors.append(Attractor(
            label=label, regime=ref.regime, period=ref.period, section_kind=ref.section_kind, section=ref.section,
            share=len(members) / computed, cells=len(members), y0=np.array(tasks[members[0]].y0),
        ))
    return labels, attractors


__all__ = ["MATCH_RTOL", "NO_LABEL", "SECTIONLESS", "STATE_COMPONENTS", "Attractor", "Basins", "basins"]
