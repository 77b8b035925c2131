"""The design atlas: the regime map of a design plane, the region of stable periodic vibro-impact operation, the
computed boundary curves over it, the largest Lyapunov exponent, and how far the paper's claimed box lies from the
stable region (paper section 3.2.4 and the conclusions, section 5).

The map is one cold :func:`vibrodrill.sweep` over the grid (the regime of every cell from the one classifier,
``analysis.classify``); the stable region is exactly the cells that sweep calls ``"periodic_vibro_impact"``; the
paper's box is measured against those cells (:func:`box_numbers`), so every number the atlas reports can be
recomputed from its table.

>>> import vibrodrill as vd
>>> a = vd.atlas(vd.Params(), axes={"beta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)}, resolution=8)  # doctest: +SKIP
>>> a.numbers["box_share_stable"], a.numbers["box_distance_to_stable"]                                # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import time
import warnings
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._support.checks import check_range, check_resolution, count_at_least, renamed, require
from .._support.display import html_repr, text
from .._support.frozen import ReadOnlyArrays
from .._support.jsonio import jsonable, write_json
from .._support.parallel import ProgressArg
from .._support.renamed import renamed_arguments, renamed_keys
from ..analysis.grid import PAPER_BOX, box_numbers, distance_to_box
from ..core.params import Params, check_axis_names
from . import boundaries as regime_boundaries
from .boundaries import BoundaryCurve
from .boundaries import boundaries as boundary_curves
from .census import CensusMap, CensusOptions, census_map
from .sweep import POINT_BYTES, SweepResult, sweep, write_table_csv

#: The regime of stable periodic vibro-impact operation: the bit sticks or slows, the striker hits it once per
#: cycle and the motion repeats (the paper's "stable vibro-impact process", section 4.2.3).
STABLE_REGIME = "periodic_vibro_impact"
#: The default design plane: the paper's two ratios, around its box.
DEFAULT_AXES: dict[str, tuple[float, float]] = {"beta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)}


@dataclass(frozen=True, eq=False, repr=False)
class Atlas(ReadOnlyArrays):
    """The outcome of :func:`atlas` (every array read-only).

    Attributes
    ----------
    axes : tuple of (str, str)
        The design plane's axes: the first on the horizontal axis (the grid's slow axis), the second vertical.
    values : tuple of (ndarray, ndarray)
        The grid values of each axis [SI].
    sweep : SweepResult
        The cold sweep of the grid (its table has a ``"lyapunov"`` column [1/s] when the exponent was computed).
    regimes : ndarray of str, shape (n_x, n_y)
        Each cell's regime (``"failed"`` where the run raised, ``""`` where Ctrl-C stopped the sweep before it).
    stable : ndarray of bool, shape (n_x, n_y)
        The cells of stable periodic vibro-impact operation: with the census, where a stable orbit with one first
        touch per period exists (``settings["stable_by"] == "existence"``); without, where the launch from rest
        reads ``regime == STABLE_REGIME`` (``"from_rest"``).
    lyapunov : ndarray of float, shape (n_x, n_y), or None
        The largest Lyapunov exponent of each cell [1/s] (NaN where it failed); None when not computed.
    curves : tuple of BoundaryCurve
        The computed boundary curves in the plane (:func:`vibrodrill.boundaries`); empty when not computed.
    box : dict of str to (float, float)
        The paper's claimed box on the plane's axes (``PAPER_BOX``), or the one given.
    numbers : dict of str to float or int
        :func:`box_numbers` of the grid (the box against the stable region), plus ``box_distance_to_<kind>``
        for each kind of boundary curve: the shortest distance from the box to the curve's points [-];
        ``sweep_stable_cells``: the cells the sweep from rest reads ``STABLE_REGIME``; with the census also
        ``reached_box_share_stable``, ``reached_stable_cells``, ... (the same numbers for the cells whose launch
        from rest reaches a stable orbit), ``coexisting_cells`` and ``box_cells_coexisting``.
    interrupted : bool
        Ctrl-C stopped the atlas: the cells not reached are ``""``, and the boundary curves are missing (Ctrl-C
        during the map) or those finished only (during the curves).
    settings : dict
        What was computed and how: ``t_end``, ``t_settle``, ``resolution``, ``lyapunov``, ``boundaries`` (and
        the options passed on), the base parameters.
    wall_time : float
        Elapsed time [s].
    census : CensusMap or None
        The census of every cell (None without it).
    reached_from_rest : ndarray of bool, shape (n_x, n_y), or None
        With the census: the launch from rest ends on a stable periodic vibro-impact orbit.
    coexisting : ndarray of bool, shape (n_x, n_y), or None
        With the census: two attractors or more were found (stable orbits, and what the launches end on besides).
    """

    axes: tuple[str, str]
    values: tuple[np.ndarray, np.ndarray]
    sweep: SweepResult
    regimes: np.ndarray
    stable: np.ndarray
    lyapunov: np.ndarray | None
    curves: tuple[BoundaryCurve, ...]
    box: dict[str, tuple[float, float]]
    numbers: dict[str, float]
    interrupted: bool
    settings: dict[str, Any]
    wall_time: float
    census: CensusMap | None = None
    reached_from_rest: np.ndarray | None = None
    coexisting: np.ndarray | None = None

    def __repr__(self) -> str:
        return (
            f"Atlas(axes={self.axes}, shape={self.stable.shape}, stable={int(np.sum(self.stable))}, "
            f"curves={len(self.curves)}, lyapunov={self.lyapunov is not None}, interrupted={self.interrupted})"
        )

    _repr_html_ = html_repr

    def _display_rows(self) -> list[tuple[str, Any]]:
        x, y = self.values
        return [("axes", text(f"{self.axes[0]} {x.min():.6g} to {x.max():.6g}, {self.axes[1]} {y.min():.6g} to "
                              f"{y.max():.6g}")), ("shape", self.stable.shape),
                ("box", text(", ".join(f"{k} {lo:.6g} to {hi:.6g}" for k, (lo, hi) in self.box.items()))),
                ("numbers", self.numbers), ("curves", text(", ".join(str(c.kind) for c in self.curves) or "none")),
                ("lyapunov", self.lyapunov is not None), ("interrupted", self.interrupted),
                ("wall_time", text(f"{self.wall_time:.3g} s"))]

    def summary(self) -> dict[str, Any]:
        """The atlas's answer as plain data (JSON-ready): the box, the numbers, the stable region's extent, the
        count of each regime, the curves (kind and points), what was computed and how long it took."""
        x, y = self.values
        ix, iy = np.nonzero(self.stable)
        extent = (
            {self.axes[0]: [float(x[ix].min()), float(x[ix].max())],
             self.axes[1]: [float(y[iy].min()), float(y[iy].max())]}
            if ix.size else {}
        )
        counts: dict[str, int] = {}
        for r in self.regimes.ravel():
            counts[str(r) or "not_reached"] = counts.get(str(r) or "not_reached", 0) + 1
        settings = {k: v for k, v in self.settings.items() if k != "base_params"}
        return {
            "axes": list(self.axes),
            "values": {self.axes[0]: [float(v) for v in x], self.axes[1]: [float(v) for v in y]},
            "box": {k: list(v) for k, v in self.box.items()},
            "numbers": jsonable(self.numbers),
            "stable_extent": extent,
            "regime_counts": dict(sorted(counts.items())),
            "curves": [
                {"kind": str(c.kind), "points": np.asarray(c.points, dtype=float).tolist()} for c in self.curves
            ],
            "lyapunov": self.lyapunov is not None,
            "interrupted": self.interrupted,
            "settings": jsonable(settings),
            "base_params": jsonable(dataclasses.asdict(self.settings["base_params"])
                                    if self.settings.get("base_params") is not None else {}),
            "wall_time": float(self.wall_time),
        }

    def to_json(self, path: str | Path) -> None:
        """Write :meth:`summary` as strict JSON (NaN and infinities written as ``null``)."""
        write_json(path, self.summary())

    def table(self) -> dict[str, np.ndarray]:
        """One row per cell: the sweep's table, then (with the census) ``stable_orbit`` (a stable period-1
        vibro-impact orbit exists), ``reached_from_rest``, ``coexisting``, ``orbits`` and ``stable_orbits`` (counts),
        and of the stable period-1 orbit with the largest basin: ``orbit_max_multiplier`` [-], ``orbit_blow`` (the
        striker's velocity at first touch) [m/s], ``orbit_sticks`` and ``orbit_basin_share`` (NaN / -1 without)."""
        t = dict(self.sweep.table)
        if self.census is None:
            return t
        cells = list(self.census.cells.ravel())
        best = [next((o for o in c.orbits if o.vibro_impact), None) if c is not None else None for c in cells]
        t["stable_orbit"] = np.array([o is not None for o in best], dtype=bool)
        t["reached_from_rest"] = np.asarray(self.census.grid("reached_from_rest")).ravel()
        t["coexisting"] = np.asarray(self.census.grid("coexisting")).ravel()
        t["orbits"] = np.array([len(c.orbits) if c is not None else -1 for c in cells], dtype=np.int64)
        t["stable_orbits"] = np.array([sum(o.stable for o in c.orbits) if c is not None else -1 for c in cells],
                                      dtype=np.int64)
        t["orbit_max_multiplier"] = np.array([float(np.max(np.abs(o.multipliers))) if o else math.nan
                                              for o in best])
        t["orbit_blow"] = np.array([float(o.impact_velocity[0]) if o else math.nan for o in best])
        t["orbit_sticks"] = np.array([o.sticks if o else -1 for o in best], dtype=np.int64)
        t["orbit_basin_share"] = np.array([o.basin_share if o else math.nan for o in best])
        return t

    def to_csv(self, path: str | Path) -> None:
        """:meth:`table` as CSV, one row per cell (as ``SweepResult.to_csv`` writes a table)."""
        write_table_csv(path, self.table())


# ------------------------------------------------------------------------------------------ the box, in numbers


def _curve_distances(
    curves: Sequence[BoundaryCurve], box: tuple[tuple[float, float], tuple[float, float]]
) -> dict[str, float]:
    out: dict[str, float] = {}
    for c in curves:
        pts = np.asarray(c.points, dtype=float).reshape(-1, 2)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if not pts.size:
            continue
        d = float(distance_to_box(pts[:, 0], pts[:, 1], *box).min())
        key = f"box_distance_to_{c.kind}"
        out[key] = min(out.get(key, math.inf), d)
    return out


# ------------------------------------------------------------------------------------------------- the atlas


def check_plane_axes(axes: Any) -> dict[str, tuple[float, float]]:
    if not isinstance(axes, Mapping) or len(axes) != 2:
        raise ValueError(f"axes = {axes!r} is out of range: must be a dict of two axis names -> (low, high)")
    names = tuple(axes)
    check_axis_names(names, "atlas")
    return {name: check_range(f"axes[{name!r}]", axes[name]) for name in names}


def check_plane_box(box: Any, names: tuple[str, str]) -> dict[str, tuple[float, float]]:
    if box is None:
        return {k: v for k, v in PAPER_BOX.items() if k in names}
    if not isinstance(box, Mapping) or set(box) - set(names):
        raise ValueError(f"box = {box!r} is out of range: must be a dict whose keys are among the atlas axes "
                         f"{list(names)} -> (low, high)")
    return {name: check_range(f"box[{name!r}]", rng) for name, rng in box.items()}


#: The census settings of an atlas cell by default (``census_options``): period up to 2 on the contact section, 6
#: launches of 30 s, Newton for 8 iterations per start (a start that converges takes 3-6 here), and up to 2 rounds
#: of continuation across the grid (both ways along each axis); about 2 s of CPU per impacting cell.
DEFAULT_CENSUS: dict[str, Any] = {"max_period": 2, "launches": 6, "rounds": 2,
                                  "options": CensusOptions(max_iter=8)}


@dataclass(frozen=True)
class _Plan:
    """An atlas's arguments, checked."""

    base: Params
    ranges: dict[str, tuple[float, float]]
    names: tuple[str, str]
    x: np.ndarray
    y: np.ndarray
    box: dict[str, tuple[float, float]]
    census: dict[str, Any] | None
    boundaries: dict[str, Any] | None


def _check_flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} = {value!r} is out of range: must be True or False")
    return value


def _check_options(name: str, options: Any, allowed: Sequence[str]) -> dict[str, Any]:
    """A dict of options passed on, refused before any work if it names an option the callee does not tune."""
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ValueError(f"{name} = {options!r} is out of range: must be a dict")
    for key in options:
        if key not in allowed:
            raise ValueError(f"{name}[{key!r}] is out of range: must be one of {sorted(allowed)}")
    return dict(options)


def _plan(params: Any, axes: Any, resolution: Any, box: Any, lyapunov: Any, boundaries: Any,
          boundary_options: Any, census: Any, census_options: Any, workers: Any, progress: Any) -> _Plan:
    base_p = Params() if params is None else require("params", params, Params)
    ranges = check_plane_axes(DEFAULT_AXES if axes is None else axes)
    names: tuple[str, str] = tuple(ranges)  # type: ignore[assignment]
    nx, ny = check_resolution(resolution, POINT_BYTES)
    box_d = check_plane_box(box, names)
    _check_flag("lyapunov", lyapunov)
    # only boundaries' own tuning options: the atlas passes the base, the plane and its progress and workers itself
    tunable = set(inspect.signature(regime_boundaries.boundaries).parameters) - {"params", "axes", "progress",
                                                                                     "workers"}
    if isinstance(boundary_options, Mapping):  # boundaries' renamed arguments, by their old names too
        boundary_options = renamed_keys(regime_boundaries.boundaries, "boundary_options", dict(boundary_options),
                                        tunable)
    curves = _check_options("boundary_options", boundary_options, sorted(tunable))
    if curves and not _check_flag("boundaries", boundaries):  # an option for a stage that does not run is refused
        raise ValueError(f"boundary_options = {curves!r} is out of range: only with boundaries=True")
    if boundaries:  # the boundaries' own checks (values, the box against the parameters' ranges), before the map
        try:
            regime_boundaries.check_search(base_p, ranges, **curves, workers=workers, progress=progress)
        except ValueError as e:
            raise renamed(e, {k: (f"boundary_options[{k!r}]", f"the boundaries' {k}") for k in curves}) from None
    cens = {**DEFAULT_CENSUS, **_check_options("census_options", census_options, sorted(DEFAULT_CENSUS))}
    if _check_flag("census", census):
        if not base_p.impact:
            raise ValueError("census = True is out of range with params.impact = False: the census needs impacts "
                             "(pass census=False)")
        count_at_least("census_options['max_period']", cens["max_period"], 1)
        count_at_least("census_options['launches']", cens["launches"], 0)
        count_at_least("census_options['rounds']", cens["rounds"], 0)
        require("census_options['options']", cens["options"], CensusOptions).checked()
    return _Plan(base_p, ranges, names, np.linspace(*ranges[names[0]], nx), np.linspace(*ranges[names[1]], ny),
                 box_d, cens if census else None, curves if _check_flag("boundaries", boundaries) else None)


def _map(plan: _Plan, t_end: float, t_settle: float | None, lyapunov: bool, solver: Any,
         executor: Executor | None, workers: int | None, progress: ProgressArg) -> SweepResult:
    """The regime map: one cold sweep of the grid from the paper's launch."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"sweep interrupted", category=RuntimeWarning)
        return sweep(plan.base, grid={plan.names[0]: plan.x, plan.names[1]: plan.y}, t_end=t_end, t_settle=t_settle,
                     solver=solver, executor=executor, workers=workers, progress=progress, lyapunov=lyapunov)


def _census(plan: _Plan, t_end: float, executor: Executor | None, workers: int | None,
            progress: ProgressArg) -> CensusMap:
    """The census of every cell, continued across the grid; its run from rest is as long as the map's."""
    c = dict(plan.census or {})
    opts = dataclasses.replace(c.pop("options"), t_rest=t_end)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"census interrupted", category=RuntimeWarning)
        return census_map(plan.base, {plan.names[0]: plan.x, plan.names[1]: plan.y}, options=opts, executor=executor,
                          workers=workers, progress=progress, **c)


def _curves(plan: _Plan, workers: int | None, progress: ProgressArg) -> tuple[tuple[BoundaryCurve, ...], str]:
    """The boundary curves, and the note of an interrupt inside them ("" when none)."""
    options = {"progress": progress, "workers": workers, **(plan.boundaries or {})}
    note = ""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        curves = tuple(boundary_curves(plan.base, axes=plan.ranges, **options))
    for w in caught:  # Ctrl-C inside boundaries returns the curves it finished, and says so in a warning
        if issubclass(w.category, RuntimeWarning) and "boundaries interrupted" in str(w.message):
            note = f", {len(curves)} boundary curves finished ({w.message})"
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return curves, note


def _numbers(plan: _Plan, stable: np.ndarray, by_sweep: np.ndarray, done: np.ndarray,
             from_rest: np.ndarray | None, coexisting: np.ndarray | None,
             curves: Sequence[BoundaryCurve]) -> dict[str, float]:
    """The box against the stable region (by existence when there is a census), against the cells whose launch from
    rest reaches a stable orbit, and the coexistence counts."""
    if len(plan.box) != 2:
        return {}
    box_xy = (plan.box[plan.names[0]], plan.box[plan.names[1]])
    numbers = box_numbers(plan.x, plan.y, stable, box_xy, done)
    if from_rest is not None:
        rest = box_numbers(plan.x, plan.y, from_rest, box_xy, done)
        numbers.update({f"reached_{k}": v for k, v in rest.items() if "stable" in k})
    numbers["sweep_stable_cells"] = float(np.sum(by_sweep & done))
    if coexisting is not None:
        X, Y = np.meshgrid(plan.x, plan.y, indexing="ij")
        (bx0, bx1), (by0, by1) = box_xy
        inside = (bx0 <= X) & (bx1 >= X) & (by0 <= Y) & (by1 >= Y) & done
        numbers["coexisting_cells"] = float(np.sum(coexisting & done))
        numbers["box_cells_coexisting"] = float(np.sum(coexisting & inside))
    numbers.update(_curve_distances(curves, box_xy))
    return numbers


@renamed_arguments(base="params")
def atlas(
    params: Params | None = None,
    axes: Mapping[str, tuple[float, float]] | None = None,
    resolution: int | tuple[int, int] = 12,
    t_end: float = 60.0,
    *,
    t_settle: float | None = None,
    lyapunov: bool = True,
    boundaries: bool = True,
    boundary_options: Mapping[str, Any] | None = None,
    census: bool = True,
    census_options: Mapping[str, Any] | None = None,
    box: Mapping[str, tuple[float, float]] | None = None,
    solver: Mapping[str, Any] | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg = None,
) -> Atlas:
    """The regime atlas of a design plane: where the drill hammers periodically and stably, and the paper's box.

    Parameters
    ----------
    params : Params, optional
        Everything but the two axes (default ``Params()``: the paper's case at the default gap and ``v_cr``).
    axes : dict of two str to (float, float)
        Axis name -> ``(low, high)`` [SI], any two of ``params.AXES`` (default ``DEFAULT_AXES``: ``beta`` 0.1-1.0
        and ``frequency_ratio`` 0.6-1.0); the first is drawn horizontally. ``beta = m2/m1`` sets ``m2`` and
        ``frequency_ratio = omega2/omega1`` sets ``k2`` (:meth:`Params.with_axes`).
    resolution : int or (int, int)
        Values per axis, evenly spaced over each range, ends included (>= 2).
    t_end : float
        Simulated time of every cell [s], from the paper's launch; measured over ``[t_settle, t_end]``.
    t_settle : float, optional
        Start of the measured tail [s] (default ``t_end / 2``).
    lyapunov : bool
        Compute the largest Lyapunov exponent of every cell (``sweep(lyapunov=True)``: the second panel, and
        ``"chaotic"`` or ``"quasi_periodic"`` where the sections alone read irregular). Default True.
    boundaries : bool
        Compute the boundary curves of the period-1 vibro-impact orbit in the plane (:func:`vibrodrill.boundaries`:
        fold, period doubling, Neimark-Sacker, grazing; each checked by simulation there). Default True.
    boundary_options : dict, optional
        Passed on to :func:`vibrodrill.boundaries` (``resolution``, ``max_points``, ...), and checked by it
        (``studies.boundaries.check_search``) before the map runs; refused with ``boundaries=False``.
    census : bool
        Take the orbit census of every cell (:func:`vibrodrill.studies.census.census_map`: shooting from the run
        from rest, from launches over the state space and from the neighbouring cells' orbits), so that the stable
        region is where a stable periodic vibro-impact orbit exists, whether or not the launch from rest reaches
        it. Default True; False reads the stable region off the launch from rest alone (the sweep's regime).
    census_options : dict, optional
        ``max_period``, ``launches``, ``rounds`` (of continuation) and ``options`` (a ``CensusOptions``) of the
        census (default ``DEFAULT_CENSUS``); the census's run from rest lasts ``t_end``.
    box : dict of str to (float, float), optional
        The box to measure (default ``PAPER_BOX`` on the axes it names).
    solver : dict, optional
        Solver options of every run of the map, as for :func:`vibrodrill.sweep`.
    executor, workers, progress
        Where and how the cells run and what is shown, as for :func:`vibrodrill.sweep` (``workers`` and
        ``progress`` also for the census and the boundary curves).

    Returns
    -------
    Atlas

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        For a bad argument: the message names it, its value and the valid range (an unknown axis name, a range
        with ``low >= high``, a resolution below 2 or of more cells than ``_support.checks.MAX_WORK_UNITS``, a
        value that puts a cell's parameters out of range, a bad boundary option). Every argument, the boundary
        options included, is checked before the first run.

    Notes
    -----
    With the census, a cell is stable when a stable orbit with one first touch of the bit per period exists there
    (``CensusOrbit.vibro_impact``: Newton converged, every Floquet multiplier inside the unit circle), whatever else
    its cycle does (sticks, the striker's extra oscillations); ``reached_from_rest`` says whether the launch from rest
    ends on one, ``coexisting`` whether the census found two attractors or more. The box numbers then use existence
    (``settings["stable_by"]`` says which). Without it, the stable region is the cells the sweep's classifier calls
    ``"periodic_vibro_impact"`` (attraction as simulated from the paper's launch, one trajectory).

    Ctrl-C stops the atlas cleanly, as it stops a sweep: the finished cells are kept, the others have regime
    ``""``; the stages after the one interrupted are skipped, those finished are kept; ``interrupted`` is True and
    a ``RuntimeWarning`` says so.
    """
    wall_start = time.perf_counter()
    plan = _plan(params, axes, resolution, box, lyapunov, boundaries, boundary_options, census, census_options,
                 workers, progress)
    s = _map(plan, t_end, t_settle, lyapunov, solver, executor, workers, progress)
    shape = (plan.x.size, plan.y.size)
    interrupted = s.interrupted
    done = ~(s.column("error") == "interrupted")
    regimes = np.where(s.ok, s.column("regime"), np.where(done, "failed", "")).reshape(shape)
    by_sweep = (s.ok & (s.column("regime") == STABLE_REGIME)).reshape(shape)
    cmap = _census(plan, s.settings["t_end"], executor, workers, progress) if plan.census and not interrupted else None
    if cmap is not None:
        interrupted = cmap.interrupted
        done = done.reshape(shape) & (cmap.cells != None)  # noqa: E711 (an object array: elementwise)
        exists, from_rest = cmap.grid("stable_vibro_impact"), cmap.grid("reached_from_rest")
        coexisting: np.ndarray | None = cmap.grid("coexisting")
    else:
        done = done.reshape(shape)
        exists, from_rest, coexisting = by_sweep, None, None
    curves: tuple[BoundaryCurve, ...] = ()
    note = ", the later stages not computed"
    if plan.boundaries is not None and not interrupted:
        curves, note = _curves(plan, workers, progress)
        interrupted = bool(note)
    if interrupted:
        warnings.warn(f"atlas interrupted: {int(np.sum(done))} of {done.size} cells done" + note, RuntimeWarning,
                      stacklevel=2)
    return Atlas(
        axes=plan.names, values=(plan.x, plan.y), sweep=s, regimes=regimes, stable=exists & done,
        lyapunov=np.asarray(s.as_grid("lyapunov"), dtype=float) if lyapunov else None, curves=curves, box=plan.box,
        numbers=_numbers(plan, exists, by_sweep, done, from_rest, coexisting, curves), interrupted=interrupted,
        settings={
            "t_end": s.settings["t_end"], "t_settle": s.settings["t_settle"], "resolution": shape,
            "ranges": {k: list(v) for k, v in plan.ranges.items()}, "lyapunov": lyapunov,
            "boundaries": plan.boundaries is not None, "boundary_options": dict(plan.boundaries or {}),
            "census": plan.census is not None,
            "census_options": {k: dataclasses.asdict(v) if isinstance(v, CensusOptions) else v
                               for k, v in (plan.census or {}).items()},
            "census_cost": dict(cmap.cost) if cmap is not None else {},
            "census_rounds": list(cmap.gained) if cmap is not None else [],
            "stable_by": "existence" if cmap is not None else "from_rest",
            "solver": s.settings["solver"], "workers": s.settings["workers"], "stable_regime": STABLE_REGIME,
            "base_params": plan.base,
        },
        census=cmap,
        reached_from_rest=from_rest,
        coexisting=coexisting,
        wall_time=time.perf_counter() - wall_start,
    )


__all__ = ["DEFAULT_AXES", "STABLE_REGIME", "Atlas", "atlas"]
