"""Parameter sweeps: many runs over a grid or a list of points, reduced to a tidy table of steady-state
measures and Poincare-section samples for bifurcation diagrams.

Each point is one ``simulate`` from the paper's launch (``y0 = 0`` unless given) to ``t_end``, sampled only
over the settled tail ``[t_settle, t_end]`` on a coarse grid, and immediately reduced to a few numbers and at
most ``n_section`` section values per section; the trajectory itself is dropped, so the result's size does
not grow with ``t_end``. Points run in parallel threads by default (the solver releases the GIL), or on any
``concurrent.futures.Executor`` (a ``ProcessPoolExecutor``, a dask ``Client.get_executor()``); the table is
the same for any executor and any number of workers, bit for bit, because every point is computed by the
same pure function of its parameters and results are stored by point index.

>>> import vibrodrill as vd
>>> s = vd.sweep(vd.Params(), grid={"beta": [0.2, 0.3, 0.4]}, t_end=30.0)   # doctest: +SKIP
>>> s.column("regime"), s.column("frequency")                                # doctest: +SKIP
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, fields
from typing import Any, TextIO

import numpy as np

from ._core import IntegrationError
from .analysis import REGIMES, classify, summarize
from .params import Params
from .simulate import Result, choose_method, make_options, simulate

#: Axes that are not ``Params`` fields: ``beta = m2/m1`` sets ``m2``; ``frequency_ratio = omega2/omega1``
#: sets ``k2`` (``Params.with_ratios``). Applied after the plain fields, ``beta`` before ``frequency_ratio``.
DERIVED_AXES: tuple[str, ...] = ("beta", "frequency_ratio")
#: The ``Params`` float fields, each a sweepable axis.
PARAM_AXES: tuple[str, ...] = tuple(f.name for f in fields(Params) if isinstance(f.default, float))
#: Every name accepted as an axis.
AXES: tuple[str, ...] = PARAM_AXES + DERIVED_AXES
_CONFLICTS = {"beta": "m2", "frequency_ratio": "k2"}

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
)
#: The integer ones among them (-1 where the point failed); the others are float (NaN where it failed).
INT_METRICS: tuple[str, ...] = ("cycles", "section_period")
FLOAT_METRICS: tuple[str, ...] = tuple(m for m in METRICS if m not in INT_METRICS)
#: Bool column: True where the ``stick_x1`` section holds ``x1`` at ``slip`` events (the bit sticks in the
#: tail), False where it holds ``x1`` at the upward zero crossings of ``x1'`` (or the point failed).
SECTION_AT_SLIP = "section_at_slip"
#: Poincare sections kept per point.
SECTIONS: tuple[str, ...] = ("impact_velocity", "stick_x1")
#: Regime labels (``""`` where the point failed).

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

_SOLVER_KEYS = ("method", "rtol", "atol", "max_step", "max_steps", "max_events", "detect_grazing")
_RESERVED = set(AXES) | set(METRICS) | {SECTION_AT_SLIP, "regime", "ok", "error"}
_FAILURES = (ValueError, ArithmeticError, IntegrationError)

MetricFn = Callable[[Result], float]


@dataclass(frozen=True, eq=False, repr=False)
class SweepResult:
    """The outcome of ``sweep``: one row per point, in point order.

    Attributes
    ----------
    axes : tuple of str
        Swept parameter names (``Params`` fields, ``beta`` or ``frequency_ratio``).
    table : dict of str to ndarray
        Tidy table, every column of length ``len(self)``: the axis values; the metrics ``frequency``
        [rad/s], ``stick_fraction`` [-], ``impacts_per_cycle`` [-], ``striker_velocity_swing`` [m/s],
        ``reversals_per_cycle`` [-] (all from ``summarize`` over the tail), ``impact_energy`` [J] (mean
        striker kinetic energy ``m2 x2'^2 / 2`` at first touch), ``impact_impulse`` [N s] (mean integral of
        the contact force over one contact), ``cycles`` (int), ``section_period`` (int: smallest ``q`` with
        the ``stick_x1`` section repeating every ``q`` samples, 0 if none up to ``PERIOD_MAX``),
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
        parameters, the executor kind and the number of workers.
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
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError(
                "SweepResult.to_pandas needs pandas, which is not installed: pip install pandas"
            ) from e
        return pd.DataFrame({k: np.asarray(v) for k, v in self.table.items()})


# --------------------------------------------------------------------------------------------------------
# One point: a module-level pure function of a picklable task, so process pools and dask can run it.


@dataclass(frozen=True)
class _PointTask:
    index: int
    params: Params
    t_end: float
    t_settle: float
    sample_interval: float
    n_section: int
    y0: tuple[float, ...] | None
    solver: tuple[tuple[str, Any], ...]
    metrics: tuple[tuple[str, MetricFn], ...]


@dataclass(frozen=True)
class _PointOutcome:
    index: int
    floats: dict[str, float]
    ints: dict[str, int]
    at_slip: bool
    regime: str
    sections: dict[str, np.ndarray]
    error: str


def _failed(index: int, error: str, metric_names: Sequence[str]) -> _PointOutcome:
    return _PointOutcome(
        index=index,
        floats={name: math.nan for name in (*FLOAT_METRICS, *metric_names)},
        ints={name: -1 for name in INT_METRICS},
        at_slip=False,
        regime="",
        sections={name: np.empty(0) for name in SECTIONS},
        error=error,
    )


def _error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def _evaluate_point(task: _PointTask) -> _PointOutcome:
    """Run one point and reduce it to metrics and sections (picklable in and out).

    A ``ValueError``, an ``ArithmeticError`` or a ``vibrodrill.IntegrationError`` from the run or from a
    metric is recorded as a failed point; anything else (a bug, ``KeyboardInterrupt``) propagates.
    """
    user_names = [name for name, _ in task.metrics]
    try:
        n = math.floor((task.t_end - task.t_settle) / task.sample_interval + 1e-9) + 1
        t_eval = task.t_settle + task.sample_interval * np.arange(n)
        t_eval = t_eval[t_eval <= task.t_end]
        r = simulate(task.params, t_end=task.t_end, y0=task.y0, t_eval=t_eval, **dict(task.solver))
        return _reduce(task, r)
    except _FAILURES as e:
        return _failed(task.index, _error_text(e), user_names)


def _reduce(task: _PointTask, r: Result) -> _PointOutcome:
    p = task.params
    t0 = task.t_settle
    s = summarize(r, t_from=t0)
    ev = r.events
    tail = ev.t >= t0
    on = tail & (ev.kind == "contact_on")
    impact_velocity = ev.state[on, 2] + p.v
    impact_energy = 0.5 * p.m2 * ev.state[on, 3] ** 2
    impulses = _impact_impulses(r, t0)
    slip = tail & (ev.kind == "slip")
    at_slip = bool(np.any(slip))
    if at_slip:
        stick_x1 = ev.state[slip, 0]
    else:
        stick_x1 = _x1_at_upward_crossings(r, t0)
    n_sec = task.n_section
    impact_velocity = impact_velocity[impact_velocity.size - min(n_sec, impact_velocity.size) :]
    stick_x1 = stick_x1[stick_x1.size - min(n_sec, stick_x1.size) :]

    length_scale = p.v / p.omega1
    period_x1 = _section_period(stick_x1, PERIOD_RTOL * length_scale)
    period_impact = _section_period(impact_velocity, PERIOD_RTOL * p.v) if impact_velocity.size else 1
    has_stick = bool(np.any(tail & (ev.kind == "stick")))
    has_impact = bool(np.any(on))
    if s.cycles == 0:
        # No oscillation left in the tail: steady sliding (or a run too short to tell).
        regime = "irregular" if (has_stick or has_impact) else "slip_only"
    else:
        # One classification for the whole package (analysis.classify), fed with this module's sections.
        period = 0 if (period_x1 == 0 or period_impact == 0) else max(period_x1, period_impact)
        regime = classify(1.0 if has_stick else 0.0, 1.0 if has_impact else 0.0, period, s.striker_extra_oscillation)

    floats = {
        "frequency": s.frequency,
        "stick_fraction": s.stick_fraction,
        "impacts_per_cycle": s.impacts_per_cycle,
        "striker_velocity_swing": s.striker_velocity_swing,
        "reversals_per_cycle": s.reversals_per_cycle,
        "impact_energy": float(np.mean(impact_energy)) if impact_energy.size else math.nan,
        "impact_impulse": float(np.mean(impulses)) if impulses.size else math.nan,
    }
    for name, fn in task.metrics:
        floats[name] = float(fn(r))
    return _PointOutcome(
        index=task.index,
        floats=floats,
        ints={"cycles": int(s.cycles), "section_period": int(period_x1)},
        at_slip=at_slip,
        regime=regime,
        sections={"impact_velocity": np.array(impact_velocity), "stick_x1": np.array(stick_x1)},
        error="",
    )


def _impact_impulses(r: Result, t_from: float) -> np.ndarray:
    """Contact-force impulse ``int I dt`` [N s] of each complete contact that starts at ``t >= t_from``.

    From the striker's momentum balance over the contact (eq 2, second line),
    ``int I dt = -m2 [x2'] - c2 [x2] - k2 int (x2 - x1) dt`` with ``[.]`` the change from ``contact_on`` to
    ``contact_off``: the jumps come exactly from the event states, and only the smooth spring term is
    integrated (trapezoid over the event states and the samples in between), so a coarse sample grid
    suffices even for contacts a few samples long. Vectorised over the contacts (numpy holds the GIL).
    """
    p = r.params
    ev = r.events
    is_on = ev.kind == "contact_on"
    idx = np.nonzero((ev.t >= t_from) & (is_on | (ev.kind == "contact_off")))[0]
    if idx.size and not is_on[idx[0]]:
        idx = idx[1:]  # a contact already running at t_from
    n = idx.size // 2  # contact_on and contact_off alternate (Free -> Touching -> Free)
    on, off = idx[0 : 2 * n : 2], idx[1 : 2 * n : 2]
    keep = is_on[on] & ~is_on[off]
    on, off = on[keep], off[keep]
    if on.size == 0:
        return np.empty(0)
    t, g = r.t, r.x2 - r.x1
    cum = np.concatenate(([0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(t))))
    ta, tb = ev.t[on], ev.t[off]
    ya, yb = ev.state[on], ev.state[off]
    ga, gb = ya[:, 1] - ya[:, 0], yb[:, 1] - yb[:, 0]
    i0 = np.searchsorted(t, ta, side="right")  # first sample after the touch
    i1 = np.searchsorted(t, tb, side="left") - 1  # last sample before the release
    inside = i1 >= i0
    j0, j1 = np.where(inside, i0, 0), np.where(inside, i1, 0)
    through_samples = (
        0.5 * (ga + g[j0]) * (t[j0] - ta) + (cum[j1] - cum[j0]) + 0.5 * (g[j1] + gb) * (tb - t[j1])
    )
    spring_integral = np.where(inside, through_samples, 0.5 * (ga + gb) * (tb - ta))
    return -p.m2 * (yb[:, 3] - ya[:, 3]) - p.c2 * (yb[:, 1] - ya[:, 1]) - p.k2 * spring_integral


def _x1_at_upward_crossings(r: Result, t_from: float) -> np.ndarray:
    """``x1`` [m] where ``x1'`` crosses zero upward (a minimum of ``x1``), for ``t >= t_from``.

    The crossing time comes from linear interpolation of ``x1'``; ``x1`` there from the cubic Hermite
    interpolant of ``(x1, x1')`` between the two samples, accurate to O(h^4) (linear interpolation of ``x1``
    alone would be off by up to ``x1'' h^2 / 8``, about 20 um at 2-ms samples: enough to hide periodicity).
    """
    w = r.t >= t_from
    t, x, v = r.t[w], r.x1[w], r.v1[w]
    k = np.nonzero((v[:-1] < 0) & (v[1:] >= 0))[0]
    if k.size == 0:
        return np.empty(0)
    h = t[k + 1] - t[k]
    s = -v[k] / (v[k + 1] - v[k])  # where x1' crosses zero, as a fraction of the sample interval
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * x[k] + h10 * h * v[k] + h01 * x[k + 1] + h11 * h * v[k + 1]


def _section_period(s: np.ndarray, atol: float) -> int:
    """Smallest ``q <= PERIOD_MAX`` with ``|s[i+q] - s[i]| <= atol`` over the last ``PERIOD_WINDOW`` samples,
    with at least ``max(2 q, 4)`` comparisons; 0 when none (or too few samples to tell)."""
    s = s[max(s.size - PERIOD_WINDOW, 0) :]
    for q in range(1, PERIOD_MAX + 1):
        if s.size - q < max(2 * q, 4):
            break
        if np.all(np.abs(s[q:] - s[:-q]) <= atol):
            return q
    return 0


# --------------------------------------------------------------------------------------------------------
# Input checking and the points of a sweep.


def _real(name: str, value: Any) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} = {value!r} is out of range: must be a real number")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} = {value!r} is out of range: must be finite")
    return x


def _check_axis_names(names: Sequence[str], arg: str) -> None:
    for name in names:
        if name not in AXES:
            raise ValueError(f"{arg} axis {name!r} is out of range: must be one of {list(AXES)}")
    for derived, field_name in _CONFLICTS.items():
        if derived in names and field_name in names:
            raise ValueError(
                f"{arg} axes {derived!r} and {field_name!r} are out of range together: {derived!r} sets "
                f"{field_name!r}; sweep one of them"
            )


def _grid_points(grid: Mapping[str, Any]) -> tuple[tuple[str, ...], list[dict[str, float]], tuple[int, ...]]:
    if not isinstance(grid, Mapping) or not grid:
        raise ValueError(f"grid = {grid!r} is out of range: must be a non-empty dict axis name -> values")
    names = tuple(grid)
    _check_axis_names(names, "grid")
    columns: list[list[float]] = []
    for name in names:
        raw = grid[name]
        if isinstance(raw, (str, bytes)) or np.ndim(raw) != 1:
            raise ValueError(f"grid[{name!r}] = {raw!r} is out of range: must be a 1-D sequence of numbers")
        values = [_real(f"grid[{name!r}][{i}]", v) for i, v in enumerate(raw)]
        if not values:
            raise ValueError(f"grid[{name!r}] = {raw!r} is out of range: must hold at least one value")
        columns.append(values)
    points = [dict(zip(names, combo)) for combo in itertools.product(*columns)]
    return names, points, tuple(len(c) for c in columns)


def _explicit_points(points: Sequence[Mapping[str, Any]]) -> tuple[tuple[str, ...], list[dict[str, float]]]:
    if isinstance(points, (str, bytes, Mapping)) or not isinstance(points, Sequence) or len(points) == 0:
        raise ValueError(f"points = {points!r} is out of range: must be a non-empty list of dicts")
    first = points[0]
    if not isinstance(first, Mapping) or not first:
        raise ValueError(
            f"points[0] = {first!r} is out of range: must be a non-empty dict axis name -> value"
        )
    names = tuple(first)
    _check_axis_names(names, "points")
    out: list[dict[str, float]] = []
    for i, pt in enumerate(points):
        if not isinstance(pt, Mapping) or set(pt) != set(names):
            raise ValueError(
                f"points[{i}] = {pt!r} is out of range: must be a dict with exactly the keys {list(names)}"
            )
        out.append({name: _real(f"points[{i}][{name!r}]", pt[name]) for name in names})
    return names, out


def point_params(base: Params, values: Mapping[str, float]) -> Params:
    """The parameters of one sweep point: plain fields first, then ``beta`` (sets ``m2``), then
    ``frequency_ratio`` (sets ``k2`` from the point's ``m2`` and ``omega1``).

    Raises
    ------
    ValueError
        When a value is out of its parameter's range.
    """
    plain = {k: v for k, v in values.items() if k not in DERIVED_AXES}
    p = base.replace(**plain) if plain else base
    if "beta" in values:
        p = p.with_ratios(beta=values["beta"])
    if "frequency_ratio" in values:
        p = p.with_ratios(frequency_ratio=values["frequency_ratio"])
    return p


# --------------------------------------------------------------------------------------------------------
# Progress on stderr.


class _Progress:
    """A plain-text progress bar: redrawn in place on a terminal, one line per tenth otherwise."""

    def __init__(self, total: int, enabled: bool, stream: TextIO | None = None) -> None:
        self.total = total
        self.enabled = enabled and total > 0
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter()
        self.last_draw = -math.inf
        self.last_tenth = -1
        try:
            self.tty = bool(self.stream.isatty())
        except (AttributeError, ValueError):
            self.tty = False

    def update(self, done: int, failed: int, final: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        tenth = 10 * done // self.total
        if self.tty:
            if not final and now - self.last_draw < 0.2:
                return
        elif not final and (tenth == self.last_tenth or done == self.total):
            return  # one line per tenth; the final line reports 100 %
        self.last_draw, self.last_tenth = now, tenth
        elapsed = now - self.start
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - done) / rate if rate > 0 else math.inf
        width = 30
        fill = round(width * done / self.total)
        line = (
            f"sweep {done:>{len(str(self.total))}}/{self.total} [{'#' * fill}{'.' * (width - fill)}] "
            f"{100.0 * done / self.total:5.1f} %  {rate:6.2f} points/s  "
            f"{'eta ' + _duration(eta) if not final else 'took ' + _duration(elapsed)}"
            f"{f'  ({failed} failed)' if failed else ''}"
        )
        if self.tty:
            self.stream.write("\r" + line + ("\n" if final else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def note(self, text: str) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")  # end the bar's line; the text itself comes as a warning
            self.stream.flush()


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    s = round(seconds)
    return f"{s // 3600}h{s // 60 % 60:02d}m{s % 60:02d}s" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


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
    progress: bool = True,
    t_settle: float | None = None,
    n_section: int = DEFAULT_N_SECTION,
    *,
    sample_interval: float = DEFAULT_SAMPLE_INTERVAL,
    y0: Sequence[float] | np.ndarray | None = None,
    solver: Mapping[str, Any] | None = None,
) -> SweepResult:
    """Simulate many parameter points and reduce each to steady-state metrics and Poincare sections.

    Parameters
    ----------
    base_params : Params, optional
        Parameters shared by every point (default ``Params()``, the paper's case); each point overrides
        its axes.
    grid : dict of str to sequence of float, optional
        Axis name -> values; the points are the full cartesian product, first axis slowest (like
        ``itertools.product``). Names: any ``Params`` float field (``m1`` [kg], ``m2`` [kg], ``k1`` [N/m],
        ``k2`` [N/m], ``c2`` [N s/m], ``v`` [m/s], ``mu`` [-], ``g`` [m/s^2], ``v_cr`` [m/s], ``gap`` [m],
        ``k0`` [N/m], ``c0`` [N s/m]), ``beta = m2/m1`` [-] (sets ``m2``) or ``frequency_ratio =
        omega2/omega1`` [-] (sets ``k2``). Plain fields apply first, then ``beta``, then
        ``frequency_ratio``; ``beta`` with ``m2`` (or ``frequency_ratio`` with ``k2``) is refused.
        Exactly one of ``grid`` and ``points`` is given.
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
    progress : bool
        Draw a plain-text progress bar on stderr.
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

    Returns
    -------
    SweepResult
        One row per point, in point order, identical for any executor and number of workers.

    Raises
    ------
    ValueError
        For a bad argument (the message names it, its value and the valid range). A point whose parameter
        value is out of range, or whose run raises a ``vibrodrill.IntegrationError``, does not raise: it is
        recorded with ``ok = False`` and the error text.

    Notes
    -----
    A ``KeyboardInterrupt`` (Ctrl-C, or raised by a metric) stops the sweep cleanly and is *not*
    re-raised: pending points are cancelled, the points finished so far are kept, the others are marked
    ``ok = False``, ``error = "interrupted"``, the returned result has ``interrupted = True`` and a
    ``RuntimeWarning`` says how many points were done. Points
    already running in worker threads cannot be stopped inside the solver; the default thread pool lets
    them finish in the background and drops their results. Any other exception from a worker (a bug in a
    metric, say) cancels the pending points and propagates.

    Regimes, over the tail: ``"irregular"`` when a Poincare section (``stick_x1``, and
    ``impact_velocity`` if there are impacts) does not repeat with a period of at most ``PERIOD_MAX``
    samples to ``PERIOD_RTOL`` over its last ``PERIOD_WINDOW`` samples -- chaotic, quasi-periodic, or not
    yet settled (a longer ``t_end`` tells which) --, else ``"vibro_impact"`` with impacts,
    ``"stick_slip"`` with stick phases, and ``"slip_only"`` otherwise (also steady sliding with no
    oscillation left). Stick and impacts are detected from the event log, so a stick shorter than a sample
    still counts.
    """
    wall_start = time.perf_counter()
    base = Params() if base_params is None else base_params
    if not isinstance(base, Params):
        raise ValueError(f"base_params = {base_params!r} is out of range: must be a vibrodrill.Params")
    if (grid is None) == (points is None):
        raise ValueError(
            f"grid = {grid!r}, points = {points!r} are out of range: give exactly one of grid and points"
        )
    if grid is not None:
        axes, values, shape = _grid_points(grid)
        grid_shape: tuple[int, ...] | None = shape
    else:
        assert points is not None
        axes, values = _explicit_points(points)
        grid_shape = None
    t_end_f = _real("t_end", t_end)
    if t_end_f <= 0:
        raise ValueError(f"t_end = {t_end!r} is out of range: must be finite and > 0")
    dt = _real("sample_interval", sample_interval)
    if dt <= 0:
        raise ValueError(f"sample_interval = {sample_interval!r} is out of range: must be finite and > 0")
    t_settle_f = 0.5 * t_end_f if t_settle is None else _real("t_settle", t_settle)
    if not (0.0 <= t_settle_f < t_end_f):
        raise ValueError(f"t_settle = {t_settle!r} is out of range: must lie in [0, t_end = {t_end_f:g})")
    if t_end_f - t_settle_f < 2 * dt:
        raise ValueError(
            f"t_settle = {t_settle_f:g} is out of range: the tail [t_settle, t_end = {t_end_f:g}] must "
            f"hold at least 3 samples of sample_interval = {dt:g} s, so t_settle <= {t_end_f - 2 * dt:g}"
        )
    if isinstance(n_section, bool) or not isinstance(n_section, (int, np.integer)) or n_section < 0:
        raise ValueError(f"n_section = {n_section!r} is out of range: must be an integer >= 0")
    y0_t: tuple[float, ...] | None = None
    if y0 is not None:
        y0_arr = np.asarray(y0, dtype=float).reshape(-1)
        if y0_arr.shape != (4,) or not np.all(np.isfinite(y0_arr)):
            raise ValueError(f"y0 = {y0!r} is out of range: must be 4 finite numbers (x1, x2, x1', x2')")
        y0_t = tuple(float(x) for x in y0_arr)
    solver_d = dict(solver or {})
    for key in solver_d:
        if key not in _SOLVER_KEYS:
            raise ValueError(f"solver key {key!r} is out of range: must be one of {list(_SOLVER_KEYS)}")
    # Validate the values (a bad one raises ValueError naming it); "auto" is resolved per point by simulate, so
    # it is checked here as the method it picks for the base parameters.
    check = dict(solver_d)
    if check.get("method", "auto") == "auto":
        check["method"] = choose_method(base)[0]
    make_options(**check)
    user = dict(metrics or {})
    if metrics is not None and not isinstance(metrics, Mapping):
        raise ValueError(
            f"metrics = {metrics!r} is out of range: must be a dict name -> callable(Result) -> float"
        )
    for name, fn in user.items():
        if not isinstance(name, str) or not name or name in _RESERVED:
            raise ValueError(
                f"metrics name {name!r} is out of range: must be a non-empty str other than the built-in "
                f"columns {sorted(_RESERVED)}"
            )
        if not callable(fn):
            raise ValueError(f"metrics[{name!r}] = {fn!r} is out of range: must be callable(Result) -> float")
    if executor is not None and workers is not None:
        raise ValueError(f"workers = {workers!r} is out of range: give workers or executor, not both")
    if executor is not None and not isinstance(executor, Executor):
        raise ValueError(f"executor = {executor!r} is out of range: must be a concurrent.futures.Executor")
    if workers is None:
        n_workers = os.cpu_count() or 1
    elif isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise ValueError(f"workers = {workers!r} is out of range: must be an integer >= 1")
    else:
        n_workers = int(workers)

    user_names = tuple(user)
    metric_items = tuple(user.items())
    solver_items = tuple(sorted(solver_d.items()))
    n = len(values)
    outcomes: list[_PointOutcome | None] = [None] * n
    params_list: list[Params | None] = [None] * n
    tasks: list[_PointTask] = []
    for i, v in enumerate(values):
        try:
            p = point_params(base, v)
        except ValueError as e:
            outcomes[i] = _failed(i, _error_text(e), user_names)
            continue
        params_list[i] = p
        tasks.append(
            _PointTask(i, p, t_end_f, t_settle_f, dt, int(n_section), y0_t, solver_items, metric_items)
        )

    bar = _Progress(n, progress)
    failed = sum(1 for o in outcomes if o is not None)
    done = failed
    bar.update(done, failed)
    interrupted = False

    def store(o: _PointOutcome) -> None:
        nonlocal done, failed
        outcomes[o.index] = o
        done += 1
        failed += bool(o.error)
        bar.update(done, failed)

    own_pool: ThreadPoolExecutor | None = None
    if executor is None and n_workers > 1 and len(tasks) > 1:
        own_pool = ThreadPoolExecutor(
            max_workers=min(n_workers, len(tasks)), thread_name_prefix="vibrodrill-sweep"
        )
    pool: Executor | None = executor if executor is not None else own_pool
    clean_exit = False
    try:
        if pool is None:
            for task in tasks:
                store(_evaluate_point(task))
        else:
            pending: dict[Future[_PointOutcome], int] = {}
            try:
                for task in tasks:
                    pending[pool.submit(_evaluate_point, task)] = task.index
                while pending:
                    finished, _ = wait(pending, timeout=0.25, return_when=FIRST_COMPLETED)
                    for f in finished:
                        del pending[f]
                        store(f.result())
                    bar.update(done, failed)
            except BaseException:
                for f in pending:
                    f.cancel()
                for f in pending:  # keep what finished meanwhile, without waiting for the rest
                    if f.done() and not f.cancelled() and f.exception() is None:
                        store(f.result())
                raise
        clean_exit = True
    except KeyboardInterrupt:
        interrupted = True
        clean_exit = True
    finally:
        if own_pool is not None:
            own_pool.shutdown(wait=clean_exit and not interrupted, cancel_futures=True)

    if interrupted:
        left = sum(1 for o in outcomes if o is None)
        message = (
            f"sweep interrupted: {n - left} of {n} points done, {left} marked ok=False, error='interrupted'"
        )
        bar.note(message)
        warnings.warn(message, RuntimeWarning, stacklevel=2)
        for i in range(n):
            if outcomes[i] is None:
                outcomes[i] = _failed(i, "interrupted", user_names)
    else:
        bar.update(done, failed, final=True)

    final = [o for o in outcomes if o is not None]
    assert len(final) == n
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
            "executor": "serial" if pool is None else type(pool).__name__,
            "workers": None if executor is not None else (1 if pool is None else min(n_workers, len(tasks))),
            "period_max": PERIOD_MAX,
            "period_window": PERIOD_WINDOW,
            "period_rtol": PERIOD_RTOL,
        },
        wall_time=time.perf_counter() - wall_start,
    )


__all__ = [
    "AXES",
    "DERIVED_AXES",
    "FLOAT_METRICS",
    "INT_METRICS",
    "METRICS",
    "PARAM_AXES",
    "REGIMES",
    "SECTIONS",
    "SECTION_AT_SLIP",
    "SweepResult",
    "point_params",
    "sweep",
]
