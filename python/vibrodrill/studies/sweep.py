"""Parameter sweeps: many runs over a grid or a list of points, reduced to a tidy table of steady-state
measures and Poincare-section samples for bifurcation diagrams.

Each point is one ``simulate`` from the paper's launch (``y0 = 0`` unless given) to ``t_end``, sampled only
over the settled tail ``[t_settle, t_end]`` on a coarse grid, and immediately reduced to a few numbers and at
most ``n_section`` section values per section; the trajectory itself is dropped, so the result's size does
not grow with ``t_end``. Points fan out through :func:`vibrodrill._support.parallel.parallel_map`: threads by default
(the solver releases the GIL), or any ``concurrent.futures.Executor`` (a ``ProcessPoolExecutor``, a dask
``Client.get_executor()``); the table is the same for any executor and any number of workers, bit for bit,
because every point is computed by the same pure function of its parameters and results are stored by point
index. The axes and what ``beta`` holds follow the one rule of :meth:`Params.with_axes`.

>>> import vibrodrill as vd
>>> s = vd.sweep(vd.Params(), grid={"beta": [0.2, 0.3, 0.4]}, t_end=30.0)   # doctest: +SKIP
>>> s.column("regime"), s.column("frequency")                                # doctest: +SKIP
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import itertools
import math
import threading
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from .._core import IntegrationError
from .._support.checks import (
    check_work,
    count_at_least,
    finite_real,
    finite_reals,
    require,
    to_choice,
    to_flag,
    to_state,
    wrong_type,
)
from .._support.display import html_repr, text
from .._support.frozen import ReadOnlyArrays
from .._support.optional import optional_import
from .._support.parallel import Progress, ProgressArg, check_workers, parallel_map
from .._support.renamed import renamed_arguments
from ..analysis.measures import (
    PERIOD_MAX,
    PERIOD_RTOL,
    PERIOD_WINDOW,
    REGIMES,
    SETTLE_WINDOW,
    SPREAD_WINDOW,
    Sections,
    impacts,
    read_tail,
)
from ..analysis.signal import detect_period
from ..core.options import SolverOptions
from ..core.params import AXES, DEFAULT_HOLD, Hold, Params, check_axis_names, check_hold
from ..core.simulation import Result, simulate
from .lyapunov import LYAPUNOV_INTERVAL

#: Built-in metric columns, in table order. The first six come from ``summarize`` over the tail.
METRICS: tuple[str, ...] = (
    "frequency",
    "stick_fraction",
    "impacts_per_cycle",
    "striker_velocity_swing",
    "reversals_per_cycle",
    "cycles",
    "impact_energy",
    "impact_impulse",
    "tail_extension",
    "section_period",
    "lyapunov",
    "lyapunov_spread",
)
#: The integer ones among them (-1 where the point failed); the others are float (NaN where it failed).
INT_METRICS: tuple[str, ...] = ("cycles", "section_period")
FLOAT_METRICS: tuple[str, ...] = tuple(m for m in METRICS if m not in INT_METRICS)
#: Bool column: True where the ``stick_x1`` section holds ``x1`` at ``slip`` events (the bit sticks in the
#: tail), False where it holds ``x1`` at the upward zero crossings of ``x1'`` (or the point failed).
SECTION_AT_SLIP = "section_at_slip"
#: Bool column beside ``regime``: the striker's velocity has more maxima than the bit has cycles (the paper's
#: beta = 0.1 case), a descriptor of the curves within a period, not a regime (``Summary.striker_extra_oscillation``).
EXTRA_OSCILLATION = "extra_oscillation"
#: Poincare sections kept per point.
SECTIONS: tuple[str, ...] = ("impact_velocity", "stick_x1")

#: Default spacing of a sweep point's tail samples [s]: about 100 samples per stick-slip cycle of the paper's case,
#: enough for the tail's reduction to metrics and sections. Not ``simulation.DEFAULT_SAMPLE_INTERVAL`` (1 ms), the
#: spacing of a whole trajectory that ``simulate`` returns for plotting when it is given no ``t_eval``.
TAIL_SAMPLE_INTERVAL = 2e-3
#: Default number of section values kept per point and section (the last ones of the tail).
DEFAULT_N_SECTION = 100

#: Orders in which a warm-started sweep walks each line of the grid's last axis: increasing values, decreasing
#: values, or both (the table then holds both, the ``"down"`` columns suffixed ``DOWN_SUFFIX``).
DIRECTIONS: tuple[str, ...] = ("up", "down", "both")
#: Suffix of the columns and sections of the decreasing walk when ``direction="both"``.
DOWN_SUFFIX = "_down"
#: Bool column with ``direction="both"``: True where both walks are ok and their regimes differ. The section period
#: is left out: over a warm point's short tail a slowly decaying transient can read as period 2 or more.
DIRECTIONS_DIFFER = "directions_differ"
#: Default longest settling run of a warm point, as a fraction of ``t_end``.
DEFAULT_T_WARM_FRACTION = 0.1
#: A warm point settles in this many equal pieces, checking its section after each.
SETTLE_CHUNKS = 3
#: Default short tail of a warm point, as a fraction of the cold tail ``t_end - t_settle``.
DEFAULT_WARM_TAIL_FRACTION = 1 / 6

#: Estimated bookkeeping of one sweep point [bytes] (``_support.checks.check_work``): measured 660 bytes for its
#: axis values, ``Params`` and task before the runs; its outcome's columns and two sections of 100 values add
#: about 3 kB.
POINT_BYTES = 4000
_SOLVER_KEYS = ("method", "rtol", "atol", "max_step", "max_steps", "max_events", "detect_grazing")
_RESERVED = set(AXES) | set(METRICS) | {SECTION_AT_SLIP, EXTRA_OSCILLATION, "regime", "ok", "error", DIRECTIONS_DIFFER}
POINT_FAILURES = (ValueError, ArithmeticError, IntegrationError)

MetricFn = Callable[[Result], float]


@dataclass(frozen=True, eq=False, repr=False)
class SweepResult(ReadOnlyArrays):
    """The outcome of ``sweep``: one row per point, in point order (every array read-only, also after pickling).

    Attributes
    ----------
    axes : tuple of str
        Swept parameter names (``Params`` fields, ``beta`` or ``frequency_ratio``).
    table : dict of str to ndarray
        Tidy table, every column of length ``len(self)``: the axis values; the metrics ``frequency``
        [rad/s], ``stick_fraction`` [-], ``impacts_per_cycle`` [-], ``striker_velocity_swing`` [m/s],
        ``reversals_per_cycle`` [-] (all from ``summarize`` over the tail), ``impact_energy`` [J] (mean
        striker kinetic energy ``m2 x2'^2 / 2`` at first touch), ``impact_impulse`` [N s] (mean integral of
        the contact force over one contact, ``analysis.contact_impulses``), ``cycles`` (int),
        ``section_period`` (int: smallest ``q`` with the ``stick_x1`` section repeating every ``q`` samples, 0 if
        none up to ``PERIOD_MAX``),
        ``tail_extension`` [s] (how much the tail was extended before its sections settled, see ``sweep``),
        ``section_at_slip`` (bool: which definition the ``stick_x1`` section used), ``extra_oscillation`` (bool:
        the striker's velocity has more maxima than the bit has cycles, a descriptor beside the regime), then the
        user metrics; ``regime`` (str, one of ``REGIMES``); ``ok`` (bool); ``error`` (str, ``""`` when ok).
        Float metrics are NaN, integer ones -1 and ``regime`` ``""`` where ``ok`` is False.
    sections : dict of str to tuple of ndarray
        Per point, the Poincare-section samples over the tail (at most ``n_section``, the last ones):
        ``"impact_velocity"``, the absolute bit velocity ``x1' + v`` [m/s] at each ``contact_on`` event;
        ``"stick_x1"``, the relative bit displacement ``x1`` [m] at each ``slip`` event (end of a stick) or,
        when the tail has none, at each upward zero crossing of ``x1'``. Empty arrays where not ok.
    params : tuple of Params or None
        The parameters of each point (None where they were invalid).
    shape : tuple of int or None
        Grid shape (one entry per axis, last axis fastest) for a ``grid`` sweep; None for ``points``.
    metric_names : tuple of str
        Every metric column (built-in and user), in table order.
    interrupted : bool
        True when a ``KeyboardInterrupt`` stopped the sweep; the unfinished points then have
        ``ok = False`` and ``error = "interrupted"``.
    settings : dict
        ``t_end``, ``t_settle``, ``sample_interval``, ``n_section``, ``y0``, the solver options, the base
        parameters, what a ``beta`` axis holds (``hold``), the executor kind and the number of workers, the
        section reading's constants and ``settle_cap``.
    wall_time : float
        Elapsed time of the sweep [s].
    """

    axes: tuple[str, ...]
    table: dict[str, np.ndarray]
    sections: dict[str, tuple[np.ndarray, ...]]
    params: tuple[Params | None, ...]
    shape: tuple[int, ...] | None
    metric_names: tuple[str, ...]
    interrupted: bool
    settings: dict[str, Any]
    wall_time: float

    def __len__(self) -> int:
        return len(self.params)

    def __repr__(self) -> str:
        return (
            f"SweepResult(axes={self.axes}, points={len(self)}, ok={int(np.sum(self.table['ok']))}, "
            f"shape={self.shape}, metrics={self.metric_names}, interrupted={self.interrupted}, "
            f"wall_time={self.wall_time:.3g})"
        )

    _repr_html_ = html_repr

    def _display_rows(self) -> list[tuple[str, Any]]:
        regimes, counts = np.unique(self.table["regime"][self.table["ok"]], return_counts=True)
        return [("axes", text(", ".join(f"{a} {np.min(self.table[a]):.6g} to {np.max(self.table[a]):.6g}"
                                        for a in self.axes) if len(self) else "none")),
                ("points", len(self)), ("ok", int(np.sum(self.table["ok"]))), ("shape", self.shape),
                ("regimes", text(", ".join(f"{r} {c}" for r, c in zip(regimes.tolist(), counts.tolist())) or "none")),
                ("t_end", self.settings.get("t_end")), ("interrupted", self.interrupted),
                ("wall_time", text(f"{self.wall_time:.3g} s"))]

    def to_xarray(self) -> Any:
        """The table as an ``xarray.Dataset``: a grid sweep over its axes as dimensions (the grid's values as
        coordinates), a sweep of explicit points over the dimension ``point``; the settings (and the base
        parameters, as JSON) as attributes. Sections are not included.

        Needs xarray (``pip install 'vibrodrill[xarray]'``).

        Examples
        --------
        >>> import vibrodrill as vd
        >>> s = vd.sweep(vd.Params(), grid={"v_cr": [1.5, 2.0], "gap": [0.02, 0.03, 0.04]}, t_end=2.0,
        ...              progress=False)
        >>> s.to_xarray()["frequency"].dims
        ('v_cr', 'gap')
        """
        from .._support.export import sweep_to_xarray

        return sweep_to_xarray(self)

    def column(self, name: str) -> np.ndarray:
        """One column of the table (read-only array of length ``len(self)``)."""
        to_choice("name", name, list(self.table))
        return self.table[name]

    def section(self, name: str) -> tuple[np.ndarray, ...]:
        """The per-point samples of one Poincare section (``"impact_velocity"`` or ``"stick_x1"``)."""
        to_choice("section", name, list(self.sections))
        return self.sections[name]

    def as_grid(self, name: str) -> np.ndarray:
        """A column reshaped to the grid (``shape``), first axis slowest; only for ``grid`` sweeps."""
        if self.shape is None:
            raise ValueError("as_grid needs a grid sweep: this one was given explicit points (shape is None)")
        return self.column(name).reshape(self.shape)

    @property
    def ok(self) -> np.ndarray:
        """The ``ok`` column."""
        return self.table["ok"]

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (one row per point; sections not included)."""
        pd = optional_import("pandas", "SweepResult.to_pandas")
        return pd.DataFrame({k: np.asarray(v) for k, v in self.table.items()})

    def to_csv(self, path: str | Path) -> None:
        """The table as CSV, one row per point (floats in full precision, bools as ``true``/``false``)."""
        write_table_csv(path, self.table)


def write_table_csv(path: str | Path, table: Mapping[str, np.ndarray]) -> None:
    """Columns of equal length as CSV, one row each (floats in full precision, bools as ``true``/``false``)."""
    names = list(table)
    rows = len(table[names[0]]) if names else 0
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for i in range(rows):
            w.writerow([_csv_cell(table[n][i]) for n in names])


def _csv_cell(x: Any) -> str:
    if isinstance(x, (np.bool_, bool)):
        return "true" if x else "false"
    if isinstance(x, (np.floating, float)):
        return repr(float(x))
    return str(x)


# --------------------------------------------------------------------------------------------------------
# One point: a module-level pure function of a picklable task, so process pools and dask can run it.


@dataclass(frozen=True)
class PointTask:
    index: int
    params: Params
    t_end: float
    t_settle: float
    sample_interval: float
    n_section: int
    y0: tuple[float, ...] | None
    solver: tuple[tuple[str, Any], ...]
    metrics: tuple[tuple[str, MetricFn], ...]
    #: Integrate the variational equations with Benettin's QR steps (the ``lyapunov`` column).
    lyapunov: bool = False
    #: The most simulated time a tail whose sections have not settled is extended by [s] (0: read it as it is).
    settle_cap: float = 0.0


@dataclass(frozen=True)
class PointOutcome:
    index: int
    floats: dict[str, float]
    ints: dict[str, int]
    at_slip: bool
    regime: str
    sections: dict[str, np.ndarray]
    error: str
    #: The state at ``t_end`` (None where the point failed): where the next point of a warm line starts.
    y_end: tuple[float, ...] | None = None
    extra_oscillation: bool = False
    #: The last points of each section (``_recent``), read before the next piece of an extended tail; dropped
    #: once the point is finished.
    reading: Sections | None = None


def _failed(index: int, error: str, metric_names: Sequence[str]) -> PointOutcome:
    return PointOutcome(
        index=index,
        floats={name: math.nan for name in (*FLOAT_METRICS, *metric_names)},
        ints={name: -1 for name in INT_METRICS},
        at_slip=False,
        regime="",
        sections={name: np.empty(0) for name in SECTIONS},
        error=error,
    )


def _recent(sec: Sections) -> Sections:
    """The sections' last ``2 * SPREAD_WINDOW`` points: all that the reading of the next piece of a tail looks
    at."""
    n = 2 * SPREAD_WINDOW
    return dataclasses.replace(sec, impact_velocity=sec.impact_velocity[-n:], stick_x1=sec.stick_x1[-n:])


def error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def _tail_samples(t_end: float, t_settle: float, sample_interval: float) -> int:
    """How many samples a point takes over its tail ``[t_settle, t_end]``."""
    return math.floor((t_end - t_settle) / sample_interval + 1e-9) + 1


def simulate_point(task: PointTask, cancel: threading.Event | None = None) -> Result:
    """The run of one point: from ``task.y0`` to ``t_end``, sampled over the tail from ``t_settle``, with the
    variational equations and QR steps when ``task.lyapunov`` (the one way a point is run: sweeps and basins)."""
    n = _tail_samples(task.t_end, task.t_settle, task.sample_interval)
    t_eval = task.t_settle + task.sample_interval * np.arange(n)
    t_eval = t_eval[t_eval <= task.t_end]
    solver = dict(task.solver)
    if task.lyapunov:
        solver.update(variational=True, lyapunov_interval=LYAPUNOV_INTERVAL)
    return simulate(task.params, t_end=task.t_end, y0=task.y0, t_eval=t_eval, cancel=cancel, **solver)


def _evaluate_point(task: PointTask, cancel: threading.Event | None = None) -> PointOutcome:
    """Run one point and reduce it to metrics and sections (picklable in and out).

    A ``ValueError``, an ``ArithmeticError`` or a ``vibrodrill.IntegrationError`` from the run or from a
    metric is recorded as a failed point; anything else (a bug, ``KeyboardInterrupt``) propagates. ``cancel``
    (threads only: an event does not cross to another process) stops the running simulate when the sweep is
    interrupted, with ``vibrodrill.Interrupted``.
    """
    return dataclasses.replace(_read(task, None, task.t_end - task.t_settle, cancel), reading=None)


def _read(task: PointTask, before: Sections | None, piece: float, cancel: threading.Event | None) -> PointOutcome:
    """Run ``task`` and read its tail; while its sections have not settled (regime ``"unsettled"``), extend the
    tail by runs of ``piece`` seconds from where the last one ended, each read with the sections before it, until
    they settle or ``task.settle_cap`` seconds have been added (the point then stays ``"unsettled"``). The table
    reads the last piece, with the time added in ``tail_extension``; the user metrics are called once, with the
    last piece's run. Failures as in :func:`_evaluate_point`."""
    added = 0.0
    bare = dataclasses.replace(task, metrics=())
    try:
        r = simulate_point(bare, cancel)
        o = reduce_point(bare, r, before)
        while o.regime == "unsettled" and added + piece <= task.settle_cap * (1 + 1e-12):
            bare = dataclasses.replace(bare, y0=o.y_end, t_end=piece, t_settle=0.0)
            r = simulate_point(bare, cancel)
            o = reduce_point(bare, r, o.reading)
            added += piece
        user = {name: float(fn(r)) for name, fn in task.metrics}
    except KeyboardInterrupt:
        raise  # Ctrl-C (or the sweep's cancel) stops the sweep: the point is not finished, not failed
    except POINT_FAILURES as e:
        return _failed(task.index, error_text(e), [name for name, _ in task.metrics])
    return dataclasses.replace(o, index=task.index, floats={**o.floats, **user, "tail_extension": added})


@dataclass(frozen=True)
class _LineTask:
    """One line of a warm-started sweep: its points in run order, the first from ``y0`` over ``t_end``, each next
    one from the previous one's final state (see :func:`_warm_point`)."""

    key: str
    points: tuple[PointTask, ...]
    t_warm: float
    warm_tail: float
    full_tail: float
    stop_when_periodic: bool
    confirm_irregular: bool


def _settled_section(r: Result, p: Params) -> tuple[np.ndarray, float]:
    """The event-log section a warm point's settling watches, and its tolerance: ``x1`` at ``slip`` events where
    the bit sticks, else the bit velocity at ``contact_on``; empty where the run has neither."""
    ev = r.events
    slip = ev.kind == "slip"
    if np.any(slip):
        return ev.state[slip, 0], PERIOD_RTOL * (p.v / p.omega1)
    on = ev.kind == "contact_on"
    return ev.state[on, 2] + p.v, PERIOD_RTOL * p.v


def _settle(point: PointTask, y_start: tuple[float, ...], line: _LineTask,
            cancel: threading.Event | None) -> tuple[float, ...]:
    """The state after a warm point's settling run: ``t_warm`` from ``y_start``, in ``SETTLE_CHUNKS`` events-only
    pieces, stopped early (``stop_when_periodic``) once the last ``SETTLE_WINDOW`` values of the event section
    repeat to ``PERIOD_RTOL`` with a period of at most ``PERIOD_MAX``, or when a piece has no stick and no impact
    left to watch (the tail then judges the motion)."""
    solver = dict(point.solver)
    chunk = line.t_warm / SETTLE_CHUNKS
    y = y_start
    done = 0.0
    history = np.empty(0)
    for k in range(SETTLE_CHUNKS):
        c = line.t_warm - done if k == SETTLE_CHUNKS - 1 else chunk
        if c <= 0.0:
            break
        r = simulate(point.params, t_end=c, y0=y, t_eval=[], cancel=cancel, **solver)
        y = tuple(float(v) for v in r.y_end)
        done += c
        if not line.stop_when_periodic:
            continue
        values, atol = _settled_section(r, point.params)
        if values.size == 0:
            break
        history = np.concatenate([history, values])[-SETTLE_WINDOW:]
        if history.size == SETTLE_WINDOW and detect_period(
            history, rtol=0.0, atol=atol, max_period=PERIOD_MAX, min_repeats=1, min_comparisons=4
        ):
            break
    return y


def _warm_point(point: PointTask, y_start: tuple[float, ...], line: _LineTask,
                cancel: threading.Event | None) -> PointOutcome:
    """One warm point: settled from ``y_start`` (:func:`_settle`), then measured over the short tail
    ``warm_tail``; with ``confirm_irregular``, where its Poincare sections do not repeat there (``"irregular"``),
    the run goes on from where it stopped over a full cold-length tail ``t_end - t_settle``, so that irregular
    motion is judged on as long a tail as a cold point's."""
    try:
        y = _settle(point, y_start, line, cancel)
    except KeyboardInterrupt:
        raise
    except POINT_FAILURES as e:
        return _failed(point.index, error_text(e), [name for name, _ in point.metrics])
    first = _read(dataclasses.replace(point, y0=y, t_end=line.warm_tail, t_settle=0.0), None, line.warm_tail, cancel)
    if (not line.confirm_irregular or first.error or first.regime not in ("irregular", "quasi_periodic", "chaotic")
            or first.y_end is None):
        return first
    return _read(dataclasses.replace(point, y0=first.y_end, t_end=line.full_tail, t_settle=0.0), first.reading,
                 line.full_tail, cancel)


def _evaluate_line(
    task: _LineTask, cancel: threading.Event | None = None, sink: dict[tuple[str, int], PointOutcome] | None = None
) -> tuple[PointOutcome, ...]:
    """Run the points of a line in order, each warm from its predecessor's final state (a pure function of the
    line, so the table does not depend on the executor). A point after a failed one starts cold again, from
    ``y0`` over ``t_end``. Each finished point also lands in ``sink`` (threads only), so that a line cut short by
    Ctrl-C keeps the points it finished."""
    out: list[PointOutcome] = []
    y_prev: tuple[float, ...] | None = None
    for point in task.points:
        o = _evaluate_point(point, cancel) if y_prev is None else _warm_point(point, y_prev, task, cancel)
        o = dataclasses.replace(o, reading=None)  # read: only its numbers are kept (``POINT_BYTES``)
        if sink is not None:
            sink[(task.key, o.index)] = o
        out.append(o)
        y_prev = o.y_end
    return tuple(out)


def reduce_point(task: PointTask, r: Result, before: Sections | None = None) -> PointOutcome:
    """One point's run reduced to its metrics, its sections and its regime: ``read_tail`` over the tail (the one
    reading of the period and the regime, ``summarize``'s without the descriptors the table does not hold;
    ``before``: the sections of the piece of tail before this run), the blow energy and impulse, the user
    metrics."""
    s = read_tail(r, t_from=task.t_settle, before=before)
    sec = s.sections
    imp = impacts(r, t_from=task.t_settle)
    impulses = imp.impulse[np.isfinite(imp.t_off)]  # the contacts that ended before t_end
    floats = {
        "frequency": s.frequency,
        "stick_fraction": s.stick_fraction,
        "impacts_per_cycle": s.per_cycle(s.impacts),
        "striker_velocity_swing": s.striker_velocity_swing,
        "reversals_per_cycle": s.per_cycle(s.reversals),
        "impact_energy": float(np.mean(imp.energy)) if len(imp) else math.nan,
        "impact_impulse": float(np.mean(impulses)) if impulses.size else math.nan,
        "lyapunov": s.lyapunov,
        "lyapunov_spread": s.lyapunov_spread,
        "tail_extension": 0.0,
    }
    for name, fn in task.metrics:
        floats[name] = float(fn(r))
    n_sec = task.n_section
    return PointOutcome(
        index=task.index,
        floats=floats,
        ints={"cycles": int(s.cycles), "section_period": int(sec.period_x1)},
        at_slip=sec.at_slip,
        regime=s.regime,
        sections={name: np.array(getattr(sec, name)[max(getattr(sec, name).size - n_sec, 0) :]) for name in SECTIONS},
        error="",
        y_end=tuple(float(y) for y in r.y_end),
        extra_oscillation=s.striker_extra_oscillation,
        reading=_recent(sec),
    )


# --------------------------------------------------------------------------------------------------------
# Input checking and the points of a sweep.


def _grid_points(grid: Mapping[str, Any]) -> tuple[tuple[str, ...], list[dict[str, float]], tuple[int, ...]]:
    if not isinstance(grid, Mapping):
        raise wrong_type("grid", grid, "a non-empty dict axis name -> values")
    if not grid:
        raise ValueError(f"grid = {grid!r} is out of range: must be a non-empty dict axis name -> values")
    names = tuple(grid)
    check_axis_names(names, "grid")
    for name in names:
        raw = grid[name]
        if isinstance(raw, (str, bytes, Mapping, set, frozenset)) or not hasattr(raw, "__len__"):
            raise wrong_type(f"grid[{name!r}]", raw, "a 1-D sequence of numbers")
    lengths = [len(grid[name]) for name in names]
    check_work("grid", "{" + ", ".join(f"{k!r}: <{m} values>" for k, m in zip(names, lengths)) + "}",
               math.prod(lengths), POINT_BYTES, "points")
    columns: list[list[float]] = []
    for name in names:
        values = finite_reals(f"grid[{name!r}]", grid[name])
        if not values:
            raise ValueError(f"grid[{name!r}] = {grid[name]!r} is out of range: must hold at least one value")
        columns.append(values)
    points = [dict(zip(names, combo)) for combo in itertools.product(*columns)]
    return names, points, tuple(len(c) for c in columns)


def _explicit_points(points: Sequence[Mapping[str, Any]]) -> tuple[tuple[str, ...], list[dict[str, float]]]:
    if isinstance(points, (str, bytes, Mapping)) or not isinstance(points, Sequence) or len(points) == 0:
        raise ValueError(f"points = {points!r} is out of range: must be a non-empty list of dicts")
    check_work("points", f"<{len(points)} points>", len(points), POINT_BYTES, "points")
    first = points[0]
    if not isinstance(first, Mapping):
        raise wrong_type("points[0]", first, "a non-empty dict axis name -> value")
    if not first:
        raise ValueError(
            f"points[0] = {first!r} is out of range: must be a non-empty dict axis name -> value"
        )
    names = tuple(first)
    check_axis_names(names, "points")
    out: list[dict[str, float]] = []
    for i, pt in enumerate(points):
        if not isinstance(pt, Mapping):
            raise wrong_type(f"points[{i}]", pt, f"a dict with exactly the keys {list(names)}")
        if set(pt) != set(names):
            raise ValueError(
                f"points[{i}] = {pt!r} is out of range: must be a dict with exactly the keys {list(names)}"
            )
        out.append({name: finite_real(f"points[{i}][{name!r}]", pt[name]) for name in names})
    return names, out


def check_tail(t_end: float, t_settle: float | None, sample_interval: float) -> tuple[float, float, float]:
    """``(t_end, t_settle, sample_interval)`` checked [s]: ``t_settle`` (default ``t_end / 2``) in ``[0, t_end)``
    with a tail ``[t_settle, t_end]`` of at least 3 samples; the one rule of a run read over its tail."""
    t_end_f = finite_real("t_end", t_end)
    if t_end_f <= 0:
        raise ValueError(f"t_end = {t_end!r} is out of range: must be finite and > 0")
    dt = finite_real("sample_interval", sample_interval)
    if dt <= 0:
        raise ValueError(f"sample_interval = {sample_interval!r} is out of range: must be finite and > 0")
    t_settle_f = 0.5 * t_end_f if t_settle is None else finite_real("t_settle", t_settle)
    if not (0.0 <= t_settle_f < t_end_f):
        raise ValueError(f"t_settle = {t_settle!r} is out of range: must lie in [0, t_end = {t_end_f:g})")
    if t_end_f - t_settle_f < 2 * dt:
        raise ValueError(
            f"t_settle = {t_settle_f:g} is out of range: the tail [t_settle, t_end = {t_end_f:g}] must "
            f"hold at least 3 samples of sample_interval = {dt:g} s, so t_settle <= {t_end_f - 2 * dt:g}"
        )
    return t_end_f, t_settle_f, dt


def _check_y0(y0: Sequence[float] | np.ndarray | None) -> tuple[float, ...] | None:
    return None if y0 is None else tuple(float(v) for v in to_state("y0", y0, finite=True))


def check_solver(solver: Mapping[str, Any] | None, base: Params) -> tuple[dict[str, Any], _core.Options]:
    """The solver options every point passes to ``simulate``, checked once here through ``SolverOptions``
    (a bad value raises ``ValueError`` naming it), and the core's options they make. ``"auto"`` is resolved per
    point by ``simulate``, so it is checked as the method it picks for the base parameters."""
    if solver is not None and not isinstance(solver, Mapping):
        raise wrong_type("solver", solver, "a dict of solver options")
    solver_d = dict(solver or {})
    for key in solver_d:
        if key not in _SOLVER_KEYS:
            raise ValueError(f"solver key {key!r} is out of range: must be one of {list(_SOLVER_KEYS)}")
    return solver_d, SolverOptions(**solver_d).resolve(base)[0].to_core()


def _check_samples(t_end: float, t_settle: float, dt: float, core_options: _core.Options) -> None:
    """Refuse a tail whose samples per point exceed the core's ``max_samples``, before any point runs (each
    point would fail alike, after building its sample times)."""
    limit = core_options.max_samples
    n = _tail_samples(t_end, t_settle, dt)
    if n > limit:
        raise ValueError(
            f"sample_interval = {dt:g} is out of range: the tail [t_settle = {t_settle:g}, t_end = {t_end:g}] s "
            f"would take {n} samples per point ({_core.sample_bytes(float(n), core_options) / 2**20:.3g} MiB), "
            f"above max_samples = {limit}; raise sample_interval or t_settle"
        )


def _check_metrics(metrics: Mapping[str, MetricFn] | None) -> dict[str, MetricFn]:
    if metrics is not None and not isinstance(metrics, Mapping):
        raise wrong_type("metrics", metrics, "a dict name -> callable(Result) -> float")
    user = dict(metrics or {})
    for name, fn in user.items():
        if not isinstance(name, str) or not name or name in _RESERVED:
            raise ValueError(
                f"metrics name {name!r} is out of range: must be a non-empty str other than the built-in "
                f"columns {sorted(_RESERVED)}"
            )
        if not callable(fn):
            raise ValueError(f"metrics[{name!r}] = {fn!r} is out of range: must be callable(Result) -> float")
    return user


def _point_params(
    base: Params, axes: tuple[str, ...], values: list[dict[str, float]], hold: Hold, shape: tuple[int, ...] | None
) -> list[Params]:
    """The parameters of every point, checked before any run (as a NaN in the grid is).

    Raises
    ------
    ValueError
        For the first point whose axis values are out of range: the axis entry at fault (the one that fails on
        its own, else the point's whole set), its value, and the parameter's own message with the valid range.
    """
    out: list[Params] = []
    for i, v in enumerate(values):
        try:
            out.append(base.with_axes(v, hold))
        except ValueError as e:
            index = [int(j) for j in np.unravel_index(i, shape)] if shape is not None else None
            entries = [
                f"points[{i}][{name!r}] = {v[name]!r}" if index is None else f"grid[{name!r}][{index[k]}] = {v[name]!r}"
                for k, name in enumerate(axes)
            ]
            culprits = [k for k, name in enumerate(axes) if not _valid(base, {name: v[name]}, hold)]
            shown = culprits[:1] or range(len(axes))
            where = ", ".join(entries[k] for k in shown)
            verb = "is" if len(shown) == 1 else "are"
            raise ValueError(f"{where} {verb} out of range: {e}") from None
    return out


def _valid(base: Params, values: Mapping[str, float], hold: Hold) -> bool:
    try:
        base.with_axes(values, hold)
    except ValueError:
        return False
    return True


def point_params(base: Params, values: Mapping[str, float], hold: Hold = DEFAULT_HOLD) -> Params:
    """The parameters of one sweep point: ``base.with_axes(values, hold)`` (the one axis rule)."""
    return base.with_axes(values, hold)


def _table(
    axes: tuple[str, ...], values: list[dict[str, float]], final: list[PointOutcome], user_names: tuple[str, ...]
) -> tuple[dict[str, np.ndarray], dict[str, tuple[np.ndarray, ...]], tuple[str, ...]]:
    """The tidy table (read-only columns), the sections and the metric names, from the outcomes in point order."""
    table: dict[str, np.ndarray] = {}
    for name in axes:
        table[name] = np.array([v[name] for v in values], dtype=float)
    for name in METRICS:
        if name in INT_METRICS:
            table[name] = np.array([o.ints[name] for o in final], dtype=np.int64)
        else:
            table[name] = np.array([o.floats[name] for o in final], dtype=float)
    table[SECTION_AT_SLIP] = np.array([o.at_slip for o in final], dtype=bool)
    table[EXTRA_OSCILLATION] = np.array([o.extra_oscillation for o in final], dtype=bool)
    for name in user_names:
        table[name] = np.array([o.floats[name] for o in final], dtype=float)
    table["regime"] = np.array([o.regime for o in final], dtype="<U32")
    table["ok"] = np.array([not o.error for o in final], dtype=bool)
    table["error"] = np.array([o.error for o in final], dtype=str)
    for col in table.values():
        col.flags.writeable = False
    sections = {name: tuple(o.sections[name] for o in final) for name in SECTIONS}
    for arrays in sections.values():
        for a in arrays:
            a.flags.writeable = False
    metric_names = tuple(k for k in table if k not in axes and k not in ("regime", "ok", "error"))
    return table, sections, metric_names


def _with_down(
    table: dict[str, np.ndarray],
    sections: dict[str, tuple[np.ndarray, ...]],
    axes: tuple[str, ...],
    down_table: dict[str, np.ndarray],
    down_sections: dict[str, tuple[np.ndarray, ...]],
) -> tuple[dict[str, np.ndarray], dict[str, tuple[np.ndarray, ...]]]:
    """The ``"up"`` table and sections with the ``"down"`` ones beside them and the ``DIRECTIONS_DIFFER`` flag."""
    merged = dict(table)
    for name, col in down_table.items():
        if name not in axes:
            merged[name + DOWN_SUFFIX] = col
    both_ok = table["ok"] & down_table["ok"]
    differ = both_ok & (table["regime"] != down_table["regime"])
    differ.flags.writeable = False
    merged[DIRECTIONS_DIFFER] = differ
    merged_sections = dict(sections)
    for name, arrays in down_sections.items():
        merged_sections[name + DOWN_SUFFIX] = arrays
    return merged, merged_sections


def _run_points(
    tasks: list[PointTask],
    n: int,
    executor: Executor | None,
    workers: int | None,
    progress: ProgressArg,
    cancel: threading.Event | None,
) -> tuple[dict[str, dict[int, PointOutcome]], bool, str, int | None]:
    """Every point from ``y0`` over ``t_end``, fanned out point by point."""
    point = _evaluate_point if cancel is None else functools.partial(_evaluate_point, cancel=cancel)
    with Progress(n, progress, desc="sweep", unit="points") as bar:
        bar.update(n - len(tasks), n - len(tasks))
        mapped = parallel_map(
            point, tasks, executor=executor, workers=workers, progress=bar, failed=lambda o: bool(o.error),
            cancel=cancel,
        )
    found = {task.index: o for task, o in zip(tasks, mapped.results) if o is not None}
    return {"up": found}, mapped.interrupted, mapped.executor, mapped.workers


def _run_lines(
    tasks: list[PointTask],
    shape: tuple[int, ...],
    walks: tuple[str, ...],
    t_warm: float,
    warm_tail: float,
    full_tail: float,
    stop_when_periodic: bool,
    confirm_irregular: bool,
    executor: Executor | None,
    workers: int | None,
    progress: ProgressArg,
    cancel: threading.Event | None,
    in_process: bool,
) -> tuple[dict[str, dict[int, PointOutcome]], bool, str, int | None]:
    """The grid cut into lines along its last axis, each walked in order (per ``walks``), lines fanned out."""
    by_index = {t.index: t for t in tasks}
    n_last = shape[-1]
    lines: list[_LineTask] = []
    for walk in walks:
        for start in range(0, len(by_index), n_last):
            order = range(start, start + n_last)
            points = tuple(by_index[i] for i in (order if walk == "up" else reversed(order)))
            lines.append(
                _LineTask(walk, points, t_warm, warm_tail, full_tail, stop_when_periodic, confirm_irregular)
            )
    sink: dict[tuple[str, int], PointOutcome] | None = {} if in_process else None
    fn: Callable[[_LineTask], tuple[PointOutcome, ...]] = _evaluate_line
    if cancel is not None or sink is not None:
        fn = functools.partial(_evaluate_line, cancel=cancel, sink=sink)
    mapped = parallel_map(
        fn, lines, executor=executor, workers=workers, progress=progress, desc="sweep", unit="lines",
        failed=lambda outs: any(o.error for o in outs), cancel=cancel,
    )
    found: dict[str, dict[int, PointOutcome]] = {walk: {} for walk in walks}
    for (walk, i), o in (sink or {}).items():
        found[walk][i] = o
    for line, outs in zip(lines, mapped.results):
        for o in outs or ():
            found[line.key][o.index] = o
    return found, mapped.interrupted, mapped.executor, mapped.workers


# --------------------------------------------------------------------------------------------------------
# The sweep.


@renamed_arguments(base_params="params")
def sweep(
    params: Params | None = None,
    grid: Mapping[str, Sequence[float] | np.ndarray] | None = None,
    t_end: float = 60.0,
    metrics: Mapping[str, MetricFn] | None = None,
    points: Sequence[Mapping[str, float]] | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg = None,
    t_settle: float | None = None,
    n_section: int = DEFAULT_N_SECTION,
    *,
    sample_interval: float = TAIL_SAMPLE_INTERVAL,
    y0: Sequence[float] | np.ndarray | None = None,
    solver: Mapping[str, Any] | None = None,
    hold: Hold = DEFAULT_HOLD,
    warm_start: bool = False,
    t_warm: float | None = None,
    warm_tail: float | None = None,
    stop_when_periodic: bool = True,
    confirm_irregular: bool = False,
    direction: str = "up",
    lyapunov: bool = False,
    settle_cap: float | None = None,
) -> SweepResult:
    """Simulate many parameter points and reduce each to steady-state metrics and Poincare sections.

    Parameters
    ----------
    params : Params, optional
        Parameters shared by every point (default ``Params()``, the paper's case); each point overrides
        its axes.
    grid : dict of str to sequence of float, optional
        Axis name -> values; the points are the full cartesian product, first axis slowest (like
        ``itertools.product``). Names (``params.AXES``): any ``Params`` float field (``m1`` [kg], ``m2`` [kg],
        ``k1`` [N/m], ``k2`` [N/m], ``c2`` [N s/m], ``v`` [m/s], ``mu`` [-], ``g`` [m/s^2], ``v_cr`` [m/s],
        ``gap`` [m], ``k0`` [N/m], ``c0`` [N s/m]), ``beta = m2/m1`` [-] (sets ``m2``; what else it keeps
        follows ``hold``) or ``frequency_ratio = omega2/omega1`` [-] (sets ``k2``), applied by
        :meth:`Params.with_axes`: plain fields first, then ``beta``, then ``frequency_ratio``; ``beta`` with
        ``m2`` (or ``frequency_ratio`` with ``k2``) is refused. Exactly one of ``grid`` and ``points`` is given.
    t_end : float
        Simulated time of every point [s] (> 0).
    metrics : dict of str to callable, optional
        Extra columns: name -> ``f(result) -> float``, called once with each point's ``Result`` (samples over the
        tail only, every ``sample_interval``; the full event log; where the tail was extended, the run of its last
        piece, the one the table reads). With a process pool or dask the
        callables must be picklable (module-level functions, not lambdas).
    points : list of dict of str to float, optional
        Explicit points instead of a grid, each a dict with the same axis names.
    executor : concurrent.futures.Executor, optional
        Where points run (not shut down here). Default: a ``ThreadPoolExecutor`` of ``workers`` threads,
        or the calling thread alone when ``workers == 1``.
    workers : int, optional
        Threads of the default executor (>= 1; default ``os.cpu_count()``). Not with ``executor``.
    progress : bool, None or callable
        ``None`` (default): a progress bar on stderr (``tqdm.auto``: a widget in a notebook) where a person
        watches, that is when stderr is a terminal or in a Jupyter kernel, and none in a pipe or a log;
        ``True``: the bar always; ``False``: none; a callable: ``progress(done, total)`` after every point.
    t_settle : float, optional
        Start of the settled tail over which everything is measured [s], in ``[0, t_end)``; default
        ``t_end / 2``. The tail must hold at least 3 samples.
    n_section : int
        Most section values kept per point and section, the last of the tail (>= 0).
    sample_interval : float
        Sample spacing over the tail [s] (> 0); default ``TAIL_SAMPLE_INTERVAL`` (2 ms, about 100 samples per cycle
        of the paper's case).
    y0 : array_like of 4 floats, optional
        Initial state of every point, as in ``simulate`` (default the paper's launch, zeros).
    solver : dict, optional
        Options passed to ``simulate``: ``method``, ``rtol``, ``atol``, ``max_step``, ``max_steps``,
        ``max_events``, ``detect_grazing``.
    hold : {"k2", "frequency_ratio"}
        What a ``beta`` axis keeps besides ``m1`` when ``frequency_ratio`` is not an axis too
        (``Params.with_ratios``): the spring ``k2`` (the default, ``params.DEFAULT_HOLD``) or ``omega2/omega1``.
    warm_start : bool
        ``grid`` sweeps only. False (default): every point from ``y0`` over ``t_end``. True: the grid is cut into
        lines along its last axis (one line per value of the other axes); lines run in parallel, the points of a
        line in order, the first from ``y0`` over ``t_end`` and each next one from the final state of its
        neighbour (the brute-force bifurcation-diagram practice: the transient from rest is paid once per line,
        and a branch is followed until it loses stability). A warm point settles for at most ``t_warm`` (less
        with ``stop_when_periodic``), then is measured over the short tail ``warm_tail`` (and, with
        ``confirm_irregular``, again over a cold-length tail where that reads irregular). A point after a
        failed one starts cold again.
    t_warm : float, optional
        Longest settling run of a warm point before its tail [s], in ``[0, t_end]``; default ``t_end / 10``
        (``DEFAULT_T_WARM_FRACTION``). Only with ``warm_start``.
    stop_when_periodic : bool
        End a warm point's settling as soon as its event section (``x1`` at each stick end, or the bit velocity
        at each impact where it never sticks) repeats: the last ``SETTLE_WINDOW`` values with a period of at
        most ``PERIOD_MAX``, to ``PERIOD_RTOL``, checked after each of ``SETTLE_CHUNKS`` pieces of ``t_warm``;
        also where the motion has neither stick nor impact left. False: always settle the whole ``t_warm``.
    confirm_irregular : bool
        Where a warm point's short tail reads ``"irregular"`` (chaos, or a transient too slow for the short
        settling), run it on over a cold-length tail ``t_end - t_settle`` and measure it there instead: the
        cold sweep's reading of irregular motion, at the cost of that tail for each such point. Default False.
    warm_tail : float, optional
        Tail over which a warm point is measured [s], in ``(0, t_end - t_settle]``, holding at least 3 samples;
        default a sixth of the cold tail (``DEFAULT_WARM_TAIL_FRACTION``: 5 s of the default 60-s run, about
        22 stick-slip cycles of the paper's case). Only with ``warm_start``.
    direction : {"up", "down", "both"}
        Only with ``warm_start``: walk each line by increasing or decreasing last-axis values, or both. With
        ``"both"`` the table holds the ``"up"`` results under the usual names, the ``"down"`` ones under the same
        names suffixed ``DOWN_SUFFIX`` (``regime_down``, ``ok_down``, ..., sections ``stick_x1_down``...), and
        the bool column ``DIRECTIONS_DIFFER``: True where both are ok and their regimes differ (coexisting
        attractors: hysteresis; or irregular motion read as periodic over one walk's short tail). Compare
        ``section_period`` with ``section_period_down`` for coexisting orbits of one regime.
    lyapunov : bool
        Also integrate each point's variational equations with Benettin's QR steps every
        ``lyapunov.LYAPUNOV_INTERVAL`` (0.05 s) and fill the column ``lyapunov``: the largest Lyapunov exponent
        over the tail [1/s] (``lyapunov.largest_over``; NaN when False), and ``lyapunov_spread``: how far its
        running estimate still moves over the second half of the tail [1/s], the classifier's yardstick. Where
        the sections do not repeat it
        splits ``"irregular"`` into ``"chaotic"`` and ``"quasi_periodic"`` (``analysis.classify``). It costs the
        16 variational states over the whole run, and their error control changes the solver's steps: on chaotic
        points the other columns then differ from a ``lyapunov=False`` sweep as two runs at the tolerance do.
    settle_cap : float, optional
        The most simulated time by which a point's tail is extended while its sections have not settled [s]
        (>= 0; default ``t_end``; 0: read every tail as it is). A cold point's tail is extended by pieces as long
        as its tail ``t_end - t_settle``, a warm point's by pieces of ``warm_tail``; a point still unsettled at
        the cap reads ``"unsettled"``.

    Returns
    -------
    SweepResult
        One row per point, in point order, identical for any executor and number of workers.

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        For a bad argument (the message names it, its value and the valid range), also a tail of more samples
        per point than the solver's ``max_samples``, and an axis value that puts any point's parameters out of
        range (checked for every point before the first run; the message names the axis entry and its value).
        A point whose run raises a ``vibrodrill.IntegrationError`` (or a ``ValueError`` or ``ArithmeticError``
        from the run or a metric) does not raise: it is recorded with ``ok = False`` and the error text.

    Notes
    -----
    A ``KeyboardInterrupt`` (Ctrl-C, or raised by a metric) stops the sweep cleanly and is *not*
    re-raised: pending points are cancelled, the points finished so far are kept, the others are marked
    ``ok = False``, ``error = "interrupted"``, the returned result has ``interrupted = True`` and a
    ``RuntimeWarning`` says how many points were done. Points running in this process's threads (the default
    pool, or a ``ThreadPoolExecutor``) are stopped too, within milliseconds: the sweep sets an event that each
    point's ``simulate(cancel=...)`` watches. Points running in other processes (a process pool, dask) cannot
    be reached: they finish in the background and their results are dropped. Any other exception from a worker
    (a bug in a metric, say) cancels the pending points and propagates.

    The regime of each point is ``summarize``'s of its tail (``analysis.classify``, the one reading): stick and
    impacts from the event log (so a stick shorter than a sample still counts); the period from the Poincare
    sections (``stick_x1``, and ``impact_velocity`` if there are impacts, ``analysis.read_sections``): periodic
    when they repeat with a period of at most ``PERIOD_MAX`` samples to ``PERIOD_RTOL`` over their last
    ``PERIOD_WINDOW`` samples; ``"slip_only"`` also for steady sliding with no oscillation left. A point is read
    only once settled: where the sections do not repeat, its last two windows of section samples must spread
    alike (``analysis.measures.spread_alike``), else its tail is extended, piece by piece, up to ``settle_cap``
    (the sections of the pieces before count too); settled, it reads ``"irregular"`` (``"chaotic"`` or
    ``"quasi_periodic"`` with ``lyapunov``), else ``"unsettled"``. The table holds the last piece's reading.

    With ``warm_start`` the progress counts lines, not points; Ctrl-C keeps every finished point, also of a
    line cut short, when the lines run in this process's threads (from another process only whole lines
    return). The table is the same for any executor and any number of workers, bit for bit: each line is a pure
    function of its parameters.

    Examples
    --------
    >>> import vibrodrill as vd
    >>> res = vd.sweep(vd.Params(), grid={"m2": [90.0, 110.0]}, t_end=2.0, progress=False)
    >>> len(res), bool(res.ok.all()), res.axes
    (2, True, ('m2',))
    """
    wall_start = time.perf_counter()
    plan = _plan(
        params, grid, points, t_end, t_settle, sample_interval, n_section, y0, solver, hold, metrics,
        executor, workers, _Walk(warm_start, t_warm, warm_tail, stop_when_periodic, confirm_irregular, direction),
        settle_cap, lyapunov,
    )
    # Points in this process's threads watch one event that Ctrl-C sets, so the running ones stop too.
    in_process = executor is None or isinstance(executor, ThreadPoolExecutor)
    cancel = threading.Event() if in_process else None
    if plan.walk.warm_start:
        assert plan.shape is not None
        found, interrupted, mapped_executor, mapped_workers = _run_lines(
            plan.tasks, plan.shape, plan.walks, plan.t_warm, plan.warm_tail, plan.t_end - plan.t_settle,
            stop_when_periodic, confirm_irregular, executor, workers, progress, cancel, in_process,
        )
    else:
        found, interrupted, mapped_executor, mapped_workers = _run_points(
            plan.tasks, len(plan.values), executor, workers, progress, cancel
        )
    finals = _finals(found, plan, interrupted)
    table, sections, metric_names = _table(plan.axes, plan.values, finals[plan.walks[0]], plan.user_names)
    if direction == "both":
        down = _table(plan.axes, plan.values, finals["down"], plan.user_names)
        table, sections = _with_down(table, sections, plan.axes, down[0], down[1])
    return SweepResult(
        axes=plan.axes,
        table=table,
        sections=sections,
        params=plan.params,
        shape=plan.shape,
        metric_names=metric_names,
        interrupted=interrupted,
        settings=_settings(plan, mapped_executor, mapped_workers),
        wall_time=time.perf_counter() - wall_start,
    )


@dataclass(frozen=True)
class _Walk:
    """How a sweep walks its grid: cold points, or warm lines (``sweep``'s arguments of that name)."""

    warm_start: bool
    t_warm: float | None
    warm_tail: float | None
    stop_when_periodic: bool
    confirm_irregular: bool
    direction: str


@dataclass(frozen=True)
class _Plan:
    """A sweep's checked arguments and its point tasks, made before the first run."""

    axes: tuple[str, ...]
    values: list[dict[str, float]]
    shape: tuple[int, ...] | None
    params: tuple[Params | None, ...]
    tasks: list[PointTask]
    user_names: tuple[str, ...]
    base: Params
    hold: Hold
    t_end: float
    t_settle: float
    sample_interval: float
    n_section: int
    y0: tuple[float, ...] | None
    solver: tuple[tuple[str, Any], ...]
    walk: _Walk
    walks: tuple[str, ...]
    t_warm: float
    warm_tail: float
    settle_cap: float
    lyapunov: bool


def _plan(
    params: Params | None, grid: Mapping[str, Sequence[float] | np.ndarray] | None,
    points: Sequence[Mapping[str, float]] | None, t_end: float, t_settle: float | None, sample_interval: float,
    n_section: int, y0: Sequence[float] | np.ndarray | None, solver: Mapping[str, Any] | None, hold: Hold,
    metrics: Mapping[str, MetricFn] | None, executor: Executor | None, workers: int | None, walk: _Walk,
    settle_cap: float | None, lyapunov: bool,
) -> _Plan:
    """Check every argument of ``sweep`` and make its point tasks: every point's parameters are checked here, so a
    bad axis value refuses the sweep before any run."""
    base = Params() if params is None else require("params", params, Params)
    if (grid is None) == (points is None):
        raise ValueError(
            f"grid = {grid!r}, points = {points!r} are out of range: give exactly one of grid and points"
        )
    shape: tuple[int, ...] | None = None
    if grid is not None:
        axes, values, shape = _grid_points(grid)
    else:
        assert points is not None
        axes, values = _explicit_points(points)
    check_hold(hold)
    t_end_f, t_settle_f, dt = check_tail(t_end, t_settle, sample_interval)
    n_sec = int(count_at_least("n_section", n_section, 0))
    y0_t = _check_y0(y0)
    solver_d, options = check_solver(solver, base)
    _check_samples(t_end_f, t_settle_f, dt, options)
    solver_items = tuple(sorted(solver_d.items()))
    user = _check_metrics(metrics)
    check_workers(executor, workers)
    _check_flags(lyapunov=lyapunov)
    t_warm_f, warm_tail_f = _check_walk(walk, shape, t_end_f, t_end_f - t_settle_f, dt)
    cap = t_end_f if settle_cap is None else finite_real("settle_cap", settle_cap)
    if cap < 0:
        raise ValueError(f"settle_cap = {settle_cap!r} is out of range: must be finite and >= 0")
    params_list: list[Params | None] = list(_point_params(base, axes, values, hold, shape))
    tasks = [
        PointTask(i, p, t_end_f, t_settle_f, dt, n_sec, y0_t, solver_items, tuple(user.items()), lyapunov, cap)
        for i, p in enumerate(params_list)
        if p is not None
    ]
    walks = ("up", "down") if walk.direction == "both" else (walk.direction,)
    return _Plan(axes, values, shape, tuple(params_list), tasks, tuple(user), base, hold, t_end_f, t_settle_f, dt,
                 n_sec, y0_t, solver_items, walk, walks, t_warm_f, warm_tail_f, cap, lyapunov)


def _check_flags(**flags: Any) -> None:
    for name, flag in flags.items():
        to_flag(name, flag)


def _check_walk(
    walk: _Walk, shape: tuple[int, ...] | None, t_end: float, full_tail: float, dt: float
) -> tuple[float, float]:
    """Check the warm-start arguments; the settling run ``t_warm`` and the short tail ``warm_tail`` of a warm point
    [s] (NaN for a cold sweep)."""
    _check_flags(warm_start=walk.warm_start, stop_when_periodic=walk.stop_when_periodic,
                 confirm_irregular=walk.confirm_irregular)
    to_choice("direction", walk.direction, DIRECTIONS)
    if walk.warm_start and shape is None:
        raise ValueError("warm_start = True is out of range with points: it needs a grid (lines along its last axis)")
    if not walk.warm_start:
        if walk.t_warm is not None or walk.warm_tail is not None or walk.direction != "up":
            raise ValueError(
                f"t_warm = {walk.t_warm!r}, warm_tail = {walk.warm_tail!r}, direction = {walk.direction!r} are out "
                "of range without warm_start = True"
            )
        return math.nan, math.nan
    t_warm = DEFAULT_T_WARM_FRACTION * t_end if walk.t_warm is None else finite_real("t_warm", walk.t_warm)
    if not (0.0 <= t_warm <= t_end):
        raise ValueError(f"t_warm = {walk.t_warm!r} is out of range: must lie in [0, t_end = {t_end:g}]")
    warm_tail = (
        DEFAULT_WARM_TAIL_FRACTION * full_tail if walk.warm_tail is None else finite_real("warm_tail", walk.warm_tail)
    )
    if not (2 * dt <= warm_tail <= full_tail):
        raise ValueError(
            f"warm_tail = {warm_tail:g} is out of range: must lie in [{2 * dt:g}, t_end - t_settle = "
            f"{full_tail:g}] s (at least 3 samples of sample_interval = {dt:g} s, at most a cold tail)"
        )
    return t_warm, warm_tail


def _finals(
    found: dict[str, dict[int, PointOutcome]], plan: _Plan, interrupted: bool
) -> dict[str, list[PointOutcome]]:
    """Every point's outcome per walk, in point order; the points an interrupt left unfinished marked so (and a
    ``RuntimeWarning`` saying how many were done)."""
    n = len(plan.values)
    finals: dict[str, list[PointOutcome]] = {}
    for walk in plan.walks:
        got = found.get(walk, {})
        finals[walk] = [got.get(i) or _failed(i, "interrupted", plan.user_names) for i in range(n)]
    if interrupted:
        done = sum(1 for o in finals[plan.walks[0]] if o.error != "interrupted")
        warnings.warn(
            f"sweep interrupted: {done} of {n} points done, {n - done} marked ok=False, error='interrupted'",
            RuntimeWarning,
            stacklevel=3,
        )
    return finals


def _settings(plan: _Plan, executor: str, workers: int | None) -> dict[str, Any]:
    """``SweepResult.settings``: what the sweep ran with."""
    w = plan.walk
    return {
        "t_end": plan.t_end,
        "t_settle": plan.t_settle,
        "sample_interval": plan.sample_interval,
        "n_section": plan.n_section,
        "y0": plan.y0,
        "solver": dict(plan.solver),
        "base_params": plan.base,
        "hold": plan.hold,
        "executor": executor,
        "workers": workers,
        "period_max": PERIOD_MAX,
        "period_window": PERIOD_WINDOW,
        "period_rtol": PERIOD_RTOL,
        "settle_cap": plan.settle_cap,
        "lyapunov_interval": LYAPUNOV_INTERVAL if plan.lyapunov else None,
        **(
            {"warm_start": True, "direction": w.direction, "t_warm": plan.t_warm, "warm_tail": plan.warm_tail,
             "stop_when_periodic": w.stop_when_periodic, "confirm_irregular": w.confirm_irregular}
            if w.warm_start
            else {}
        ),
    }


__all__ = [
    "DIRECTIONS",
    "DIRECTIONS_DIFFER",
    "DOWN_SUFFIX",
    "FLOAT_METRICS",
    "INT_METRICS",
    "METRICS",
    "REGIMES",
    "SECTIONS",
    "SECTION_AT_SLIP",
    "TAIL_SAMPLE_INTERVAL",
    "SweepResult",
    "point_params",
    "sweep",
]
