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
from .._support.checks import check_work, count_at_least, finite_real, require, to_state
from .._support.display import html_repr, text
from .._support.frozen import ReadOnlyArrays
from .._support.optional import optional_import
from .._support.parallel import Progress, ProgressArg, check_workers, parallel_map
from ..analysis.measures import REGIMES, classify, impacts, summarize
from ..analysis.signal import detect_period, values_at_upward_crossings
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
#: Poincare sections kept per point.
SECTIONS: tuple[str, ...] = ("impact_velocity", "stick_x1")

#: Longest Poincare period looked for [section samples].
PERIOD_MAX = 8
#: Periodicity is judged on the last this many section samples of the tail (a transient at the start of
#: the tail does not count).
PERIOD_WINDOW = 32
#: Section samples count as repeating when they agree to this fraction of the scale ``v`` (velocities)
#: or ``v / omega1`` (displacements).
PERIOD_RTOL = 1e-4

#: Default sample interval over the tail [s]: about 100 samples per stick-slip cycle of the paper's case.
DEFAULT_SAMPLE_INTERVAL = 2e-3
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
#: The settling stops once this many last event-section values repeat (so at least this many cycles).
SETTLE_WINDOW = 16
#: Default short tail of a warm point, as a fraction of the cold tail ``t_end - t_settle``.
DEFAULT_WARM_TAIL_FRACTION = 1 / 6

#: Estimated bookkeeping of one sweep point [bytes] (``_support.checks.check_work``): measured 660 bytes for its
#: axis values, ``Params`` and task before the runs; its outcome's columns and two sections of 100 values add
#: about 3 kB.
POINT_BYTES = 4000
_SOLVER_KEYS = ("method", "rtol", "atol", "max_step", "max_steps", "max_events", "detect_grazing")
_RESERVED = set(AXES) | set(METRICS) | {SECTION_AT_SLIP, "regime", "ok", "error", DIRECTIONS_DIFFER}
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
        ``section_at_slip`` (bool: which definition the ``stick_x1`` section used), then the user
        metrics; ``regime`` (str, one of ``REGIMES``); ``ok`` (bool); ``error`` (str, ``""`` when ok).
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
        parameters, what a ``beta`` axis holds (``hold``), the executor kind and the number of workers.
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
        if name not in self.table:
            raise ValueError(f"name = {name!r} is out of range: must be one of {list(self.table)}")
        return self.table[name]

    def section(self, name: str) -> tuple[np.ndarray, ...]:
        """The per-point samples of one Poincare section (``"impact_velocity"`` or ``"stick_x1"``)."""
        if name not in self.sections:
            raise ValueError(f"section = {name!r} is out of range: must be one of {list(self.sections)}")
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
        names = list(self.table)
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(names)
            for i in range(len(self)):
                w.writerow([_csv_cell(self.table[n][i]) for n in names])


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
    user_names = [name for name, _ in task.metrics]
    try:
        r = simulate_point(task, cancel)
        return dataclasses.replace(reduce_point(task, r), y_end=tuple(float(y) for y in r.y_end))
    except KeyboardInterrupt:
        raise  # Ctrl-C (or the sweep's cancel) stops the sweep: the point is not finished, not failed
    except POINT_FAILURES as e:
        return _failed(task.index, error_text(e), user_names)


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
    first = _evaluate_point(dataclasses.replace(point, y0=y, t_end=line.warm_tail, t_settle=0.0), cancel)
    if (not line.confirm_irregular or first.error or first.regime not in ("irregular", "quasi_periodic", "chaotic")
            or first.y_end is None):
        return first
    return _evaluate_point(dataclasses.replace(point, y0=first.y_end, t_end=line.full_tail, t_settle=0.0), cancel)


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
        if sink is not None:
            sink[(task.key, o.index)] = o
        out.append(o)
        y_prev = o.y_end
    return tuple(out)


def section_period(values: np.ndarray, atol: float) -> int:
    """The sweep's reading of a section's period: ``analysis.detect_period`` to ``atol`` over the last
    ``PERIOD_WINDOW`` samples, up to ``PERIOD_MAX``, with at least ``max(2 q, 4)`` comparisons for period q."""
    return detect_period(
        values, rtol=0.0, atol=atol, max_period=PERIOD_MAX, min_repeats=2, window=PERIOD_WINDOW, min_comparisons=4
    )


def reduce_point(task: PointTask, r: Result) -> PointOutcome:
    p = task.params
    t0 = task.t_settle
    s = summarize(r, t_from=t0)
    ev = r.events
    tail = ev.t >= t0
    imp = impacts(r, t_from=t0)
    impact_velocity = imp.bit_velocity
    impulses = imp.impulse[np.isfinite(imp.t_off)]  # the contacts that ended before t_end
    slip = tail & (ev.kind == "slip")
    at_slip = bool(np.any(slip))
    if at_slip:
        stick_x1 = ev.state[slip, 0]
    else:
        w = r.t >= t0
        stick_x1 = values_at_upward_crossings(r.t[w], r.x1[w], r.v1[w])
    n_sec = task.n_section
    impact_velocity = impact_velocity[impact_velocity.size - min(n_sec, impact_velocity.size) :]
    stick_x1 = stick_x1[stick_x1.size - min(n_sec, stick_x1.size) :]

    period_x1 = section_period(stick_x1, PERIOD_RTOL * (p.v / p.omega1))
    period_impact = section_period(impact_velocity, PERIOD_RTOL * p.v) if impact_velocity.size else 1
    period = 0 if (period_x1 == 0 or period_impact == 0) else max(period_x1, period_impact)
    # Stick and impacts from the event log, so a stick shorter than a sample still counts.
    has_stick = bool(np.any(tail & (ev.kind == "stick")))
    regime = classify(has_stick, len(imp) > 0, period, s.striker_extra_oscillation, oscillating=s.cycles > 0,
                      lyapunov=s.lyapunov, lyapunov_spread=s.lyapunov_spread)

    floats = {
        "frequency": s.frequency,
        "stick_fraction": s.stick_fraction,
        "impacts_per_cycle": s.impacts_per_cycle,
        "striker_velocity_swing": s.striker_velocity_swing,
        "reversals_per_cycle": s.reversals_per_cycle,
        "impact_energy": float(np.mean(imp.energy)) if len(imp) else math.nan,
        "impact_impulse": float(np.mean(impulses)) if impulses.size else math.nan,
        "lyapunov": s.lyapunov,
        "lyapunov_spread": s.lyapunov_spread,
    }
    for name, fn in task.metrics:
        floats[name] = float(fn(r))
    return PointOutcome(
        index=task.index,
        floats=floats,
        ints={"cycles": int(s.cycles), "section_period": int(period_x1)},
        at_slip=at_slip,
        regime=regime,
        sections={"impact_velocity": np.array(impact_velocity), "stick_x1": np.array(stick_x1)},
        error="",
    )


# --------------------------------------------------------------------------------------------------------
# Input checking and the points of a sweep.


def _grid_points(grid: Mapping[str, Any]) -> tuple[tuple[str, ...], list[dict[str, float]], tuple[int, ...]]:
    if not isinstance(grid, Mapping) or not grid:
        raise ValueError(f"grid = {grid!r} is out of range: must be a non-empty dict axis name -> values")
    names = tuple(grid)
    check_axis_names(names, "grid")
    for name in names:
        raw = grid[name]
        if isinstance(raw, (str, bytes)) or np.ndim(raw) != 1:
            raise ValueError(f"grid[{name!r}] = {raw!r} is out of range: must be a 1-D sequence of numbers")
    lengths = [len(grid[name]) for name in names]
    check_work("grid", "{" + ", ".join(f"{k!r}: <{m} values>" for k, m in zip(names, lengths)) + "}",
               math.prod(lengths), POINT_BYTES, "points")
    columns: list[list[float]] = []
    for name in names:
        raw = grid[name]
        values = [finite_real(f"grid[{name!r}][{i}]", v) for i, v in enumerate(raw)]
        if not values:
            raise ValueError(f"grid[{name!r}] = {raw!r} is out of range: must hold at least one value")
        columns.append(values)
    points = [dict(zip(names, combo)) for combo in itertools.product(*columns)]
    return names, points, tuple(len(c) for c in columns)


def _explicit_points(points: Sequence[Mapping[str, Any]]) -> tuple[tuple[str, ...], list[dict[str, float]]]:
    if isinstance(points, (str, bytes, Mapping)) or not isinstance(points, Sequence) or len(points) == 0:
        raise ValueError(f"points = {points!r} is out of range: must be a non-empty list of dicts")
    check_work("points", f"<{len(points)} points>", len(points), POINT_BYTES, "points")
    first = points[0]
    if not isinstance(first, Mapping) or not first:
        raise ValueError(
            f"points[0] = {first!r} is out of range: must be a non-empty dict axis name -> value"
        )
    names = tuple(first)
    check_axis_names(names, "points")
    out: list[dict[str, float]] = []
    for i, pt in enumerate(points):
        if not isinstance(pt, Mapping) or set(pt) != set(names):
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
        raise ValueError(f"solver = {solver!r} is out of range: must be a dict of solver options")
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
        raise ValueError(
            f"metrics = {metrics!r} is out of range: must be a dict name -> callable(Result) -> float"
        )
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


def sweep(
    base_params: Params | None = None,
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
    sample_interval: float = DEFAULT_SAMPLE_INTERVAL,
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
) -> SweepResult:
    """Simulate many parameter points and reduce each to steady-state metrics and Poincare sections.

    Parameters
    ----------
    base_params : Params, optional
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
        Extra columns: name -> ``f(result) -> float``, called with each point's ``Result`` (samples over the
        tail only, every ``sample_interval``; the full event log). With a process pool or dask the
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
        Sample spacing over the tail [s] (> 0); default 2 ms, about 100 samples per cycle of the paper's case.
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

    Returns
    -------
    SweepResult
        One row per point, in point order, identical for any executor and number of workers.

    Raises
    ------
    TypeError
        For ``base_params`` not a ``Params``.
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

    The regime of each point is ``analysis.classify`` of its tail: stick and impacts from the event log (so a
    stick shorter than a sample still counts); the period from the Poincare sections (``stick_x1``, and
    ``impact_velocity`` if there are impacts), ``"irregular"`` when one does not repeat with a period of at most
    ``PERIOD_MAX`` samples to ``PERIOD_RTOL`` over its last ``PERIOD_WINDOW`` samples -- chaotic,
    quasi-periodic, or not yet settled (a longer ``t_end`` tells which); ``"slip_only"`` also for steady
    sliding with no oscillation left.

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
    # Check everything before the first run.
    base = Params() if base_params is None else require("base_params", base_params, Params)
    if (grid is None) == (points is None):
        raise ValueError(
            f"grid = {grid!r}, points = {points!r} are out of range: give exactly one of grid and points"
        )
    grid_shape: tuple[int, ...] | None = None
    if grid is not None:
        axes, values, grid_shape = _grid_points(grid)
    else:
        assert points is not None
        axes, values = _explicit_points(points)
    check_hold(hold)
    t_end_f, t_settle_f, dt = check_tail(t_end, t_settle, sample_interval)
    n_section = count_at_least("n_section", n_section, 0)
    y0_t = _check_y0(y0)
    solver_d, options = check_solver(solver, base)
    _check_samples(t_end_f, t_settle_f, dt, options)
    solver_items = tuple(sorted(solver_d.items()))
    user = _check_metrics(metrics)
    check_workers(executor, workers)
    for name, flag in (
        ("warm_start", warm_start), ("stop_when_periodic", stop_when_periodic),
        ("confirm_irregular", confirm_irregular), ("lyapunov", lyapunov),
    ):
        if not isinstance(flag, bool):
            raise ValueError(f"{name} = {flag!r} is out of range: must be True or False")
    if direction not in DIRECTIONS:
        raise ValueError(f"direction = {direction!r} is out of range: must be one of {list(DIRECTIONS)}")
    if warm_start and grid_shape is None:
        raise ValueError("warm_start = True is out of range with points: it needs a grid (lines along its last axis)")
    if not warm_start and (t_warm is not None or warm_tail is not None or direction != "up"):
        raise ValueError(
            f"t_warm = {t_warm!r}, warm_tail = {warm_tail!r}, direction = {direction!r} are out of range without "
            "warm_start = True"
        )
    full_tail = t_end_f - t_settle_f
    t_warm_f = warm_tail_f = math.nan
    if warm_start:
        t_warm_f = DEFAULT_T_WARM_FRACTION * t_end_f if t_warm is None else finite_real("t_warm", t_warm)
        if not (0.0 <= t_warm_f <= t_end_f):
            raise ValueError(f"t_warm = {t_warm!r} is out of range: must lie in [0, t_end = {t_end_f:g}]")
        warm_tail_f = (
            DEFAULT_WARM_TAIL_FRACTION * full_tail if warm_tail is None else finite_real("warm_tail", warm_tail)
        )
        if not (2 * dt <= warm_tail_f <= full_tail):
            raise ValueError(
                f"warm_tail = {warm_tail_f:g} is out of range: must lie in [{2 * dt:g}, t_end - t_settle = "
                f"{full_tail:g}] s (at least 3 samples of sample_interval = {dt:g} s, at most a cold tail)"
            )

    # The tasks: every point's parameters are checked here, so a bad axis value refuses the sweep before any run.
    user_names = tuple(user)
    n = len(values)
    params_list: list[Params | None] = list(_point_params(base, axes, values, hold, grid_shape))
    tasks = [
        PointTask(i, p, t_end_f, t_settle_f, dt, int(n_section), y0_t, solver_items, tuple(user.items()), lyapunov)
        for i, p in enumerate(params_list)
        if p is not None
    ]

    # The runs. Points in this process's threads watch one event that Ctrl-C sets, so the running ones stop too.
    in_process = executor is None or isinstance(executor, ThreadPoolExecutor)
    cancel = threading.Event() if in_process else None
    walks = ("up", "down") if direction == "both" else (direction,)
    if warm_start:
        assert grid_shape is not None
        found, interrupted, mapped_executor, mapped_workers = _run_lines(
            tasks, grid_shape, walks, t_warm_f, warm_tail_f, full_tail, stop_when_periodic, confirm_irregular,
            executor, workers, progress, cancel, in_process,
        )
    else:
        found, interrupted, mapped_executor, mapped_workers = _run_points(
            tasks, n, executor, workers, progress, cancel
        )
    finals: dict[str, list[PointOutcome]] = {}
    for walk in walks:
        got = found.get(walk, {})
        finals[walk] = [got.get(i) or _failed(i, "interrupted", user_names) for i in range(n)]
    if interrupted:
        done = sum(1 for o in finals[walks[0]] if o.error != "interrupted")
        warnings.warn(
            f"sweep interrupted: {done} of {n} points done, {n - done} marked ok=False, error='interrupted'",
            RuntimeWarning,
            stacklevel=2,
        )

    # The table.
    table, sections, metric_names = _table(axes, values, finals[walks[0]], user_names)
    if direction == "both":
        table, sections = _with_down(table, sections, axes, *_table(axes, values, finals["down"], user_names)[:2])
    return SweepResult(
        axes=axes,
        table=table,
        sections=sections,
        params=tuple(params_list),
        shape=grid_shape,
        metric_names=metric_names,
        interrupted=interrupted,
        settings={
            "t_end": t_end_f,
            "t_settle": t_settle_f,
            "sample_interval": dt,
            "n_section": int(n_section),
            "y0": y0_t,
            "solver": dict(solver_items),
            "base_params": base,
            "hold": hold,
            "executor": mapped_executor,
            "workers": mapped_workers,
            "period_max": PERIOD_MAX,
            "period_window": PERIOD_WINDOW,
            "period_rtol": PERIOD_RTOL,
            "lyapunov_interval": LYAPUNOV_INTERVAL if lyapunov else None,
            **(
                {"warm_start": True, "direction": direction, "t_warm": t_warm_f, "warm_tail": warm_tail_f,
                 "stop_when_periodic": stop_when_periodic, "confirm_irregular": confirm_irregular}
                if warm_start
                else {}
            ),
        },
        wall_time=time.perf_counter() - wall_start,
    )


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
    "SweepResult",
    "point_params",
    "sweep",
]
