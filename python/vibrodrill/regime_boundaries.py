"""Regime boundaries in a plane of two parameters: fold, period-doubling, Neimark-Sacker and grazing curves of the
period-1 vibro-impact orbit, followed by pseudo-arclength continuation of an extended system.

A point of a boundary solves ``P(z; q1, q2) - z = 0`` (the orbit: 3 equations, see
:mod:`vibrodrill.limit_cycle`) and ``g(z; q1, q2) = 0`` (the boundary's test function: 1 equation) in the
5 unknowns ``(z, q1, q2)``, so the solutions form a curve, followed by the same predictor, bordered corrector and
step control as ``continue_orbit(method="arclength")``. The test functions (:func:`bifurcation_tests`,
:func:`grazing_margins`):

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
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._core import IntegrationError
from ._fields import count_at_least, require
from ._frozen import ReadOnlyArrays
from ._parallel import Progress, ProgressArg
from .limit_cycle import (
    Z_SCALE,
    BifurcationPoint,
    OrbitFamily,
    Steps,
    _Eval,
    _NoConvergence,
    bifurcation_tests,
    classify_bifurcation,
    continue_orbit,
    correct,
    find_periodic_orbit,
    follow,
    grazing_margins,
    tangent,
)
from .params import DEFAULT_HOLD, HOLDS, Hold, Params, check_axis_names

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
        Fraction of points where the multipliers show the bifurcation (:func:`classify_bifurcation`); for a
        grazing, where the margin is within 1e-6 of zero.
    seeds : int
        How many located bifurcation points of the one-parameter runs fell on this curve (>= 1).
    seed_distance : float
        Largest distance of a further seed from the curve, in the box scaled to the unit square (NaN with one
        seed): two seeds of one curve agreeing.
    stopped : tuple of str
        Why each end of the curve stopped (``"left the box"``, ``"step below min_step"``, ``"max_points"``,
        ``"not a complex pair"``, ``"switching sequence changed"``, ``"interrupted"``).
    """

    max_residual: float
    max_test: float
    confirmed: float
    seeds: int = 1
    seed_distance: float = math.nan
    stopped: tuple[str, ...] = ()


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
        For a grazing: ``"contact"`` or ``"stick"``; else "".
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


def _test_function(kind: str, margin: str, n_impacts: int) -> Any:
    if kind == "grazing":
        if margin not in ("contact", "stick"):
            raise ValueError(f"start.margin = {margin!r} is out of range: a grazing boundary needs 'contact' or "
                             "'stick'")
        return lambda e: grazing_margins(e.orbit(n_impacts, 0))[margin]
    return lambda e: bifurcation_tests(e.jacobian)[kind]


def _check_box(axes: tuple[str, ...], box: Mapping[str, Sequence[float]] | None) -> np.ndarray | None:
    if box is None:
        return None
    if set(box) != set(axes):
        raise ValueError(f"box = {dict(box)!r} is out of range: must give (lo, hi) for exactly the axes {axes}")
    out = np.empty((2, 2))
    for i, a in enumerate(axes):
        lo, hi = (float(v) for v in box[a])
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"box[{a!r}] = {box[a]!r} is out of range: must be finite (lo, hi) with lo < hi")
        out[i] = lo, hi
    return out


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
        ``{axis: (lo, hi)}`` for both axes: the curve stops where it leaves it (the point outside is dropped).
    step, min_step, max_step : float
        Step control in the scaled unknowns (``z / Z_SCALE``, each axis in units of its value at ``start``).
    max_points : int
        The most points in each direction.
    progress : bool or callable
        A progress bar (tqdm) or ``progress(done, total)`` per point.

    Returns
    -------
    BoundaryCurve

    Raises
    ------
    ValueError
        For a bad argument, or when the start cannot be put on the extended system.
    """
    start = require("start", start, BifurcationPoint)
    kind = start.kind if kind is None else kind
    if kind not in KINDS:
        raise ValueError(f"kind = {kind!r} is out of range: must be one of {list(KINDS)}")
    axes_t = tuple(axes)
    if len(axes_t) != 2 or axes_t[0] == axes_t[1]:
        raise ValueError(f"axes = {axes!r} is out of range: must be two different axis names")
    check_axis_names(axes_t, "boundary")
    bounds = _check_box(axes_t, box)
    steps = Steps.checked(step, min_step, max_step, max_points)
    orbit = start.orbit
    n = orbit.n_impacts
    q0 = [float(getattr(orbit.params, a)) for a in axes_t]
    fam = OrbitFamily(orbit.params, axes_t, q0, start.hold, n)
    g = _test_function(kind, start.margin, n)

    def fn(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, tuple[_Eval, float]]:
        e = fam.evaluate(u)
        ge = float(g(e))
        row = np.empty(5)
        for j in range(5):
            uj = u.copy()
            uj[j] += _G_STEP
            row[j] = (float(g(fam.evaluate(uj, dq=False))) - ge) / _G_STEP
        A = np.vstack([fam.scaled_jacobian(e), row])
        R = np.concatenate([e.residual / Z_SCALE, [ge]])
        err = max(float(np.max(np.abs(e.residual))) / _F_TOL, abs(ge) / _G_TOL)
        return R, A, err, (e, ge)

    def inside(u: np.ndarray, info: tuple[_Eval, float]) -> str:
        e = info[0]
        if bounds is not None and not np.all((bounds[:, 0] <= e.q) & (e.q <= bounds[:, 1])):
            return "left the box"
        if e.kinds != orbit.events:
            return "switching sequence changed"
        if kind == "neimark_sacker" and not classify_bifurcation(np.linalg.eigvals(e.jacobian), kind, 1e-2):
            return "not a complex pair"
        return ""

    u0 = fam.pack(orbit.z, q0)
    fix_q2 = np.zeros(5)
    fix_q2[4] = 1.0
    try:
        u0, A0, info0, _ = correct(fn, u0, fix_q2, 1.0, _MAX_ITER)
    except _NoConvergence as exc:
        raise ValueError(f"start = {kind} at {start.axis} = {start.value:g} is out of range: the extended system "
                         f"did not converge there ({exc})") from None
    t0 = tangent(A0, np.eye(5)[3])
    with Progress(2 * steps.max_points, progress, desc=f"{kind} curve", unit="points") as bar:
        _, fwd_info, fwd_stop = follow(fn, u0, A0, info0, t0, steps, inside, 1.0, bar, _MAX_ITER)
        _, bwd_info, bwd_stop = follow(fn, u0, A0, info0, -t0, steps, inside, 1.0, bar, _MAX_ITER)
    infos = bwd_info[:0:-1] + fwd_info
    stops = (bwd_stop, fwd_stop)
    keep = [i for i, (e, _) in enumerate(infos)
            if bounds is None or np.all((bounds[:, 0] <= e.q) & (e.q <= bounds[:, 1]))]
    infos = [infos[i] for i in keep]
    return _curve(kind, axes_t, infos, orbit.events, start, n, stops)


def _curve(kind: str, axes: tuple[str, str], infos: list[tuple[_Eval, float]], events: tuple[str, ...],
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
    return _polyline_distance((curve.points - span[:, 0]) / scale, (point - span[:, 0]) / scale)


def _polyline_distance(pts: np.ndarray, x: np.ndarray) -> float:
    """Distance from the point ``x`` to the polyline through the rows of ``pts``."""
    if len(pts) == 0:
        return math.inf
    if len(pts) == 1:
        return float(np.linalg.norm(pts[0] - x))
    a, b = pts[:-1], pts[1:]
    d = b - a
    s = np.clip(np.einsum("ij,ij->i", x - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0, 1)
    return float(np.min(np.linalg.norm(a + s[:, None] * d - x, axis=1)))


def boundaries(
    base: Params,
    axes: Mapping[str, Sequence[float]],
    seeds: int = 4,
    n_impacts: int = 1,
    hold: Hold = DEFAULT_HOLD,
    max_points: int = 100,
    progress: ProgressArg = True,
) -> tuple[BoundaryCurve, ...]:
    """Every fold, period-doubling, Neimark-Sacker and grazing boundary of the period-``n_impacts`` orbit found in
    a box of two parameters, clipped to the box.

    Seeds: a ``seeds`` x ``seeds`` grid over the box, where Newton shooting (from a simulated approach) looks for
    the orbit; from the first orbit found on each grid line, ``continue_orbit(method="arclength")`` runs along
    that line to both edges of the box. Every bifurcation and switching change located on those runs starts a
    :func:`continue_boundary`, unless it lies on a curve of its kind already (then it counts as a further seed of
    that curve: ``checks.seeds``, ``checks.seed_distance``).

    Parameters
    ----------
    base : Params
        Everything but the two axes, with ``impact=True``.
    axes : dict
        ``{axis: (lo, hi)}`` for two axes, e.g. ``{"beta": (0.25, 0.6), "frequency_ratio": (0.65, 0.9)}``.
    seeds : int
        Grid lines per axis (>= 2).
    n_impacts : int
        First touches per period of the orbit followed.
    hold : {"k2", "frequency_ratio"}
        What a ``beta`` axis keeps besides ``m1`` (``params.DEFAULT_HOLD``).
    max_points : int
        The most points of each curve in each direction.
    progress : bool or callable
        Progress bars (tqdm) for the seeding and for the curves, or ``progress(done, total)``.

    Returns
    -------
    tuple of BoundaryCurve
        By kind, in the order of ``KINDS``.
    """
    base = require("base", base, Params)
    names = tuple(axes)
    if len(names) != 2:
        raise ValueError(f"axes = {dict(axes)!r} is out of range: must give (lo, hi) for exactly two axes")
    check_axis_names(names, "boundaries")
    if hold not in HOLDS:
        raise ValueError(f"hold = {hold!r} is out of range: must be one of {list(HOLDS)}")
    span = _check_box(names, axes)
    assert span is not None
    seeds = count_at_least("seeds", seeds, 2)
    n_impacts = count_at_least("n_impacts", n_impacts, 1)
    max_points = count_at_least("max_points", max_points, 2)
    grid = [np.linspace(lo, hi, seeds) for lo, hi in span]
    found: dict[tuple[int, int], Any] = {}
    with Progress(seeds * seeds, progress, desc="boundaries: seeds", unit="orbits") as bar:
        for i, a in enumerate(grid[0]):
            for j, b in enumerate(grid[1]):
                with contextlib.suppress(ValueError, IntegrationError):  # no orbit there
                    found[i, j] = find_periodic_orbit(base.with_axes({names[0]: a, names[1]: b}, hold),
                                                      n_impacts=n_impacts)
                bar.step(failed=(i, j) not in found)
    lines = [(k, fixed, [found[key] for key in sorted(found) if key[1 - k] == fixed])
             for k in range(2) for fixed in range(seeds)]
    points: list[BifurcationPoint] = []
    with Progress(sum(len(orbs) for *_, orbs in lines), progress, desc="boundaries: lines", unit="orbits") as bar:
        for k, _, orbs in lines:
            axis, width = names[k], span[k, 1] - span[k, 0]
            runs: list[np.ndarray] = []  # each run's (parameter / width, z / Z_SCALE) polyline
            for orb in orbs:
                here = float(getattr(orb.params, axis))
                mark = np.concatenate([[here / width], orb.z / Z_SCALE])
                if not any(_polyline_distance(r, mark) < _SAME_ORBIT for r in runs):
                    for edge in span[k]:
                        if edge == here:
                            continue
                        with contextlib.suppress(ValueError, IntegrationError):  # a run that cannot start
                            br = continue_orbit(orb.params, axis, [here, float(edge)], z0=orb.z,
                                                n_impacts=n_impacts, hold=hold, method="arclength",
                                                max_points=max_points, t_approach=1.0)
                            points += list(br.points)
                            runs.append(np.array([np.concatenate([[v / width], o.z / Z_SCALE])
                                                  for v, o in zip(br.values, br.orbits) if o is not None]))
                bar.step()
    curves: list[BoundaryCurve] = []
    with Progress(len(points), progress, desc="boundaries: curves", unit="seeds") as bar:
        for pt in sorted(points, key=lambda p: KINDS.index(p.kind)):
            at = np.array([float(getattr(pt.orbit.params, a)) for a in names])
            near = [(i, _distance(c, at, span)) for i, c in enumerate(curves)
                    if c.kind == pt.kind and c.margin == pt.margin]
            near = [(i, d) for i, d in near if d < _SAME_CURVE]
            if near:
                i, d = min(near, key=lambda id_: id_[1])
                c, ch = curves[i], curves[i].checks
                dist = d if math.isnan(ch.seed_distance) else max(ch.seed_distance, d)
                curves[i] = _with_checks(c, BoundaryChecks(
                    ch.max_residual, ch.max_test, ch.confirmed, ch.seeds + 1, dist, ch.stopped))
            elif pt.kind != "grazing" or pt.margin:
                with contextlib.suppress(ValueError):  # a start the extended system cannot hold: no curve
                    c = continue_boundary(pt, axes=names, box=axes, max_points=max_points)
                    if len(c.points):
                        curves.append(c)
            bar.step()
    return tuple(sorted(curves, key=lambda c: KINDS.index(c.kind)))


def _with_checks(c: BoundaryCurve, checks: BoundaryChecks) -> BoundaryCurve:
    return BoundaryCurve(c.kind, c.axes, c.points, c.z, c.period, c.multipliers, c.test, c.events, c.margin,
                         c.n_impacts, c.hold, checks, c.start)


__all__ = ["KINDS", "BoundaryChecks", "BoundaryCurve", "boundaries", "continue_boundary"]
