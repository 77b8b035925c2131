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

from .._support.checks import check_range, check_work, count_at_least, renamed, require
from .._support.display import html_repr, text
from .._support.frozen import ReadOnlyArrays
from .._support.jsonio import jsonable, write_json
from .._support.parallel import ProgressArg
from ..analysis.grid import PAPER_BOX, box_numbers, distance_to_box
from ..core.params import Params, check_axis_names
from . import boundaries as regime_boundaries
from .boundaries import BoundaryCurve
from .boundaries import boundaries as boundary_curves
from .sweep import POINT_BYTES, SweepResult, sweep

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
        The cells of stable periodic vibro-impact operation: ``regime == STABLE_REGIME`` and ok.
    lyapunov : ndarray of float, shape (n_x, n_y), or None
        The largest Lyapunov exponent of each cell [1/s] (NaN where it failed); None when not computed.
    curves : tuple of BoundaryCurve
        The computed boundary curves in the plane (:func:`vibrodrill.boundaries`); empty when not computed.
    box : dict of str to (float, float)
        The paper's claimed box on the plane's axes (``PAPER_BOX``), or the one given.
    numbers : dict of str to float or int
        :func:`box_numbers` of the grid (the box against the stable region), plus ``box_distance_to_<kind>``
        for each kind of boundary curve: the shortest distance from the box to the curve's points [-].
    interrupted : bool
        Ctrl-C stopped the atlas: the cells not reached are ``""``, and the boundary curves are missing (Ctrl-C
        during the map) or those finished only (during the curves).
    settings : dict
        What was computed and how: ``t_end``, ``t_settle``, ``resolution``, ``lyapunov``, ``boundaries`` (and
        the options passed on), the base parameters.
    wall_time : float
        Elapsed time [s].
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


def check_resolution(resolution: Any) -> tuple[int, int]:
    """Values per axis of a two-axis grid: one int for both, or a pair (each >= 2), of at most
    ``_support.checks.MAX_WORK_UNITS`` cells in all."""
    if isinstance(resolution, (tuple, list)):
        if len(resolution) != 2:
            raise ValueError(f"resolution = {resolution!r} is out of range: must be an int or a pair of ints")
        nx, ny = (count_at_least(f"resolution[{k}]", r, 2) for k, r in enumerate(resolution))
    else:
        nx = ny = count_at_least("resolution", resolution, 2)
    check_work("resolution", repr(resolution), nx * ny, POINT_BYTES, "cells")
    return int(nx), int(ny)


def check_plane_box(box: Any, names: tuple[str, str]) -> dict[str, tuple[float, float]]:
    if box is None:
        return {k: v for k, v in PAPER_BOX.items() if k in names}
    if not isinstance(box, Mapping) or set(box) - set(names):
        raise ValueError(f"box = {box!r} is out of range: must be a dict whose keys are among the atlas axes "
                         f"{list(names)} -> (low, high)")
    return {name: check_range(f"box[{name!r}]", rng) for name, rng in box.items()}


def atlas(
    base: Params | None = None,
    axes: Mapping[str, tuple[float, float]] | None = None,
    resolution: int | tuple[int, int] = 12,
    t_end: float = 60.0,
    *,
    t_settle: float | None = None,
    lyapunov: bool = True,
    boundaries: bool = True,
    boundary_options: Mapping[str, Any] | None = None,
    box: Mapping[str, tuple[float, float]] | None = None,
    solver: Mapping[str, Any] | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg = None,
) -> Atlas:
    """The regime atlas of a design plane: where the drill hammers periodically and stably, and the paper's box.

    Parameters
    ----------
    base : Params, optional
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
        fold, period doubling, Neimark-Sacker, grazing; each checked by simulation there). Default True; it costs
        about as much as the map (a minute for the committed atlases).
    boundary_options : dict, optional
        Passed on to :func:`vibrodrill.boundaries` (``seeds``, ``max_points``, ...), and checked by it
        (``studies.boundaries.check_search``) before the map runs; refused with ``boundaries=False``.
    box : dict of str to (float, float), optional
        The box to measure (default ``PAPER_BOX`` on the axes it names).
    solver : dict, optional
        Solver options of every run, as for :func:`vibrodrill.sweep`.
    executor, workers, progress
        Where and how the cells run and what is shown, as for :func:`vibrodrill.sweep` (``workers`` and
        ``progress`` also for the boundary curves).

    Returns
    -------
    Atlas

    Raises
    ------
    TypeError
        For ``base`` not a ``Params``.
    ValueError
        For a bad argument: the message names it, its value and the valid range (an unknown axis name, a range
        with ``low >= high``, a resolution below 2 or of more cells than ``_support.checks.MAX_WORK_UNITS``, a
        value that puts a cell's parameters out of range, a bad boundary option). Every argument, the boundary
        options included, is checked before the first run.

    Notes
    -----
    The stable region is the cells the sweep's one classifier calls ``"periodic_vibro_impact"``: impacts in the
    tail, and both Poincare sections (the bit's ``x1`` at each stick end, the bit velocity at each impact)
    repeating with period 1 to ``sweeps.PERIOD_RTOL``. That is attraction as simulated from the paper's launch
    (the cold map), not a proof of uniqueness: a cell can hold a second attractor (:func:`vibrodrill.basins`).
    A cell that settles slowly reads ``"irregular"`` (with the exponent: ``"quasi_periodic"`` or ``"chaotic"``) at
    a short ``t_end``.

    Ctrl-C stops the atlas cleanly, as it stops a sweep: the finished cells are kept, the others have regime
    ``""``; during the map the boundary curves are not computed, during the curves those finished are kept;
    ``interrupted`` is True and a ``RuntimeWarning`` says so.
    """
    wall_start = time.perf_counter()
    base_p = Params() if base is None else require("base", base, Params)
    ranges = check_plane_axes(DEFAULT_AXES if axes is None else axes)
    names: tuple[str, str] = tuple(ranges)  # type: ignore[assignment]
    nx, ny = check_resolution(resolution)
    box_d = check_plane_box(box, names)
    if not isinstance(lyapunov, bool):
        raise ValueError(f"lyapunov = {lyapunov!r} is out of range: must be True or False")
    if not isinstance(boundaries, bool):
        raise ValueError(f"boundaries = {boundaries!r} is out of range: must be True or False")
    if boundary_options is not None and not isinstance(boundary_options, Mapping):
        raise ValueError(f"boundary_options = {boundary_options!r} is out of range: must be a dict")
    # Refused before the sweep, not after minutes of it: only boundaries' own tuning options (the atlas passes
    # the base, the plane and its progress and workers itself).
    tunable = sorted(set(inspect.signature(regime_boundaries.boundaries).parameters)
                     - {"base", "axes", "progress", "workers"})
    for key in boundary_options or {}:
        if key not in tunable:
            raise ValueError(f"boundary_options[{key!r}] is out of range: must be one of {tunable}")
    if boundary_options and not boundaries:  # an option for a stage that does not run is refused, not ignored
        raise ValueError(f"boundary_options = {dict(boundary_options)!r} is out of range: only with boundaries=True")
    if boundaries:  # the boundaries' own checks (values, the box against the parameters' ranges), before the map
        options = dict(boundary_options or {})
        try:
            regime_boundaries.check_search(base_p, ranges, **options, workers=workers, progress=progress)
        except ValueError as e:
            raise renamed(e, {k: (f"boundary_options[{k!r}]", f"the boundaries' {k}") for k in options}) from None
    with_lyapunov = lyapunov
    with_boundaries = boundaries
    x = np.linspace(*ranges[names[0]], nx)
    y = np.linspace(*ranges[names[1]], ny)

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"sweep interrupted", category=RuntimeWarning)
        s = sweep(
            base_p, grid={names[0]: x, names[1]: y}, t_end=t_end, t_settle=t_settle, solver=solver,
            executor=executor, workers=workers, progress=progress, lyapunov=with_lyapunov,
        )
    interrupted = s.interrupted
    reached = ~(s.column("error") == "interrupted")
    regimes = np.where(s.ok, s.column("regime"), np.where(reached, "failed", "")).reshape(nx, ny)
    stable = (s.ok & (s.column("regime") == STABLE_REGIME)).reshape(nx, ny)
    lyap = np.asarray(s.as_grid("lyapunov"), dtype=float) if with_lyapunov else None

    curves: tuple[BoundaryCurve, ...] = ()
    curves_note = ", boundary curves not computed" if with_boundaries else ""
    if with_boundaries and not interrupted:
        options = {"progress": progress, "workers": workers, **dict(boundary_options or {})}
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            curves = tuple(boundary_curves(base_p, axes=ranges, **options))
        for w in caught:  # Ctrl-C inside boundaries returns the curves it finished, and says so in a warning
            if issubclass(w.category, RuntimeWarning) and "boundaries interrupted" in str(w.message):
                interrupted = True
                curves_note = f", {len(curves)} boundary curves finished ({w.message})"
            else:
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        curves_note = curves_note if interrupted else ""
    if interrupted:
        warnings.warn(
            f"atlas interrupted: {int(np.sum(reached))} of {reached.size} cells done" + curves_note,
            RuntimeWarning,
            stacklevel=2,
        )

    numbers: dict[str, float] = {}
    if len(box_d) == 2:
        box_xy = (box_d[names[0]], box_d[names[1]])
        numbers = box_numbers(x, y, stable, box_xy, reached.reshape(nx, ny))
        numbers.update(_curve_distances(curves, box_xy))
    return Atlas(
        axes=names,
        values=(x, y),
        sweep=s,
        regimes=regimes,
        stable=stable,
        lyapunov=lyap,
        curves=curves,
        box=box_d,
        numbers=numbers,
        interrupted=interrupted,
        settings={
            "t_end": s.settings["t_end"],
            "t_settle": s.settings["t_settle"],
            "resolution": (nx, ny),
            "ranges": {k: list(v) for k, v in ranges.items()},
            "lyapunov": with_lyapunov,
            "boundaries": with_boundaries,
            "boundary_options": dict(boundary_options or {}),
            "solver": s.settings["solver"],
            "workers": s.settings["workers"],
            "stable_regime": STABLE_REGIME,
            "base_params": base_p,
        },
        wall_time=time.perf_counter() - wall_start,
    )


__all__ = ["DEFAULT_AXES", "STABLE_REGIME", "Atlas", "atlas"]
