"""Regime boundaries in a plane of two parameters: fold, period-doubling, Neimark-Sacker and grazing curves of the
period-1 vibro-impact orbit, followed by pseudo-arclength continuation of an extended system.

A point of a boundary solves ``P(z; q1, q2) - z = 0`` (the orbit: 3 equations, see
:mod:`vibrodrill.studies.orbits`) and ``g(z; q1, q2) = 0`` (the boundary's test function: 1 equation) in the
5 unknowns ``(z, q1, q2)``, so the solutions form a curve, followed by the same predictor, bordered corrector and
step control as ``continue_orbit(method="arclength")``. The test functions
(:func:`~vibrodrill.studies.orbits.bifurcation_tests`, :func:`~vibrodrill.studies.orbits.grazing_margins`):

* fold: ``det(DP - I)``; period doubling: ``det(DP + I)``;
* Neimark-Sacker: ``det(adj(DP) - I) = prod_{i<j} (lambda_i lambda_j - 1)``, the bialternate-product test (for a
  3x3 ``DP`` the adjugate has the eigenvalues ``lambda_i lambda_j``). Chosen over ``|lambda| - 1`` of the leading
  pair because it is a polynomial in ``DP``'s entries, smooth where the pair turns real or the eigenvalue order
  swaps, and needs no eigenvector; the curve stops where its zero is no longer a complex pair (a neutral saddle);
* grazing: a margin of the orbit that passes through zero where a second contact (``"contact"``: the highest
  free-flight ``x2`` less the gap) or a stick (``"stick"``: the lowest forward-slip bit velocity, or minus the
  stick time) appears at zero depth.

The row of ``g`` in the corrector's Jacobian comes from forward differences (``DP`` itself from the variational
equations), so the corrector converges linearly at a rate near the difference error (~1e-5).
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._core import IntegrationError
from .._support.checks import check_range, check_work, count_at_least, require
from .._support.display import html_repr, short_repr
from .._support.frozen import ReadOnlyArrays
from .._support.parallel import Progress, ProgressArg, check_progress, parallel_map
from .._support.renamed import renamed_arguments
from ..analysis.grid import polyline_distance
from ..core.params import DEFAULT_HOLD, Hold, Params, check_axis_names, check_box, check_hold
from ..core.simulation import simulate
from .census import orbit_census
from .orbits import (
    BRANCH_POINT_BYTES,
    IMPACT_GRAZING_VELOCITY,
    SECTION_AXES,
    Z_SCALE,
    BifurcationPoint,
    MapEvaluation,
    NoConvergence,
    OrbitFamily,
    PeriodicOrbit,
    Steps,
    bifurcation_tests,
    classify_bifurcation,
    continue_orbit,
    correct,
    embed_section,
    event_counts,
    find_periodic_orbit,
    first_touches,
    follow,
    grazing_margins,
    poincare_map,
    tangent,
)

#: The kinds of boundary.
KINDS: tuple[str, ...] = ("fold", "period_doubling", "neimark_sacker", "grazing")
#: Convergence of a test function on a boundary (determinants are O(1); grazing margins in m or m/s).
_G_TOL = 1e-9
#: Forward-difference step of the test function's row, in the scaled unknowns.
_G_STEP = 1e-6
#: Corrector iterations per step: the test function's row comes from differences and near a grazing of the main
#: impact (impact velocity -> 0) the map's second derivatives grow like a square root's, so the corrector
#: converges linearly, at a rate of 0.3-0.6 per iteration there.
_MAX_ITER = 24
#: A step of a boundary curve that converged in at most this many iterations lets the next one grow.
_EASY = 8
#: Convergence of the orbit on a boundary, |P(z) - z| [SI].
_F_TOL = 1e-10
#: A grid orbit this close to a line's earlier run (parameter / box width, z / Z_SCALE) is on that run already.
_SAME_ORBIT = 1e-3
#: Two boundary points of one kind closer than this (in the box scaled to the unit square) are the same curve.
_SAME_CURVE = 0.02


@dataclass(frozen=True)
class BoundaryChecks:
    """How a boundary curve was computed and how well it holds.

    Attributes
    ----------
    max_residual : float
        Largest ``|P(z) - z|`` (infinity norm, SI) over the curve's points.
    max_test : float
        Largest ``|g|`` of the test function over the points.
    confirmed : float
        Fraction of points where the multipliers show the bifurcation
        (:func:`~vibrodrill.studies.orbits.classify_bifurcation`); for a grazing, where the margin is within 1e-6 of
        zero.
    seeds : int
        How many located bifurcation points of the one-parameter runs fell on this curve (>= 1).
    seed_distance : float
        Largest distance of a further seed from the curve, in the box scaled to the unit square (NaN with one
        seed): two seeds of one curve agreeing.
    stopped : tuple of str
        Why each end of the curve stopped (``"left the box"``, ``"step below min_step"``, ``"max_points"``,
        ``"not a complex pair"``, ``"switching sequence changed"``, ``"interrupted"``).
    sides : tuple of SideCheck
        The simulations on either side (:func:`check_sides`). A sample point where no offset gives an orbit on
        both sides (a Neimark-Sacker curve hugging the impact's grazing: one side has no impacting orbit) is
        left out, so ``sides`` can be shorter than asked, or empty.
    """

    max_residual: float
    max_test: float
    confirmed: float
    seeds: int = 1
    seed_distance: float = math.nan
    stopped: tuple[str, ...] = ()
    sides: tuple[SideCheck, ...] = ()

    @property
    def sides_agree(self) -> float:
        """Fraction of the side checks that show the change the curve claims (NaN without side checks)."""
        return float(np.mean([c.agrees for c in self.sides])) if self.sides else math.nan


@dataclass(frozen=True)
class SideCheck(ReadOnlyArrays):
    """Simulation on either side of a boundary curve at one of its points (:func:`check_sides`).

    The two sides are the point moved by ``offset`` (relative to each coordinate's value) along the curve's
    normal, ``-`` and ``+``; each pair below is ``(minus, plus)``.

    Attributes
    ----------
    index : int
        The curve point checked.
    points : ndarray, shape (2, 2)
        The two side points in the curve's axes [SI].
    offset : float
        Relative distance from the curve [-].
    stable : tuple of bool
        Whether the orbit shot on each side is stable (all multipliers inside the unit circle).
    max_multiplier : tuple of float
        Its largest multiplier modulus on each side.
    departure : tuple of float
        Simulation from the side's orbit, first touch perturbed by ``1e-5`` (scaled by ``Z_SCALE``): the
        distance of the last first touch from the orbit over the first one's, after ``periods`` periods (< 1:
        it returns to the orbit, > 1: it leaves it).
    periods : int
        Periods simulated on each side.
    events : tuple of dict
        For a grazing: the event counts along one period of the orbit on each side.
    agrees : bool
        The change the curve claims is seen: for a fold, the pair of orbits it joins exists on one side only
        (shooting from the fold's orbit converges near it there, and fails or lands three times farther away on
        the other side, where a simulation from the fold's orbit also ends farther from it); for a
        period doubling or Neimark-Sacker curve the orbit is
        stable and the simulation returns to it on one side, and unstable and left on the other (for a period
        doubling, also: the motion left for alternates, ``alternation < 0.1``); for a grazing, one period
        simulated from the curve's orbit runs through the margin's event (``"stick"`` or ``"contact_on"``) a
        different number of times on the two sides; for the impact's grazing,
        the orbit strikes faster than ``IMPACT_GRAZING_VELOCITY`` on one side only (on the other it strikes
        slower or shooting finds no impacting orbit).
    alternation : float
        On the unstable side, ``|z_k - z_{k-2}| / |z_k - z_{k-1}|`` over the simulation's last three first
        touches (near 0: a period-2 motion).
    """

    index: int
    points: np.ndarray
    offset: float
    stable: tuple[bool, bool]
    max_multiplier: tuple[float, float]
    departure: tuple[float, float]
    periods: int
    events: tuple[dict[str, int], ...]
    agrees: bool
    alternation: float = math.nan


@dataclass(frozen=True)
class BoundaryCurve(ReadOnlyArrays):
    """A regime boundary in a plane of two parameters (its arrays are read-only).

    Attributes
    ----------
    kind : str
        ``"fold"``, ``"period_doubling"``, ``"neimark_sacker"`` or ``"grazing"``.
    axes : tuple of str
        The two axes (``Params`` fields, ``beta``, ``frequency_ratio``).
    points : ndarray, shape (n, 2)
        The curve, in ``axes`` [SI].
    z : ndarray, shape (n, 3)
        The orbit's section point ``(x1, x1', x2')`` at each point [m, m/s, m/s].
    period : ndarray, shape (n,)
        The orbit's period at each point [s].
    multipliers : ndarray of complex, shape (n, 3)
        Its Floquet multipliers, by decreasing modulus.
    test : ndarray, shape (n,)
        The test function at each point (zero up to the corrector's tolerance).
    events : tuple of str
        The orbit's switching sequence along one period (the same along the curve).
    margin : str
        For a grazing: ``"impact"``, ``"contact"`` or ``"stick"`` (see
        :func:`~vibrodrill.studies.orbits.grazing_margins`); else "".
    n_impacts : int
        First touches per period.
    hold : str
        What a ``beta`` axis kept besides ``m1``.
    checks : BoundaryChecks
    start : BifurcationPoint
        The located point the curve was started from.
    """

    kind: str
    axes: tuple[str, str]
    points: np.ndarray
    z: np.ndarray
    period: np.ndarray
    multipliers: np.ndarray
    test: np.ndarray
    events: tuple[str, ...]
    margin: str
    n_impacts: int
    hold: str
    checks: BoundaryChecks
    start: BifurcationPoint

    __repr__ = short_repr
    _repr_html_ = html_repr


def _test_function(kind: str, margin: str, n_impacts: int) -> Any:
    if kind == "grazing":
        if margin not in ("impact", "contact", "stick"):
            raise ValueError(f"start.margin = {margin!r} is out of range: a grazing boundary needs 'impact', "
                             "'contact' or 'stick'")
        if margin == "impact":
            return lambda e: e.z[2] - IMPACT_GRAZING_VELOCITY
        return lambda e: grazing_margins(e.orbit(n_impacts, 0))[margin]
    return lambda e: bifurcation_tests(e.jacobian)[kind]


def check_axis_box(label: str, axes: tuple[str, ...], box: Any) -> np.ndarray | None:
    """The ``(lo, hi)`` of each axis, one row per axis, from ``{axis: (lo, hi)}`` (``label``: the argument)."""
    if box is None:
        return None
    if not isinstance(box, Mapping) or set(box) != set(axes):
        raise ValueError(f"{label} = {box!r} is out of range: must give (lo, hi) for exactly the axes {axes}")
    return np.array([check_range(f"{label}[{a!r}]", box[a]) for a in axes])


def continue_boundary(
    start: BifurcationPoint,
    kind: str | None = None,
    axes: Sequence[str] = ("beta", "frequency_ratio"),
    box: Mapping[str, Sequence[float]] | None = None,
    step: float = 0.02,
    min_step: float = 1e-4,
    max_step: float = 0.1,
    max_points: int = 100,
    progress: ProgressArg = False,
) -> BoundaryCurve:
    """Follow a boundary in two parameters from a located bifurcation point, in both directions.

    Parameters
    ----------
    start : BifurcationPoint
        From ``continue_orbit(..., method="arclength").points``.
    kind : str, optional
        ``"fold"``, ``"period_doubling"``, ``"neimark_sacker"`` or ``"grazing"`` (default: ``start.kind``).
    axes : pair of str
        The plane (any two of ``Params.AXES``, set through :meth:`Params.with_axes` with ``start.hold``).
    box : dict, optional
        ``{axis: (lo, hi)}`` for both axes, within the parameters' ranges: the curve stops where it leaves it
        (the point outside is dropped, as is the point where its switching sequence changes or, for a
        Neimark-Sacker curve, the pair turns real).
    step, min_step, max_step : float
        Step control in the scaled unknowns (``z / Z_SCALE``, each axis in units of its value at ``start``).
    max_points : int
        The most points in each direction.
    progress : bool or callable
        A progress bar (tqdm) or ``progress(done, total)`` per point.

    Returns
    -------
    BoundaryCurve

    Notes
    -----
    A ``KeyboardInterrupt`` (Ctrl-C) stops the continuation: the points followed so far are returned, the
    interrupted direction (and the backward one, when the forward one was interrupted) has ``"interrupted"`` in
    ``checks.stopped``, and a ``RuntimeWarning`` says how many points were done.

    Raises
    ------
    ValueError
        For a bad argument, or when the start cannot be put on the extended system.
    """
    kind, axes_t, bounds, steps = _check_boundary(start, kind, axes, box, step, min_step, max_step, max_points,
                                                  progress)
    system = _ExtendedSystem(start, kind, axes_t, bounds)
    u0, A0, info0 = system.start_point()
    t0 = tangent(A0, np.eye(5)[3])
    with Progress(2 * steps.max_points, progress, desc=f"{kind} curve", unit="points") as bar:
        _, fwd_info, fwd_stop, _, _ = follow(system.fn, u0, A0, info0, t0, steps, system.inside, 1.0, bar, _MAX_ITER)
        if fwd_stop == "interrupted":  # Ctrl-C: the backward half is not followed
            bwd_info, bwd_stop = [info0], "interrupted"
        else:
            _, bwd_info, bwd_stop, _, _ = follow(system.fn, u0, A0, info0, -t0, steps, system.inside, 1.0, bar,
                                                 _MAX_ITER)
    # follow keeps no point past the box; the start itself, put on the curve, can lie outside it too
    infos = [info for info in bwd_info[:0:-1] + fwd_info if system.in_box(info[0])]
    stops = (bwd_stop, fwd_stop)
    if "interrupted" in stops:
        warnings.warn(f"boundary continuation interrupted: {len(infos)} points done", RuntimeWarning, stacklevel=2)
    return _curve(kind, axes_t, infos, start.orbit.events, start, start.orbit.n_impacts, stops)


def _check_boundary(start: Any, kind: Any, axes: Any, box: Any, step: Any, min_step: Any, max_step: Any,
                    max_points: Any, progress: Any) -> tuple[str, tuple[str, str], np.ndarray | None, Steps]:
    """Every argument of :func:`continue_boundary`, checked before its first map: the box also against the
    parameters' ranges. Returns the kind, the axes, the box's rows and the step control."""
    start = require("start", start, BifurcationPoint)
    kind = start.kind if kind is None else kind
    if kind not in KINDS:
        raise ValueError(f"kind = {kind!r} is out of range: must be one of {list(KINDS)}")
    _test_function(kind, start.margin, start.orbit.n_impacts)  # a grazing start without a margin is refused
    axes_t = tuple(axes)
    if len(axes_t) != 2 or axes_t[0] == axes_t[1]:
        raise ValueError(f"axes = {axes!r} is out of range: must be two different axis names")
    check_axis_names(axes_t, "boundary")
    bounds = check_axis_box("box", axes_t, box)
    if bounds is not None:
        check_box(start.orbit.params, "box", {a: (float(lo), float(hi)) for a, (lo, hi) in zip(axes_t, bounds)},
                  start.hold)
    check_progress(progress)
    # the corrector converges linearly here (see _MAX_ITER), so a step of up to 8 iterations still counts as easy
    steps = dataclasses.replace(Steps.checked(step, min_step, max_step, max_points), easy=_EASY)
    return kind, axes_t, bounds, steps


class _ExtendedSystem:
    """The boundary's extended system ``[P(z; q) - z; g(z; q)] = 0`` in the scaled unknowns ``(z, q1, q2)``: its
    residual and Jacobian (:meth:`fn`), the curve's conditions (:meth:`inside`) and its start."""

    def __init__(self, start: BifurcationPoint, kind: str, axes: tuple[str, str], bounds: np.ndarray | None) -> None:
        orbit = start.orbit
        self.start, self.kind, self.bounds = start, kind, bounds
        self.q0 = [float(getattr(orbit.params, a)) for a in axes]
        self.fam = OrbitFamily(orbit.params, axes, self.q0, start.hold, orbit.n_impacts)
        self.fam.central = True  # near the impact's grazing the forward differences' error slows the corrector 3x
        self.g = _test_function(kind, start.margin, orbit.n_impacts)
        self.impact = kind == "grazing" and start.margin == "impact"
        # on a grazing curve the events its margin measures come and go at zero depth: the rest must stay
        self.ignored = {"stick": {"stick", "slip"}, "contact": {"contact_on", "contact_off"}}.get(
            start.margin if kind == "grazing" else "", set())
        self.sequence = self._sequence(orbit.events)

    def _sequence(self, kinds: tuple[str, ...]) -> tuple[str, ...]:
        return tuple(k for k in kinds if k not in self.ignored)

    def fn(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, tuple[MapEvaluation, float]]:
        """Residual, Jacobian (the test function's row by one-sided differences), convergence measure, and
        what a point keeps."""
        e = self.fam.evaluate(u)
        ge = float(self.g(e))
        row = np.zeros(5)
        if self.impact:
            row[2] = Z_SCALE[2]  # g = x2' - const: its row is exact, no differences
        for j in range(0 if self.impact else 5):
            # one-sided, on the side with the same switching sequence: at a grazing the margin has a kink
            for h in (_G_STEP, -_G_STEP):
                uj = u.copy()
                uj[j] += h
                ej = self.fam.evaluate(uj, dq=False)
                if ej.kinds == e.kinds:
                    break
            row[j] = (float(self.g(ej)) - ge) / h
        A = np.vstack([self.fam.scaled_jacobian(e), row])
        R = np.concatenate([e.residual / Z_SCALE, [ge]])
        err = max(float(np.max(np.abs(e.residual))) / _F_TOL, abs(ge) / _G_TOL)
        return R, A, err, (e, ge)

    def inside(self, u: np.ndarray, info: tuple[MapEvaluation, float]) -> str:
        """Why the curve stops at this point ("" to go on): it left the box, its switching sequence changed, or
        a Neimark-Sacker zero is no longer a complex pair. Such a point is not kept (:func:`follow`)."""
        e = info[0]
        if not self.in_box(e):
            return "left the box"
        if self._sequence(e.kinds) != self.sequence:
            return "switching sequence changed"
        if self.kind == "neimark_sacker" and not classify_bifurcation(np.linalg.eigvals(e.jacobian), self.kind,
                                                                      1e-2):
            return "not a complex pair"
        return ""

    def in_box(self, e: MapEvaluation) -> bool:
        b = self.bounds
        return b is None or bool(np.all((b[:, 0] <= e.q) & (e.q <= b[:, 1])))

    def start_point(self) -> tuple[np.ndarray, np.ndarray, tuple[MapEvaluation, float]]:
        """The start put on the extended system (the second axis held): ``(u0, A0, info0)``."""
        fix_q2 = np.zeros(5)
        fix_q2[4] = 1.0
        try:
            u0, A0, info0, _ = correct(self.fn, self.fam.pack(self.start.orbit.z, self.q0), fix_q2, 1.0, _MAX_ITER)
        except NoConvergence as exc:
            s = self.start
            raise ValueError(f"start = {self.kind} at {s.axis} = {s.value:g} is out of range: the extended system "
                             f"did not converge there ({exc})") from None
        return u0, A0, info0


def _curve(kind: str, axes: tuple[str, str], infos: list[tuple[MapEvaluation, float]], events: tuple[str, ...],
           start: BifurcationPoint, n: int, stops: tuple[str, ...]) -> BoundaryCurve:
    es = [e for e, _ in infos]
    tests = np.array([ge for _, ge in infos])
    mult = np.array([np.sort_complex(np.linalg.eigvals(e.jacobian))[::-1] for e in es]).reshape(-1, 3)
    mult = np.array([m[np.argsort(-np.abs(m))] for m in mult]).reshape(-1, 3)
    if kind == "grazing":
        confirmed = float(np.mean(np.abs(tests) < 1e-6)) if tests.size else 0.0
    else:
        confirmed = float(np.mean([classify_bifurcation(m, kind) for m in mult])) if tests.size else 0.0
    checks = BoundaryChecks(
        max_residual=float(max((np.max(np.abs(e.residual)) for e in es), default=math.nan)),
        max_test=float(np.max(np.abs(tests))) if tests.size else math.nan,
        confirmed=confirmed, stopped=stops)
    return BoundaryCurve(kind, axes, np.array([e.q for e in es]).reshape(-1, 2),
                         np.array([e.z for e in es]).reshape(-1, 3), np.array([e.period for e in es]), mult,
                         tests, events, start.margin, n, start.hold, checks, start)


def _distance(curve: BoundaryCurve, point: np.ndarray, span: np.ndarray) -> float:
    """Distance from ``point`` to the curve's polyline, in the box scaled to the unit square."""
    scale = span[:, 1] - span[:, 0]
    return polyline_distance((curve.points - span[:, 0]) / scale, (point - span[:, 0]) / scale)


@renamed_arguments(base="params", seeds="resolution")
def boundaries(
    params: Params,
    axes: Mapping[str, Sequence[float]],
    resolution: int = 6,
    n_impacts: int = 1,
    hold: Hold = DEFAULT_HOLD,
    max_points: int = 100,
    verify: int = 3,
    workers: int | None = None,
    progress: ProgressArg = None,
) -> tuple[BoundaryCurve, ...]:
    """Every fold, period-doubling, Neimark-Sacker and grazing boundary of the period-``n_impacts`` orbit found in
    a box of two parameters, clipped to the box.

    Seeds: a ``resolution`` x ``resolution`` grid over the box, at each node of which an orbit census
    (:func:`vibrodrill.orbit_census`: shooting from the run from rest and from ``SEED_LAUNCHES`` space-filling
    launches) finds the period-``n_impacts`` orbits, stable or not; from each orbit found on a grid line that no
    earlier run of the line passed through, ``continue_orbit(method="arclength")`` runs along that line to both
    edges of the box. Every bifurcation and switching change located on those runs starts a
    :func:`continue_boundary`, unless it lies on a curve of its kind already (then it counts as a further seed of
    that curve: ``checks.seeds``, ``checks.seed_distance``).

    Parameters
    ----------
    params : Params
        The base scene: everything but the two axes, with ``impact=True``.
    axes : dict
        ``{axis: (lo, hi)}`` for two axes, e.g. ``{"beta": (0.25, 0.6), "frequency_ratio": (0.65, 0.9)}``.
    resolution : int
        Lines per axis of the seeding grid (>= 2).
    n_impacts : int
        First touches per period of the orbit followed.
    hold : {"k2", "frequency_ratio"}
        What a ``beta`` axis keeps besides ``m1`` (``params.DEFAULT_HOLD``).
    max_points : int
        The most points of each curve in each direction.
    verify : int
        Points of each curve where :func:`check_sides` simulates either side (``checks.sides``); 0: none.
    workers : int, optional
        Threads for the seeding, the one-parameter runs and the side checks (the solver releases the GIL);
        default ``os.cpu_count()``. The curves are followed one after the other (each new one is first compared
        with those found).
    progress : bool, None or callable
        Progress bars (tqdm) for each stage (by default where a person watches: a terminal or a notebook; see
        :func:`vibrodrill.sweep`), or ``progress(done, total)``.

    Returns
    -------
    tuple of BoundaryCurve
        By kind, in the order of ``KINDS``.

    Notes
    -----
    A ``KeyboardInterrupt`` (Ctrl-C) stops the work cleanly: the curves finished so far (and the part followed
    of the one it cut short, ``"interrupted"`` in its ``checks.stopped``) are returned and a ``RuntimeWarning``
    says in which stage it stopped.
    """
    search = check_search(params, axes, resolution, n_impacts, hold, max_points, verify, workers, progress)
    curves: list[BoundaryCurve] = []
    stage = "seeding"
    try:  # a Ctrl-C between the stages, too, returns the curves finished
        orbits = parallel_map(search.seed, search.nodes(), workers=search.workers, progress=search.progress,
                              desc="boundaries: seeds", unit="nodes", failed=lambda o: not o)
        if orbits.interrupted:
            return _interrupted(curves, stage)
        stage = "the one-parameter runs"
        ran = parallel_map(search.line, search.lines(orbits.results), workers=search.workers,
                           progress=search.progress, desc="boundaries: lines", unit="lines")
        if ran.interrupted:
            return _interrupted(curves, stage)
        stage = "the curves"
        if _follow_curves(search, [pt for on_line in ran.results if on_line for pt in on_line], curves):
            return _interrupted(curves, stage)
        stage = "the side checks"
        if search.verify:
            checked = parallel_map(functools.partial(check_sides, samples=search.verify), curves,
                                   workers=search.workers, progress=search.progress,
                                   desc="boundaries: side checks", unit="curves")
            curves[:] = [c if r is None else r for c, r in zip(curves, checked.results)]
            if checked.interrupted:
                return _interrupted(curves, stage)
    except KeyboardInterrupt:
        return _interrupted(curves, stage)
    return tuple(sorted(curves, key=lambda c: KINDS.index(c.kind)))


#: Estimated bookkeeping of one seed of :func:`boundaries` [bytes] (``_support.checks.check_work``): its orbit
#: (a ``PeriodicOrbit`` with its ``Params``) and its share of the located points.
_SEED_BYTES = 4000


@dataclass(frozen=True, eq=False)
class Search:
    """The checked arguments of :func:`boundaries` (:func:`check_search`), and its seeding steps."""

    base: Params
    names: tuple[str, str]
    span: np.ndarray  # (lo, hi) of each axis, one row per axis
    seeds: int
    n_impacts: int
    hold: Hold
    max_points: int
    verify: int
    workers: int | None
    progress: ProgressArg

    @property
    def box(self) -> dict[str, tuple[float, float]]:
        return {a: (float(lo), float(hi)) for a, (lo, hi) in zip(self.names, self.span)}

    def nodes(self) -> list[tuple[int, int, float, float]]:
        """The seeding grid: ``(i, j, value of the first axis, value of the second)``."""
        ticks = [np.linspace(self.span[k, 0], self.span[k, 1], self.seeds) for k in range(2)]
        return [(i, j, float(a), float(b)) for i, a in enumerate(ticks[0]) for j, b in enumerate(ticks[1])]

    def seed(self, node: tuple[int, int, float, float]) -> tuple[PeriodicOrbit, ...]:
        return _seed(self.base, self.names, self.hold, self.n_impacts, node)

    def lines(self, orbits: Sequence[Sequence[PeriodicOrbit] | None]) -> list[tuple[int, list[PeriodicOrbit]]]:
        """The grid lines along each axis, each with the orbits found on it (lines with none are left out)."""
        found = {(i, j): o for (i, j, _, _), o in zip(self.nodes(), orbits) if o}
        lines = [(k, [orb for key in sorted(found) if key[1 - k] == fixed for orb in found[key]])
                 for k in range(2) for fixed in range(self.seeds)]
        return [line for line in lines if line[1]]

    def line(self, line: tuple[int, list[PeriodicOrbit]]) -> list[BifurcationPoint]:
        return _line(self.names, self.span, self.hold, self.n_impacts, _LINE_POINTS * self.max_points, line)


def check_search(params: Any, axes: Any, resolution: Any = 6, n_impacts: Any = 1, hold: Any = DEFAULT_HOLD,
                 max_points: Any = 100, verify: Any = 3, workers: Any = None, progress: Any = True) -> Search:
    """Every argument of :func:`boundaries` checked, before any of its work (the atlas checks its
    ``boundary_options`` here before its map): the box also against the parameters' ranges, and the seeding
    grid's size against ``_support.checks.MAX_WORK_UNITS``.

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        For a bad argument: the message names it, its value and the valid range.
    """
    base = require("params", params, Params)
    names = tuple(axes) if isinstance(axes, Mapping) else ()
    if len(names) != 2:
        raise ValueError(f"axes = {axes!r} is out of range: must give (lo, hi) for exactly two axes")
    check_axis_names(names, "boundaries")
    hold = check_hold(hold)
    span = check_axis_box("axes", names, axes)
    assert span is not None
    check_box(base, "axes", {a: (float(lo), float(hi)) for a, (lo, hi) in zip(names, span)}, hold)
    seeds = count_at_least("resolution", resolution, 2)
    check_work("resolution", repr(seeds), seeds * seeds, _SEED_BYTES, "seeding orbits")
    max_points = count_at_least("max_points", max_points, 2)
    check_work("max_points", repr(max_points), _LINE_POINTS * max_points, BRANCH_POINT_BYTES,
               "points of each seeding run")
    check_progress(progress)
    return Search(base, names, span, seeds, count_at_least("n_impacts", n_impacts, 1), hold,
                  max_points, count_at_least("verify", verify, 0),
                  None if workers is None else count_at_least("workers", workers, 1), progress)


def _follow_curves(search: Search, points: list[BifurcationPoint], curves: list[BoundaryCurve]) -> bool:
    """Start a curve from each located point not on a curve of its kind already (else count it as a further
    seed of that curve), appending to ``curves``; True when a Ctrl-C stopped the stage."""
    try:
        with Progress(len(points), search.progress, desc="boundaries: curves", unit="seeds") as bar:
            for pt in sorted(points, key=lambda p: KINDS.index(p.kind)):
                if _count_as_seed(search, pt, curves):
                    pass
                elif pt.kind != "grazing" or pt.margin:
                    with contextlib.suppress(ValueError):  # a start the extended system cannot hold: no curve
                        with warnings.catch_warnings():  # the interrupt is reported once, for the whole stage
                            warnings.filterwarnings("ignore", "boundary continuation interrupted", RuntimeWarning)
                            c = continue_boundary(pt, axes=search.names, box=search.box,
                                                  max_points=search.max_points)
                        if len(c.points):
                            curves.append(c)
                        if "interrupted" in c.checks.stopped:
                            return True
                bar.step()
    except KeyboardInterrupt:
        return True
    return False


def _count_as_seed(search: Search, pt: BifurcationPoint, curves: list[BoundaryCurve]) -> bool:
    """Whether ``pt`` lies on a curve of its kind and margin already (within ``_SAME_CURVE``): then that curve
    counts it as one more seed (``checks.seeds``, ``checks.seed_distance``)."""
    at = np.array([float(getattr(pt.orbit.params, a)) for a in search.names])
    near = [(i, _distance(c, at, search.span)) for i, c in enumerate(curves)
            if c.kind == pt.kind and c.margin == pt.margin]
    near = [(i, d) for i, d in near if d < _SAME_CURVE]
    if not near:
        return False
    i, d = min(near, key=lambda id_: id_[1])
    ch = curves[i].checks
    dist = d if math.isnan(ch.seed_distance) else max(ch.seed_distance, d)
    curves[i] = _with_checks(curves[i], dataclasses.replace(ch, seeds=ch.seeds + 1, seed_distance=dist))
    return True


#: The one-parameter runs that seed the curves may take this many times a curve's ``max_points``: near the
#: impact's grazing their steps shrink many times before the impact velocity reaches 5 mm/s.
_LINE_POINTS = 3


#: Space-filling launches of each seeding node's census, besides the run from rest. Where the approach from rest
#: is chaotic, which orbit Newton shooting from its end converges to (if any) depends on where that one run ends,
#: so a seeding from it alone finds different curves for a launch moved by 1e-12 or another integrator; the
#: census shoots from the rest run and from these launches, and seeds with every period-``n_impacts`` orbit any of
#: them finds.
SEED_LAUNCHES = 2


def _seed(base: Params, names: tuple[str, ...], hold: Hold, n_impacts: int,
          node: tuple[int, int, float, float]) -> tuple[PeriodicOrbit, ...]:
    """The period-``n_impacts`` orbits, stable or not, that the census of one node of the seeding grid finds (none
    where the scene does not impact or a run fails). A Ctrl-C inside the census, which the census itself turns
    into an interrupted result, is raised again here, so that the seeding stops there."""
    try:
        c = orbit_census(base.with_axes({names[0]: node[2], names[1]: node[3]}, hold), max_period=n_impacts,
                         launches=SEED_LAUNCHES, workers=1)
    except (ValueError, IntegrationError):
        return ()
    if c.interrupted:
        raise KeyboardInterrupt
    return tuple(o.orbit for o in c.orbits if o.n_impacts == n_impacts)


def _line(names: tuple[str, ...], span: np.ndarray, hold: Hold, n_impacts: int, max_points: int,
          line: tuple[int, list[PeriodicOrbit]]) -> list[BifurcationPoint]:
    """The points located by arclength runs to both edges of the box along one grid line, from each of its
    orbits that no earlier run of the line passed through."""
    k, orbs = line
    axis, width = names[k], span[k, 1] - span[k, 0]
    runs: list[np.ndarray] = []  # each run's (parameter / width, z / Z_SCALE) polyline
    points: list[BifurcationPoint] = []
    for orb in orbs:
        here = float(getattr(orb.params, axis))
        mark = np.concatenate([[here / width], orb.z / Z_SCALE])
        if any(polyline_distance(r, mark) < _SAME_ORBIT for r in runs):
            continue
        for edge in span[k]:
            if edge == here:
                continue
            with contextlib.suppress(ValueError, IntegrationError):  # a run that cannot start
                br = continue_orbit(orb.params, axis, [here, float(edge)], z0=orb.z, n_impacts=n_impacts,
                                    hold=hold, method="arclength", max_points=max_points, t_approach=1.0)
                if br.interrupted:  # the Ctrl-C fell in this run (lines run in the calling thread): end the stage
                    raise KeyboardInterrupt
                points += list(br.points)
                runs.append(np.array([np.concatenate([[v / width], o.z / Z_SCALE])
                                      for v, o in zip(br.values, br.orbits) if o is not None]))
    return points


def _interrupted(curves: list[BoundaryCurve], stage: str) -> tuple[BoundaryCurve, ...]:
    cut = bool(curves) and "interrupted" in curves[-1].checks.stopped
    warnings.warn(f"boundaries interrupted during {stage}: returning the {len(curves)} curves finished"
                  + (" (the last one cut short: its checks.stopped says 'interrupted')" if cut else ""),
                  RuntimeWarning, stacklevel=3)
    return tuple(sorted(curves, key=lambda c: KINDS.index(c.kind)))


def _with_checks(c: BoundaryCurve, checks: BoundaryChecks) -> BoundaryCurve:
    return dataclasses.replace(c, checks=checks)


#: Relative offsets tried off a curve (doubled until the orbit's multipliers are 2 % clear of the unit circle).
_OFFSETS = (1e-3, 2e-3, 4e-3, 8e-3, 1.6e-2, 3.2e-2)
#: The perturbation of the first touch that the side simulations start from, in units of ``Z_SCALE``.
_KICK = 1e-5
#: Most periods simulated on a side.
_MAX_PERIODS = 400


def _side_orbit(curve: BoundaryCurve, i: int, x: np.ndarray) -> PeriodicOrbit:
    p = curve.start.orbit.params.with_axes(dict(zip(curve.axes, map(float, x))), curve.hold)  # type: ignore[arg-type]
    return find_periodic_orbit(p, curve.z[i], curve.n_impacts)


def _departure(orb: PeriodicOrbit, periods: int) -> tuple[float, float]:
    """Distance of the last first touch from the orbit over the first one's, after ``periods`` periods of a
    simulation from the orbit's first touch kicked by ``_KICK`` (in ``Z_SCALE`` units) along (1, 1, 1); and how
    far the last first touches are from repeating every second one, ``|z_k - z_{k-2}| / |z_k - z_{k-1}|``
    (small: period 2)."""
    kick = _KICK * Z_SCALE
    r = simulate(orb.params, t_end=periods * orb.period, y0=embed_section(orb.params, orb.z + kick), t_eval=[],
                 rtol=1e-11, atol=1e-13)
    on = first_touches(r, orb.params)
    if on.size < 3:
        return math.inf, math.nan  # no longer impacting: it left the orbit
    z = r.events.state[on[-3:]][:, list(SECTION_AXES)] / Z_SCALE
    step1 = float(np.max(np.abs(z[2] - z[1])))
    alternation = float(np.max(np.abs(z[2] - z[0]))) / step1 if step1 > 0 else math.nan
    return float(np.max(np.abs(z[2] - orb.z / Z_SCALE))) / _KICK, alternation


def _side_orbits(curve: BoundaryCurve, i: int, sides: list[np.ndarray]) -> list[PeriodicOrbit | None]:
    """The orbit shot from the curve's ``i``-th orbit at each side's parameters, or None where shooting fails."""
    found: list[PeriodicOrbit | None] = []
    for y in sides:
        try:
            found.append(_side_orbit(curve, i, y))
        except (ValueError, IntegrationError):
            found.append(None)
    return found


def _impact_side_check(curve: BoundaryCurve, i: int, sides: list[np.ndarray], off: float) -> SideCheck:
    """Either side of the impact's grazing: the impacting orbit is there, striking faster than
    ``IMPACT_GRAZING_VELOCITY``, on one side, and on the other it strikes slower or no longer exists (shooting
    from the curve's orbit finds none). ``stable`` and ``max_multiplier`` are NaN-free only where an orbit is."""
    found = _side_orbits(curve, i, sides)
    strikes = [o is not None and o.z[2] > IMPACT_GRAZING_VELOCITY for o in found]
    mm = tuple(float(np.max(np.abs(o.multipliers))) if o is not None else math.nan for o in found)
    counts = tuple(event_counts(o.events) if o is not None else {} for o in found)
    stable = (bool(found[0] and found[0].stable), bool(found[1] and found[1].stable))
    return SideCheck(i, np.array(sides), off, stable, (mm[0], mm[1]), (math.nan, math.nan), 0, counts,
                     bool(strikes[0] != strikes[1]))


def _grazing_side_check(curve: BoundaryCurve, i: int, sides: list[np.ndarray], off: float) -> SideCheck | None:
    """Either side of a stick or contact grazing: one period simulated from the curve's orbit on each side (the
    Poincare map's first return; the orbit itself may not continue past the grazing) runs through the margin's
    event on one side only. ``stable`` and ``max_multiplier`` come from the orbit shot on each side, where it
    converges."""
    key = "stick" if curve.margin == "stick" else "contact_on"
    counts = []
    for y in sides:
        p = curve.start.orbit.params.with_axes(dict(zip(curve.axes, map(float, y))), curve.hold)  # type: ignore[arg-type]
        try:
            kinds = poincare_map(p, curve.z[i], curve.n_impacts, variational=False,
                                 guess_period=float(curve.period[i]))[3]
        except (ValueError, IntegrationError):
            return None
        counts.append(event_counts(kinds))
    found = _side_orbits(curve, i, sides)
    mm = tuple(float(np.max(np.abs(o.multipliers))) if o is not None else math.nan for o in found)
    stable = (bool(found[0] and found[0].stable), bool(found[1] and found[1].stable))
    return SideCheck(i, np.array(sides), off, stable, (mm[0], mm[1]), (math.nan, math.nan), 1, tuple(counts),
                     counts[0].get(key, 0) != counts[1].get(key, 0))


#: A side's orbit is one of the pair the fold joins when it is closer to the fold's orbit than this fraction of
#: the other side's distance (shooting there fails, or lands on another orbit far away).
_NEAR_FOLD = 1 / 3
#: Periods simulated from the fold's orbit on each side of a fold curve.
_FOLD_PERIODS = 200


def _fold_side_check(curve: BoundaryCurve, i: int, sides: list[np.ndarray], off: float) -> SideCheck:
    """Either side of a fold: on one side the pair of orbits the fold joins is there (shooting from the fold's
    orbit converges nearby), on the other it is not (shooting fails or lands far away), and a simulation from
    the fold's orbit ends farther from it there. ``departure`` holds each side's distance of the last first touch
    from the fold's orbit over the kick."""
    found = _side_orbits(curve, i, sides)
    dist = [float(np.max(np.abs((o.z - curve.z[i]) / Z_SCALE))) if o is not None else math.inf for o in found]
    # the pair separates like the square root of the distance from the fold: near is relative to the other side
    near = [d < _NEAR_FOLD * other for d, other in zip(dist, dist[::-1])]
    drift = []
    for y in sides:
        p = curve.start.orbit.params.with_axes(dict(zip(curve.axes, map(float, y))), curve.hold)  # type: ignore[arg-type]
        fold_orbit = dataclasses.replace(curve.start.orbit, params=p, z=curve.z[i], period=float(curve.period[i]))
        drift.append(_departure(fold_orbit, _FOLD_PERIODS)[0])
    mm = tuple(float(np.max(np.abs(o.multipliers))) if o is not None else math.nan for o in found)
    counts = tuple(event_counts(o.events) if o is not None else {} for o in found)
    stable = (bool(found[0] and found[0].stable), bool(found[1] and found[1].stable))
    with_pair = 0 if near[0] else 1
    agrees = near[0] != near[1] and drift[1 - with_pair] > drift[with_pair]
    return SideCheck(i, np.array(sides), off, stable, (mm[0], mm[1]), (drift[0], drift[1]), _FOLD_PERIODS, counts,
                     bool(agrees))


def check_sides(curve: BoundaryCurve, samples: int = 3) -> BoundaryCurve:
    """The curve with ``checks.sides``: at ``samples`` points spread along it, shoot and simulate the orbit a small
    step off the curve on either side (along the normal, in coordinates relative to the point) and record
    whether the change the curve claims is seen (see :class:`SideCheck`).

    Raises
    ------
    ValueError
        For ``samples`` not an integer >= 1.
    """
    curve = require("curve", curve, BoundaryCurve)
    samples = count_at_least("samples", samples, 1)
    n = len(curve.points)
    if n < 2:
        return curve
    idx = sorted({round(float(k)) for k in np.linspace(0, n - 1, samples + 2)[1:-1]} or {0})
    checks = []
    for i in idx:
        x = curve.points[i]
        scale = np.where(x != 0, np.abs(x), 1.0)
        d = (curve.points[min(i + 1, n - 1)] - curve.points[max(i - 1, 0)]) / scale
        normal = np.array([-d[1], d[0]]) / np.linalg.norm(d)
        check = None
        for off in _OFFSETS:
            sides = [x - off * normal * scale, x + off * normal * scale]
            if curve.kind == "grazing" and curve.margin == "impact":
                check = _impact_side_check(curve, i, sides, off)
                if check.agrees:
                    break
                continue
            if curve.kind == "fold":
                check = _fold_side_check(curve, i, sides, off)
                if check.agrees:
                    break
                continue
            if curve.kind == "grazing":
                check = _grazing_side_check(curve, i, sides, off)
                if check is not None and check.agrees:
                    break
                continue
            try:
                orbits = [_side_orbit(curve, i, y) for y in sides]
            except (ValueError, IntegrationError):
                continue
            mm = [float(np.max(np.abs(o.multipliers))) for o in orbits]
            counts = tuple(event_counts(o.events) for o in orbits)
            if min(abs(m - 1) for m in mm) < 0.02 and off != _OFFSETS[-1]:
                continue  # too close to the curve for a simulation of a few hundred periods to tell
            rate = min(abs(math.log(m)) for m in mm)
            periods = int(min(_MAX_PERIODS, max(20, math.ceil(5 / max(rate, 1e-12)))))
            runs = (_departure(orbits[0], periods), _departure(orbits[1], periods))
            dep = (runs[0][0], runs[1][0])
            stable = (orbits[0].stable, orbits[1].stable)
            agrees = stable[0] != stable[1] and all((dp < 1) == st for dp, st in zip(dep, stable))
            alternation = runs[0][1] if stable[1] else runs[1][1]  # on the unstable side
            if curve.kind == "period_doubling":
                agrees = agrees and alternation < 0.1
            check = SideCheck(i, np.array(sides), off, stable, (mm[0], mm[1]), dep, periods, counts, agrees,
                              alternation)
            break
        if check is not None:
            checks.append(check)
    return _with_checks(curve, dataclasses.replace(curve.checks, sides=tuple(checks)))


__all__ = ["KINDS", "BoundaryChecks", "BoundaryCurve", "SideCheck", "boundaries", "check_sides", "continue_boundary"]
