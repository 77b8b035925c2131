"""Periodic vibro-impact orbits by shooting, and their Floquet multipliers.

The Poincare section is the striker's first touch of the bit, ``x2 = gap`` with ``x2' > 0`` (a ``contact_on``
event). A point of the section is ``z = (x1, x1', x2')`` [m, m/s, m/s]; the Poincare map ``P`` follows the hybrid
flow to the ``n``-th next first touch. Its Jacobian comes from the core's variational equations with the saltation
matrix applied at every event in between (``simulate(..., variational=True)``), so Newton's method on
``P(z) - z = 0`` converges quadratically, and the eigenvalues of ``DP`` are the orbit's nontrivial Floquet
multipliers. ``finite_difference_jacobian`` checks them independently.
"""

from __future__ import annotations

import inspect
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _core
from .._core import IntegrationError
from .._support.checks import check_work, count_at_least, finite_reals, positive_real, require
from .._support.display import html_repr, short_repr, text
from .._support.frozen import ReadOnlyArrays
from .._support.parallel import Progress, ProgressArg, check_progress
from ..core.options import SolverOptions
from ..core.params import DEFAULT_HOLD, Hold, Params, check_axis_names, check_box, check_hold
from ..core.simulation import SLIP_FORWARD, Result, simulate

SECTION_AXES = (0, 2, 3)  # x1, x1', x2' (x2 = gap on the section)


@dataclass(frozen=True)
class PeriodicOrbit(ReadOnlyArrays):
    """A periodic orbit through the contact section and its stability (its arrays are read-only).

    Attributes
    ----------
    params : Params
    z : ndarray, shape (3,)
        Section point ``(x1, x1', x2')`` at first touch [m, m/s, m/s].
    period : float
        Time between the section crossings [s] (``n_impacts`` contacts per period).
    n_impacts : int
        Number of first touches per period (1: period-1 vibro-impact).
    jacobian : ndarray, shape (3, 3)
        ``DP`` from the variational equations and saltation matrices.
    multipliers : ndarray of complex, shape (3,)
        Nontrivial Floquet multipliers (eigenvalues of ``DP``), by decreasing modulus.
    stable : bool
        All multipliers inside the unit circle.
    residual : float
        ``|P(z) - z|`` (infinity norm) at the returned point.
    iterations : int
        Newton iterations taken.
    events : tuple of str
        The event kinds along one period.
    """

    params: Params
    z: np.ndarray
    period: float
    n_impacts: int
    jacobian: np.ndarray
    multipliers: np.ndarray
    stable: bool
    residual: float
    iterations: int
    events: tuple[str, ...]

    __repr__ = short_repr
    _repr_html_ = html_repr

    @property
    def state(self) -> np.ndarray:
        """The full state ``(x1, x2, x1', x2')`` at the section point."""
        return embed_section(self.params, self.z)


def first_touches(r: Result, p: Params) -> np.ndarray:
    """Indices of the contact_on events on the section (x2 reaching the gap moving in), not re-contacts above it."""
    ev = r.events
    on_gap = np.abs(ev.state[:, 1] - p.gap) <= 1e-9 * max(1.0, p.gap) if len(ev) else np.zeros(0, bool)
    return np.nonzero((ev.kind == "contact_on") & on_gap & (ev.state[:, 3] > 0))[0]


def embed_section(p: Params, z: np.ndarray) -> np.ndarray:
    return np.array([z[0], p.gap, z[1], z[2]], dtype=float)


def _section_point(name: str, z: Sequence[float] | np.ndarray) -> np.ndarray:
    """A section point ``(x1, x1', x2')``: three finite reals, converted strictly."""
    values = finite_reals(name, z)
    if len(values) != 3:
        raise ValueError(f"{name} = {z!r} is out of range: must be 3 finite numbers (x1, x1', x2')")
    return np.array(values, dtype=float)


def poincare_map(
    params: Params, z: Sequence[float] | np.ndarray, n_impacts: int = 1, t_max: float = 5.0,
    rtol: float = 1e-11, atol: float = 1e-13, variational: bool = True, guess_period: float | None = None,
) -> tuple[np.ndarray, float, np.ndarray | None, tuple[str, ...]]:
    """One application of the Poincare map from the contact section.

    Returns
    -------
    z_next : ndarray (3,)
        The section point at the ``n_impacts``-th next first touch.
    time : float
        Flight time [s].
    jacobian : ndarray (3, 3) or None
        ``DP`` (with ``variational=True``).
    kinds : tuple of str
        Event kinds along the way.
    """
    p = require("params", params, Params)
    if not p.impact:
        raise ValueError("params.impact = False is out of range: the contact section needs impact=True")
    zz = _section_point("z", z)
    n_impacts = count_at_least("n_impacts", n_impacts, 1)
    t_max = positive_real("t_max", t_max)
    if not zz[2] > 0:
        raise ValueError(f"z[2] = x2' = {zz[2]} is out of range: the striker must move into the bit (> 0)")
    # Integrate over a short window first (t_max is only the limit): a return is usually within ~1.5 periods.
    horizon = min(t_max, 0.5 * n_impacts) if guess_period is None else min(t_max, 1.5 * guess_period)
    while True:
        y_launch = embed_section(p, zz)
        r = simulate(p, t_end=horizon, y0=y_launch, t_eval=[], rtol=rtol, atol=atol, variational=variational)
        on = first_touches(r, p)
        if on.size >= n_impacts or horizon >= t_max:
            break
        horizon = min(t_max, 2.0 * horizon)
    if on.size < n_impacts:
        raise ValueError(f"t_max = {t_max} is out of range: only {on.size} of {n_impacts} returns to the section")
    k = on[n_impacts - 1]
    y = r.events.state[k]
    jac = None
    if variational:
        phi = r.events.phi
        assert phi is not None  # simulate(variational=True) records it at every event
        # events.phi maps a perturbation at t = 0 to one at the nominal event time, just after the switch; the
        # perturbed orbit meets the section dt = -dx2 / x2' later, so project along the flow onto x2 = gap.
        f = np.asarray(_core.vector_field(p.to_core(), y.tolist(), int(r.events.mode[k]), bool(r.events.contact[k])))
        proj = np.eye(4) - np.outer(f, np.eye(4)[1]) / f[1]
        jac = (proj @ phi[k])[np.ix_(SECTION_AXES, SECTION_AXES)]
    return y[list(SECTION_AXES)], float(r.events.t[k]), jac, tuple(str(s) for s in r.events.kind[: k + 1])


def finite_difference_jacobian(
    params: Params, z: np.ndarray, n_impacts: int = 1, delta: float = 1e-6, t_max: float = 5.0,
    rtol: float = 1e-12, atol: float = 1e-14,
) -> np.ndarray:
    """``DP`` by central differences of the Poincare map (an independent check of the variational one)."""
    require("params", params, Params)
    z = _section_point("z", z)
    delta = positive_real("delta", delta)
    J = np.empty((3, 3))
    for j in range(3):
        h = delta * max(1.0, abs(z[j]))
        e = np.zeros(3)
        e[j] = h
        zp = poincare_map(params, z + e, n_impacts, t_max, rtol, atol, variational=False)[0]
        zm = poincare_map(params, z - e, n_impacts, t_max, rtol, atol, variational=False)[0]
        J[:, j] = (zp - zm) / (2 * h)
    return J


def _sorted_eigs(J: np.ndarray) -> np.ndarray:
    ev = np.linalg.eigvals(J)
    return ev[np.argsort(-np.abs(ev))]


def find_periodic_orbit(
    params: Params,
    z0: Sequence[float] | np.ndarray | None = None,
    n_impacts: int = 1,
    t_approach: float = 60.0,
    tol: float = 1e-10,
    max_iter: int = 30,
    rtol: float = 1e-11,
    atol: float = 1e-13,
) -> PeriodicOrbit:
    """A periodic orbit through the contact section by Newton shooting on ``P^n(z) = z``.

    Parameters
    ----------
    params : Params
        With ``impact=True``.
    z0 : array_like (3,), optional
        Starting section point; default: the last first touch of a ``t_approach``-second run from the
        paper's launch (the simulated approach to the attractor).
    n_impacts : int
        First touches per period (1 for a period-1 vibro-impact cycle, n for period n).
    tol : float
        Convergence on ``|P(z) - z|`` (infinity norm, SI units).

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        Bad input, no impacts in the approach, or no convergence within ``max_iter`` (the message says how far).

    Examples
    --------
    >>> import vibrodrill as vd
    >>> orb = vd.find_periodic_orbit(vd.Params(gap=0.01, c0=60000.0))   # a period-1 slip cycle (under a second)
    >>> round(orb.period, 4), orb.stable
    (0.2126, True)
    """
    p = require("params", params, Params)
    n_impacts = count_at_least("n_impacts", n_impacts, 1)
    t_approach, tol, max_iter = _check_shooting(t_approach, tol, max_iter)
    if z0 is None:
        r = simulate(p, t_end=t_approach, t_eval=[])
        on = first_touches(r, p)
        if on.size == 0:
            raise ValueError(f"params give no impact in t_approach = {t_approach} s: no periodic vibro-impact orbit")
        z = r.events.state[on[-1]][list(SECTION_AXES)].copy()
    else:
        z = _section_point("z0", z0)
    period = math.nan
    best = math.inf
    for it in range(1, max_iter + 1):
        zn, period, jac, kinds = poincare_map(p, z, n_impacts, t_max=max(5.0, 10 * n_impacts), rtol=rtol, atol=atol,
                                              guess_period=None if math.isnan(period) else period)
        assert jac is not None  # poincare_map(variational=True)
        f = zn - z
        res = float(np.max(np.abs(f)))
        best = min(best, res)
        if res < tol:
            ev = _sorted_eigs(jac)
            return PeriodicOrbit(p, z, period, n_impacts, jac, ev, bool(np.all(np.abs(ev) < 1)), res, it - 1, kinds)
        step = np.linalg.solve(jac - np.eye(3), -f)
        # damp steps that would leave the section's physical side (x2' > 0)
        lam = 1.0
        while z[2] + lam * step[2] <= 0 and lam > 1e-3:
            lam *= 0.5
        z = z + lam * step
    raise ValueError(f"max_iter = {max_iter} is out of range: Newton shooting did not converge (best |P(z) - z| = "
                     f"{best:.3g}, tol = {tol:g})")


#: What ``continue_orbit(**shooting)`` passes on to each solve.
_SHOOTING = inspect.signature(find_periodic_orbit)


def _check_shooting(t_approach: Any, tol: Any, max_iter: Any) -> tuple[float, float, int]:
    return positive_real("t_approach", t_approach), positive_real("tol", tol), count_at_least("max_iter", max_iter, 1)


def _check_shooting_options(shooting: dict[str, Any]) -> None:
    """The ``**shooting`` of a continuation, checked once before the first value: inside the loop a bad one would
    only make every value fail."""
    given = _SHOOTING.bind_partial(None, **shooting).arguments  # a TypeError naming an unknown one
    defaults = {k: v.default for k, v in _SHOOTING.parameters.items()}
    for name in ("z0", "n_impacts"):
        if name in given:
            raise TypeError(f"continue_orbit() takes {name} as its own argument, not as a shooting option")
    _check_shooting(*(given.get(k, defaults[k]) for k in ("t_approach", "tol", "max_iter")))
    SolverOptions(method="bdf", rtol=given.get("rtol", defaults["rtol"]),
                  atol=given.get("atol", defaults["atol"])).to_core()


@dataclass(frozen=True)
class Branch(ReadOnlyArrays):
    """Periodic orbits followed in one parameter (natural-parameter continuation); its arrays are read-only.

    Attributes
    ----------
    axis : str
        The varied axis (a ``Params`` float field, ``beta`` or ``frequency_ratio``).
    values : ndarray
        Parameter values [SI].
    orbits : list of PeriodicOrbit or None
        The orbit at each value (None where shooting failed).
    max_multiplier : ndarray
        Largest multiplier modulus at each value (NaN where no orbit).
    bifurcations : list of (float, str)
        Where a multiplier leaves the unit circle between consecutive values: ``"period_doubling"`` (through
        -1), ``"fold"`` (through +1) or ``"neimark_sacker"`` (a complex pair), and ``"grazing"`` where the
        sequence of switches along the orbit changes; each at the midpoint of the two values.
    hold : str
        What a ``beta`` axis kept besides ``m1`` (``"k2"`` or ``"frequency_ratio"``).
    interrupted : bool
        A ``KeyboardInterrupt`` (Ctrl-C) stopped the continuation: the values not reached have no orbit.
    method : str
        ``"natural"`` (one solve per given value) or ``"arclength"`` (pseudo-arclength: the values are where the
        steps landed, and they turn back at a fold).
    arclength : ndarray or None
        With ``"arclength"``: the arclength of each point along the branch, in the scaled coordinates of
        :func:`continue_orbit` [-].
    points : tuple of BifurcationPoint
        With ``"arclength"``: each bifurcation and switching-sequence change, located on the branch (a start for
        :func:`vibrodrill.continue_boundary`); for ``"natural"`` empty (its ``bifurcations`` are midpoints).
    stopped : str
        With ``"arclength"``: why the branch ended (``"left the range"``, ``"max_points"``, ``"step below
        min_step"``, ``"interrupted"``).
    failures : tuple of str
        With ``"natural"``: why shooting failed at each value (the error's type and message), ``""`` where an
        orbit was found; empty for ``"arclength"`` (its start must be found, its other points are).
    """

    axis: str
    values: np.ndarray
    orbits: list[PeriodicOrbit | None]
    max_multiplier: np.ndarray
    bifurcations: list[tuple[float, str]]
    hold: str = DEFAULT_HOLD
    interrupted: bool = False
    method: str = "natural"
    arclength: np.ndarray | None = None
    points: tuple[BifurcationPoint, ...] = ()
    stopped: str = ""
    #: Why shooting failed at each value (``""`` where an orbit was found), in the order of ``values``.
    failures: tuple[str, ...] = ()

    __repr__ = short_repr
    _repr_html_ = html_repr

    def _display_rows(self) -> list[tuple[str, Any]]:
        found = sum(o is not None for o in self.orbits)
        stable = sum(bool(o is not None and o.stable) for o in self.orbits)
        span = f"{np.min(self.values):.6g} to {np.max(self.values):.6g}" if self.values.size else "none"
        return [("axis", self.axis), ("values", text(f"{self.values.size} from {span}")),
                ("orbits", text(f"{found} found, {stable} stable")),
                ("bifurcations", text(", ".join(f"{k} near {v:.6g}" for v, k in self.bifurcations) or "none")),
                ("points", text(", ".join(f"{p.kind} at {p.value:.6g}" for p in self.points) or "none")),
                ("hold", self.hold), ("method", self.method), ("stopped", self.stopped),
                ("interrupted", self.interrupted)]


def continue_orbit(
    params: Params,
    axis: str,
    values: Sequence[float] | np.ndarray,
    z0: np.ndarray | None = None,
    n_impacts: int = 1,
    progress: ProgressArg = False,
    hold: Hold = DEFAULT_HOLD,
    method: str = "natural",
    step: float | None = None,
    min_step: float | None = None,
    max_step: float | None = None,
    max_points: int | None = None,
    **shooting: Any,
) -> Branch:
    """Follow a periodic orbit in ``axis`` over ``values``: natural continuation (each solve started from the
    previous orbit) or pseudo-arclength continuation (through folds).

    Both stable and unstable orbits are found (Newton does not care about stability), so the branch can be
    drawn through a loss of stability; ``Branch.bifurcations`` names where a multiplier crosses the unit circle.

    With ``method="arclength"`` the unknowns are ``u = (z / Z_SCALE, p / |p0|)`` (``Z_SCALE`` = 1 cm, 0.1 m/s,
    0.1 m/s; ``p0 = values[0]``): from the orbit at ``values[0]`` a tangent predictor and a Newton corrector on
    the bordered system ``[P(z, p) - z; t . (u - u_pred)] = 0`` (``DP`` from the variational equations, ``dP/dp``
    by forward differences) follow the branch towards ``values[-1]``, through folds, until it leaves
    ``[min(values), max(values)]`` (the point outside is dropped, as :func:`vibrodrill.continue_boundary` drops
    its point outside the box; a change between the last point and it is still located, and kept if inside the
    range). Every sign change of a test function (:func:`bifurcation_tests`) between two
    points is located by regula falsi along the chord and kept in ``Branch.points`` if the multipliers there
    confirm it; every change of the event sequence is located by bisection (a ``"grazing"`` point, with which of
    :func:`grazing_margins` changes sign).

    Parameters
    ----------
    params : Params
        Everything but ``axis``, with ``impact=True``.
    axis : str
        Any axis of ``params.AXES`` (a ``Params`` float field, ``beta`` or ``frequency_ratio``), set by
        :meth:`Params.with_axes`.
    values : sequence of float
        The axis values, in the order they are followed [SI].
    z0 : array_like (3,), optional
        Section point to start the first solve from (default: a simulated approach, see
        :func:`find_periodic_orbit`).
    n_impacts : int
        First touches per period.
    progress : bool or callable
        A progress bar on stderr (tqdm), nothing, or ``progress(done, total)`` after every value.
    hold : {"k2", "frequency_ratio"}
        What a ``beta`` axis keeps besides ``m1`` (default ``"k2"``, ``params.DEFAULT_HOLD``).
    method : {"natural", "arclength"}
        ``"natural"`` (default): one solve at each of ``values``. ``"arclength"``: pseudo-arclength from
        ``values[0]`` towards ``values[-1]``; the branch's values are where its steps land.
    step, min_step, max_step : float, optional
        ``"arclength"`` only: first, smallest and largest step in the scaled unknowns (default 0.02, 1e-5, 0.1):
        halved when the corrector fails, grown by 1.5 after a step of at most 3 iterations.
    max_points : int, optional
        ``"arclength"`` only: the most points on the branch (default 200).
    **shooting
        Passed to :func:`find_periodic_orbit` (``tol``, ``max_iter``, ``rtol``, ``atol``, ``t_approach``).

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        For a bad argument (the message names it). A value where shooting fails gets no orbit instead.

    Notes
    -----
    A ``KeyboardInterrupt`` (Ctrl-C) stops the continuation cleanly, as it stops a sweep: the orbits found so far
    are kept, the values not reached have none, ``Branch.interrupted`` is True and a ``RuntimeWarning`` says how
    far it got.

    Examples
    --------
    >>> import vibrodrill as vd
    >>> b = vd.continue_orbit(vd.Params(gap=0.01, c0=60000.0), "gap", [0.01, 0.0105], progress=False)
    >>> [o.stable for o in b.orbits]                      # two values, about a second
    [True, True]
    """
    require("params", params, Params)
    check_axis_names((axis,), "continuation")
    check_hold(hold)
    vals = np.array(finite_reals("values", values), dtype=float)
    if vals.size < 1:
        raise ValueError(f"values = {values!r} is out of range: must be a non-empty 1-D sequence")
    n_impacts = count_at_least("n_impacts", n_impacts, 1)
    z = None if z0 is None else _section_point("z0", z0)
    _check_shooting_options(shooting)
    # every value is a valid scene (else each bad one would only read as a failed shooting), checked at the ends
    check_box(params, "values", {axis: (float(vals.min()), float(vals.max()))}, hold)
    check_progress(progress)
    if method not in ("natural", "arclength"):
        raise ValueError(f"method = {method!r} is out of range: must be 'natural' or 'arclength'")
    if method == "arclength":
        if vals.size < 2 or vals[0] == vals[-1]:
            raise ValueError(f"values = {values!r} is out of range: method='arclength' needs a start and a "
                             "different stop")
        return _arclength_branch(params, axis, vals, z, n_impacts, progress, hold,
                                 Steps.checked(step, min_step, max_step, max_points), shooting)
    for name, given in (("step", step), ("min_step", min_step), ("max_step", max_step), ("max_points", max_points)):
        if given is not None:
            raise ValueError(f"{name} = {given!r} is out of range: only with method='arclength'")
    orbits: list[PeriodicOrbit | None] = []
    failures: list[str] = []
    interrupted = False
    with Progress(vals.size, progress, desc="continuation", unit="orbits") as bar:
        try:
            for v in vals:
                p = params.with_axes({axis: float(v)}, hold)
                orb: PeriodicOrbit | None
                try:
                    orb = find_periodic_orbit(p, z, n_impacts, **shooting)
                    z = orb.z
                except KeyboardInterrupt:
                    raise  # an interrupt stops the continuation, it is not a failed value
                except (ValueError, IntegrationError) as e:
                    orb = None
                    failures.append(f"{type(e).__name__}: {e}")
                else:
                    failures.append("")
                orbits.append(orb)
                bar.step(failed=orb is None)
        except KeyboardInterrupt:
            interrupted = True
    if interrupted:
        warnings.warn(f"continuation interrupted: {len(orbits)} of {vals.size} values done, the others have no "
                      "orbit", RuntimeWarning, stacklevel=2)
        failures += ["interrupted"] * (vals.size - len(orbits))
        orbits += [None] * (vals.size - len(orbits))
    mm = np.array([np.max(np.abs(o.multipliers)) if o else np.nan for o in orbits])
    bif: list[tuple[float, str]] = []
    for i in range(1, len(orbits)):
        a, b = orbits[i - 1], orbits[i]
        if a is None or b is None:
            continue
        if a.events != b.events:
            # the switching sequence changed: the orbit crossed a switching surface tangentially in between
            bif.append((0.5 * (vals[i - 1] + vals[i]), "grazing"))
        if a.stable == b.stable:
            continue
        lead = b.multipliers[0] if not b.stable else a.multipliers[0]
        kind = "neimark_sacker" if abs(lead.imag) > 1e-9 else ("period_doubling" if lead.real < 0 else "fold")
        bif.append((0.5 * (vals[i - 1] + vals[i]), kind))
    return Branch(axis, vals, orbits, mm, bif, hold, interrupted, failures=tuple(failures))


#: Scales of the section point ``(x1, x1', x2')`` in the continuation's unknowns [m, m/s, m/s]: arclength and
#: step sizes are measured in these units (and a parameter in units of its starting value), so that one step
#: moves every coordinate by a comparable fraction.
Z_SCALE = np.array([0.01, 0.1, 0.1])
#: Relative step of the forward differences for dP/dp: the map is computed to rtol 1e-11, so 1e-6 leaves a
#: relative error near 1e-5 in the derivative, enough for a Newton corrector that converges linearly at that rate.
_DP_STEP = 1e-6


def adjugate(J: np.ndarray) -> np.ndarray:
    """The adjugate of a 3x3 matrix (``det(J) inv(J)``, defined also when ``J`` is singular, as in sticking).

    Its eigenvalues are the products ``lambda_i lambda_j`` (i < j) of ``J``'s: for a 3x3 matrix it is the
    bialternate product ``J (.) J`` up to ordering, which is why it gives the Neimark-Sacker test.
    """
    a0, a1, a2 = np.asarray(J, dtype=float)
    return np.column_stack([np.cross(a1, a2), np.cross(a2, a0), np.cross(a0, a1)])


def bifurcation_tests(J: np.ndarray) -> dict[str, float]:
    """The test functions of the map's Jacobian ``DP`` (3x3), each zero at its bifurcation.

    ``"fold"``: ``det(DP - I)`` (a multiplier at +1); ``"period_doubling"``: ``det(DP + I)`` (at -1);
    ``"neimark_sacker"``: ``det(adj(DP) - I) = prod_{i<j} (lambda_i lambda_j - 1)``, zero when a complex pair
    has ``|lambda|^2 = 1``. A polynomial in the entries of ``DP``, it is smooth where an eigenvalue test is not
    (the leading pair turns real, the ordering swaps); its one false zero, a real pair with product 1 (a neutral
    saddle), is told apart by looking at the multipliers where it vanishes (:func:`classify_bifurcation`).
    """
    eye = np.eye(3)
    return {"fold": float(np.linalg.det(J - eye)), "period_doubling": float(np.linalg.det(J + eye)),
            "neimark_sacker": float(np.linalg.det(adjugate(J) - eye))}


def classify_bifurcation(multipliers: np.ndarray, kind: str, tol: float = 1e-3) -> bool:
    """Whether the multipliers at a zero of ``kind``'s test function show that bifurcation (within ``tol``)."""
    m = np.asarray(multipliers)
    real = m[np.abs(m.imag) <= 1e-9 * np.maximum(1.0, np.abs(m))].real
    if kind == "fold":
        return bool(real.size and np.min(np.abs(real - 1)) < tol)
    if kind == "period_doubling":
        return bool(real.size and np.min(np.abs(real + 1)) < tol)
    if kind == "neimark_sacker":
        pair = m[m.imag > 1e-9]
        return bool(pair.size and np.min(np.abs(np.abs(pair) - 1)) < tol)
    raise ValueError(f"kind = {kind!r} is out of range: must be 'fold', 'period_doubling' or 'neimark_sacker'")


#: The striker's velocity at first touch [m/s] that stands for the grazing of the impact itself (the blow
#: vanishing, where the impacting orbit is born from or dies into motion clear of the bit). The section needs
#: ``x2' > 0``, and near zero the map has the square-root singularity of a grazing (``DP`` grows like
#: ``1 / x2'``), so Newton converges there only below ~1e-4 m/s with ever smaller steps; at 5 mm/s it converges
#: in a few iterations and the curve lies within ``5 mm/s / |d x2' / d p|`` of the zero-velocity one.
IMPACT_GRAZING_VELOCITY = 5e-3


def grazing_margins(orbit: PeriodicOrbit, samples: int = 4000) -> dict[str, float]:
    """How far the orbit is from a grazing: each margin crosses zero at one.

    ``"impact"``: the striker's velocity at first touch less ``IMPACT_GRAZING_VELOCITY`` [m/s] (the blow itself
    vanishing).

    ``"contact"``: the highest free-flight maximum of ``x2`` less the gap [m] (< 0: clear of the bit; it reaches 0
    where a second contact appears at zero depth; NaN with no free maximum). ``"stick"``: without sticking, the
    lowest minimum of the bit velocity ``x' = x1' + v`` in forward slip [m/s] (> 0); with sticking,
    ``-v t_stick / period`` (< 0), so the margin passes through 0 continuously where a stick appears or vanishes.
    Maxima and minima come from ``samples`` samples over one period, refined by a parabola through three.
    """
    p = orbit.params
    r = simulate(p, t_end=orbit.period, y0=orbit.state, t_eval=np.linspace(0.0, orbit.period, samples),
                 rtol=1e-11, atol=1e-13)
    x2, free = r.y[:, 1], ~r.contact
    contact = _extremum(x2, free, +1)
    contact = contact - p.gap if math.isfinite(contact) else math.nan
    t_stick = float(r.stats["time_stick"])
    if t_stick > 0:
        stick = -p.v * t_stick / orbit.period
    else:
        slip = r.mode == SLIP_FORWARD
        stick = _extremum(r.bit_velocity, slip, -1)
        stick = float(np.min(r.bit_velocity[slip])) if not math.isfinite(stick) and slip.any() else stick
    return {"impact": float(orbit.z[2] - IMPACT_GRAZING_VELOCITY), "contact": float(contact),
            "stick": float(stick)}


def _extremum(y: np.ndarray, where: np.ndarray, sign: int) -> float:
    """The largest (sign +1) or smallest (-1) interior local extremum of samples ``y`` inside the mask, refined by
    a parabola through the three samples around it; NaN when there is none."""
    s = sign * np.asarray(y, dtype=float)
    i = np.arange(1, s.size - 1)
    ok = where[i - 1] & where[i] & where[i + 1] & (s[i] >= s[i - 1]) & (s[i] >= s[i + 1]) & (s[i] > s[i - 1])
    if not ok.any():
        return math.nan
    best = -math.inf
    for k in i[ok]:
        a, b, c = s[k - 1], s[k], s[k + 1]
        den = a - 2 * b + c
        best = max(best, b - (a - c) ** 2 / (8 * den) if den < 0 else b)
    return sign * best


@dataclass(frozen=True)
class BifurcationPoint(ReadOnlyArrays):
    """A bifurcation or switching-sequence change located on a branch: a start for
    :func:`vibrodrill.continue_boundary`.

    Attributes
    ----------
    kind : str
        ``"fold"`` (a multiplier through +1), ``"period_doubling"`` (-1), ``"neimark_sacker"`` (a complex pair
        through the unit circle) or ``"grazing"`` (the sequence of switches along the orbit changes).
    axis : str
        The branch's axis.
    value : float
        Where it is, on ``axis`` [SI].
    orbit : PeriodicOrbit
        The orbit there (for a grazing: the last orbit before the change, within the bisection's width).
    test : float
        The test function there: ``det(DP - I)``, ``det(DP + I)``, ``det(adj DP - I)`` (see
        :func:`bifurcation_tests`), or the grazing margin [m or m/s] (see :func:`grazing_margins`).
    detail : str
        For a grazing, the event counts along one period before and after.
    margin : str
        For a grazing: ``"impact"``, ``"contact"`` or ``"stick"`` (which margin of :func:`grazing_margins`
        crosses zero); or "" (a change no margin measures: located, not followed).
    hold : str
        What a ``beta`` axis kept besides ``m1``.
    """

    kind: str
    axis: str
    value: float
    orbit: PeriodicOrbit
    test: float
    detail: str = ""
    margin: str = ""
    hold: str = DEFAULT_HOLD

    __repr__ = short_repr
    _repr_html_ = html_repr


class NoConvergence(Exception):
    """The corrector did not converge (the caller shrinks the step)."""


@dataclass(frozen=True)
class MapEvaluation:
    """One evaluation of the map at the continuation's unknowns."""

    params: Params
    z: np.ndarray
    residual: np.ndarray  # P(z, q) - z [SI]
    jacobian: np.ndarray  # DP (3x3)
    dq: np.ndarray  # dP/dq (3 x k) [SI per unit of each axis]
    period: float
    kinds: tuple[str, ...]
    q: np.ndarray

    def orbit(self, n_impacts: int, iterations: int) -> PeriodicOrbit:
        ev = _sorted_eigs(self.jacobian)
        return PeriodicOrbit(self.params, self.z, self.period, n_impacts, self.jacobian, ev,
                             bool(np.all(np.abs(ev) < 1)), float(np.max(np.abs(self.residual))), iterations,
                             self.kinds)


class OrbitFamily:
    """The map ``P(z; q)`` over parameter axes ``q``, in the scaled unknowns ``u = (z / Z_SCALE, q / q_scale)``
    of the pseudo-arclength continuations (one parameter here, two in :mod:`vibrodrill.studies.boundaries`)."""

    def __init__(self, params: Params, axes: Sequence[str], q0: Sequence[float], hold: str, n_impacts: int,
                 rtol: float = 1e-11, atol: float = 1e-13) -> None:
        self.base, self.axes, self.hold, self.n_impacts = params, tuple(axes), hold, n_impacts
        self.rtol, self.atol = rtol, atol
        self.q_scale = np.array([abs(v) if v != 0 else 1.0 for v in q0], dtype=float)
        self.t_max = max(5.0, 10.0 * n_impacts)
        self._period: float | None = None
        #: central rather than forward differences for dP/dq (twice the maps, error O(h^2) instead of O(h))
        self.central = False

    def params_at(self, q: np.ndarray) -> Params:
        return self.base.with_axes({a: float(v) for a, v in zip(self.axes, q)}, self.hold)  # type: ignore[arg-type]

    def pack(self, z: np.ndarray, q: Sequence[float] | np.ndarray) -> np.ndarray:
        return np.concatenate([np.asarray(z) / Z_SCALE, np.asarray(q, dtype=float) / self.q_scale])

    def unpack(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return u[:3] * Z_SCALE, u[3:] * self.q_scale

    def evaluate(self, u: np.ndarray, dq: bool = True) -> MapEvaluation:
        """``P(z; q) - z``, ``DP`` (variational) and, with ``dq``, ``dP/dq`` (forward or central differences)."""
        z, q = self.unpack(u)
        p = self.params_at(q)
        zn, period, jac, kinds = poincare_map(p, z, self.n_impacts, self.t_max, self.rtol, self.atol,
                                              guess_period=self._period)
        assert jac is not None  # variational=True
        self._period = period
        cols = []
        for j in range(len(q) if dq else 0):
            h = _DP_STEP * self.q_scale[j]
            ends = []
            for sign in ((1.0, -1.0) if self.central else (1.0,)):
                qq = q.copy()
                qq[j] += sign * h
                ends.append(poincare_map(self.params_at(qq), z, self.n_impacts, self.t_max, self.rtol, self.atol,
                                         variational=False, guess_period=period)[0])
            cols.append((ends[0] - ends[1]) / (2 * h) if self.central else (ends[0] - zn) / h)
        dqm = np.column_stack(cols) if cols else np.zeros((3, 0))
        return MapEvaluation(p, z, zn - z, jac, dqm, period, kinds, q)

    def scaled_jacobian(self, e: MapEvaluation) -> np.ndarray:
        """d(residual / Z_SCALE) / du: the rows of the bordered system for ``P(z; q) - z = 0``."""
        jz = (e.jacobian - np.eye(3)) * Z_SCALE[None, :] / Z_SCALE[:, None]
        jq = e.dq * self.q_scale[None, :] / Z_SCALE[:, None]
        return np.hstack([jz, jq])


#: Estimated bookkeeping of one point of a continuation [bytes] (``_support.checks.check_work``): the map's
#: evaluation there (state, residual, Jacobians, ``Params``) and the orbit made from it.
BRANCH_POINT_BYTES = 4000


@dataclass(frozen=True)
class Steps:
    """Step-size control of a pseudo-arclength continuation, in the scaled unknowns (see ``Z_SCALE``) [-]."""

    initial: float = 0.02
    minimum: float = 1e-5
    maximum: float = 0.1
    max_points: int = 200
    #: grow after a step the corrector took at most this many iterations for
    easy: int = 3

    @staticmethod
    def checked(step: Any, min_step: Any, max_step: Any, max_points: Any) -> Steps:
        d = Steps()
        s = Steps(positive_real("step", step) if step is not None else d.initial,
                  positive_real("min_step", min_step) if min_step is not None else d.minimum,
                  positive_real("max_step", max_step) if max_step is not None else d.maximum,
                  count_at_least("max_points", max_points, 2) if max_points is not None else d.max_points)
        if not s.minimum <= s.initial <= s.maximum:
            raise ValueError(f"step = {s.initial} is out of range: must be within [min_step, max_step] = "
                             f"[{s.minimum}, {s.maximum}]")
        check_work("max_points", repr(s.max_points), s.max_points, BRANCH_POINT_BYTES, "branch points")
        return s


#: How often a Newton step that leaves the map's domain is halved before the correction fails.
_BACKTRACKS = 6


def correct(fn: Any, u_pred: np.ndarray, normal: np.ndarray, tol: float, max_iter: int = 8) -> tuple[Any, ...]:
    """Newton on the bordered system ``[R(u); normal . (u - u_pred)] = 0`` from ``u_pred``.

    ``fn(u)`` returns ``(R, A, error, info)``: the residual, its Jacobian (k x (k+1)), the convergence measure
    and what to keep. Returns ``(u, A, info, iterations)``; raises ``NoConvergence``.
    """
    u = np.array(u_pred, dtype=float)
    du = np.zeros_like(u)
    for it in range(max_iter + 1):
        for _ in range(_BACKTRACKS + 1):
            try:
                R, A, err, info = fn(u)
                break
            except (ValueError, IntegrationError) as exc:  # left the section's side, no return
                if it == 0 or not np.any(du):
                    raise NoConvergence(str(exc)) from None
                # near a grazing the full Newton step can overshoot to x2' <= 0: go half as far
                du *= 0.5
                u = u - du
        else:
            raise NoConvergence("the Newton steps leave the section")
        if err < tol:
            return u, A, info, it
        if it == max_iter:
            break
        M = np.vstack([A, normal])
        rhs = np.concatenate([-R, [-float(normal @ (u - u_pred))]])
        try:
            du = np.linalg.solve(M, rhs)
        except np.linalg.LinAlgError:
            break
        if not np.all(np.isfinite(du)):
            break
        u = u + du
    raise NoConvergence("no convergence")


def tangent(A: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """The unit null vector of ``A`` (k x (k+1)), oriented along ``previous``."""
    t = np.linalg.svd(A)[2][-1]
    return t if float(t @ previous) >= 0 else -t


def follow(fn: Any, u0: np.ndarray, A0: np.ndarray, info0: Any, direction: np.ndarray, steps: Steps,
           inside: Any, tol: float, bar: Progress | None = None,
           max_iter: int = 8) -> tuple[list[np.ndarray], list[Any], str, list[int], tuple[np.ndarray, Any] | None]:
    """Pseudo-arclength continuation of ``R(u) = 0`` from a solution ``u0``: tangent predictor, bordered Newton
    corrector, the step halved on a failed correction (or a jump: a corrector that moved more than the step, or
    a tangent that turned by more than ~37 degrees) and grown by 1.5 after an easy one.

    Returns the points, what ``fn`` kept at each, why it stopped (the reason ``inside(u, info)`` gave; ``inside``
    returns "" to go on; ``"max_points"``; ``"step below min_step"``; ``"interrupted"``), the corrector's
    iterations at each point (0 at ``u0``), and the point ``inside`` refused as ``(u, info)`` (else None). That
    point is not among the points: a continuation keeps only points inside its range, box and conditions (the
    one rule of ``continue_orbit(method="arclength")`` and ``continue_boundary``); a caller may still locate a
    change between the last point and it.
    """
    us, infos, iterations = [np.asarray(u0, float)], [info0], [0]
    t = tangent(A0, direction)
    ds = steps.initial
    stopped = "max_points"
    beyond: tuple[np.ndarray, Any] | None = None
    try:
        while len(us) < steps.max_points:
            u = us[-1]
            try:
                un, An, info, it = correct(fn, u + ds * t, t, tol, max_iter)
                tn = tangent(An, t)
                if np.linalg.norm(un - u) > 2.0 * ds or float(tn @ t) < 0.8:
                    raise NoConvergence("jumped")
            except NoConvergence:
                ds *= 0.5
                if ds < steps.minimum:
                    stopped = "step below min_step"
                    break
                continue
            reason = inside(un, info)
            if reason:
                stopped, beyond = reason, (un, info)
                break
            us.append(un)
            infos.append(info)
            iterations.append(it)
            t = tn
            if bar is not None:
                bar.step()
            if it <= steps.easy:
                ds = min(1.5 * ds, steps.maximum)
    except KeyboardInterrupt:
        stopped = "interrupted"
    return us, infos, stopped, iterations, beyond


def _grazing_margin_of(before: dict[str, int], after: dict[str, int]) -> str:
    """Which margin of :func:`grazing_margins` crosses zero at a change of the event counts: ``"stick"`` when a
    stick (with its slip) appears or vanishes and nothing else changes, ``"contact"`` when a contact does; ""
    for any other change (e.g. a stick turning into a reversal: the force at zero velocity crossing the static
    threshold, a sliding bifurcation no margin measures), which is located but not followed."""
    changed = {k for k in set(before) | set(after) if before.get(k, 0) != after.get(k, 0)}
    if changed and changed <= {"stick", "slip"}:
        return "stick"
    if changed and changed <= {"contact_on", "contact_off"}:
        return "contact"
    return ""


def event_counts(kinds: tuple[str, ...]) -> dict[str, int]:
    return {k: kinds.count(k) for k in sorted(set(kinds))}


def locate_zero(fn: Any, ua: np.ndarray, ub: np.ndarray, g: Any, ga: float, gb: float, tol: float,
                iterations: int = 24, gtol: float = 1e-10) -> tuple[np.ndarray, np.ndarray, Any, float] | None:
    """A zero of the scalar ``g(info)`` between two points of a branch: regula falsi (Illinois) on the position
    along the chord, each trial corrected back onto the branch in the plane normal to the chord."""
    chord = ub - ua
    normal = chord / np.linalg.norm(chord)
    sa, sb, side = 0.0, 1.0, 0
    best = None
    for _ in range(iterations):
        s = (sa * gb - sb * ga) / (gb - ga) if gb != ga else 0.5 * (sa + sb)
        s = min(max(s, sa + 1e-3 * (sb - sa)), sb - 1e-3 * (sb - sa))
        try:
            u, A, info, _ = correct(fn, ua + s * chord, normal, tol)
        except NoConvergence:
            return best
        gs = float(g(info))
        best = (u, A, info, gs)
        if abs(gs) < gtol or sb - sa < 1e-9:
            break
        if (gs > 0) == (ga > 0):
            sa, ga = s, gs
            if side == -1:
                gb *= 0.5
            side = -1
        else:
            sb, gb = s, gs
            if side == +1:
                ga *= 0.5
            side = +1
    return best


def locate_change(fn: Any, ua: np.ndarray, ub: np.ndarray, same: Any, tol: float,
                  iterations: int = 16) -> tuple[np.ndarray, np.ndarray, Any] | None:
    """The last point before ``same(info)`` turns false between two points of a branch, by bisection along the
    chord (each trial corrected back onto the branch)."""
    chord = ub - ua
    normal = chord / np.linalg.norm(chord)
    sa, sb = 0.0, 1.0
    best = None
    for _ in range(iterations):
        s = 0.5 * (sa + sb)
        try:
            u, A, info, _ = correct(fn, ua + s * chord, normal, tol)
        except NoConvergence:
            sb = s  # the map is not smooth across the change: treat a failure as the other side
            continue
        if same(info):
            sa, best = s, (u, A, info)
        else:
            sb = s
    return best


#: How far past a branch's last point, in multiples of its last step along the secant, the map is tried for a
#: change of the switching sequence that stopped the corrector.
_PROBES = (1.0, 3.0, 10.0)
#: Past a branch's end, a return time that moves by more than this fraction of the period is a new first touch.
_RETURN_JUMP = 0.1


def _probe_end(fam: OrbitFamily, us: list[np.ndarray], last: MapEvaluation) -> BifurcationPoint | None:
    """Where a branch stops because the corrector fails (the steps shrank below ``min_step``) short of the impact's
    grazing, the map just past its last point usually runs through another switching sequence: a stick or a
    contact appears at zero depth there and the orbit does not continue smoothly. Return that change as a
    ``"grazing"`` point at the last orbit (its margin there is near zero), or None when the map past it keeps
    the sequence."""
    secant = us[-1] - us[-2]
    for h in _PROBES:
        try:
            e = fam.evaluate(us[-1] + h * secant, dq=False)
        except (ValueError, IntegrationError):
            continue
        if e.kinds != last.kinds:
            ca, cb = event_counts(last.kinds), event_counts(e.kinds)
            margin = _grazing_margin_of(ca, cb)
            orb = last.orbit(fam.n_impacts, 0)
            test = grazing_margins(orb)[margin] if margin else math.nan
            return BifurcationPoint("grazing", fam.axes[0], float(last.q[0]), orb, test,
                                    f"the branch ends where the sequence changes: {ca} -> {cb}", margin,
                                    fam.hold)
        if abs(e.period - last.period) > _RETURN_JUMP * last.period:
            # The same kinds, but the return comes at another time: a touch of the gap that the orbit's free
            # flight only grazed before now ends the map (a contact appearing at zero depth cuts the return short).
            orb = last.orbit(fam.n_impacts, 0)
            return BifurcationPoint("grazing", fam.axes[0], float(last.q[0]), orb, grazing_margins(orb)["contact"],
                                    f"the branch ends where a new touch of the gap moves the return: period "
                                    f"{last.period:.6g} s -> {e.period:.6g} s", "contact", fam.hold)
    return None


def _locate_points(fn: Any, us: list[np.ndarray], infos: list[MapEvaluation], n_impacts: int, axis: str, hold: Hold,
                   tol: float, points: list[BifurcationPoint]) -> None:
    """Locate, between consecutive points of an arclength branch, every change of the switching sequence, zero
    of the impact velocity and bifurcation, appending each to ``points`` as it is found (so that an interrupt
    keeps those located)."""
    for i in range(1, len(us)):
        a, b = infos[i - 1], infos[i]
        if a.kinds != b.kinds:
            found = locate_change(fn, us[i - 1], us[i], lambda e, k=a.kinds: e.kinds == k, tol)
            e = found[2] if found else a
            ca, cb = event_counts(a.kinds), event_counts(b.kinds)
            margin = _grazing_margin_of(ca, cb)
            orb = e.orbit(n_impacts, 0)
            test = grazing_margins(orb)[margin] if margin else math.nan
            points.append(BifurcationPoint("grazing", axis, float(e.q[0]), orb, test, f"{ca} -> {cb}", margin,
                                           hold))
            continue  # across a change of the switching sequence the tests jump: no crossing is read there
        ga, gb = a.z[2] - IMPACT_GRAZING_VELOCITY, b.z[2] - IMPACT_GRAZING_VELOCITY
        if (ga > 0) != (gb > 0):
            loc = locate_zero(fn, us[i - 1], us[i], lambda e: e.z[2] - IMPACT_GRAZING_VELOCITY, ga, gb, tol)
            if loc is not None:
                orb = loc[2].orbit(n_impacts, 0)
                points.append(BifurcationPoint("grazing", axis, float(loc[2].q[0]), orb, loc[3],
                                               "the impact velocity falls to zero", "impact", hold))
        ta, tb = bifurcation_tests(a.jacobian), bifurcation_tests(b.jacobian)
        for kind in ("fold", "period_doubling", "neimark_sacker"):
            if (ta[kind] > 0) == (tb[kind] > 0):
                continue
            loc = locate_zero(fn, us[i - 1], us[i], lambda e, k=kind: bifurcation_tests(e.jacobian)[k],
                              ta[kind], tb[kind], tol)
            if loc is None:
                continue
            orb = loc[2].orbit(n_impacts, 0)
            if classify_bifurcation(orb.multipliers, kind):
                points.append(BifurcationPoint(kind, axis, float(loc[2].q[0]), orb, loc[3], "", "", hold))


def _arclength_branch(params: Params, axis: str, vals: np.ndarray, z0: np.ndarray | None, n_impacts: int,
                      progress: ProgressArg, hold: Hold, steps: Steps, shooting: dict[str, Any]) -> Branch:
    """``continue_orbit(method="arclength")``: see its docstring."""
    start, stop = float(vals[0]), float(vals[-1])
    lo, hi = min(start, stop), max(start, stop)
    first = find_periodic_orbit(params.with_axes({axis: start}, hold), z0, n_impacts, **shooting)
    tol = float(shooting.get("tol", _SHOOTING.parameters["tol"].default))
    fam = OrbitFamily(params, (axis,), (start,), hold, n_impacts, shooting.get("rtol", 1e-11),
                      shooting.get("atol", 1e-13))

    def fn(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, MapEvaluation]:
        e = fam.evaluate(u)
        return e.residual / Z_SCALE, fam.scaled_jacobian(e), float(np.max(np.abs(e.residual))), e

    def inside(u: np.ndarray, e: MapEvaluation) -> str:
        return "" if lo <= e.q[0] <= hi else "left the range"

    u0 = fam.pack(first.z, [start])
    _, A0, _, e0 = fn(u0)
    direction = np.zeros(4)
    direction[3] = 1.0 if stop >= start else -1.0
    with Progress(steps.max_points, progress, desc="arclength", unit="orbits") as bar:
        bar.step()
        us, infos, stopped, iters, beyond = follow(fn, u0, A0, e0, direction, steps, inside, tol, bar)
    iters[0] = first.iterations
    orbits: list[PeriodicOrbit | None] = [e.orbit(n_impacts, it) for e, it in zip(infos, iters)]
    values = np.array([e.q[0] for e in infos])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(np.array(us), axis=0), axis=1))])
    points: list[BifurcationPoint] = []
    # once interrupted, the locating (many shooting solves per interval) is skipped; a second Ctrl-C during it
    # keeps the branch and the points located so far
    if stopped != "interrupted":
        try:
            # a change between the last point and the one past the range is located too, and kept if inside it
            ends = ([beyond[0]], [beyond[1]]) if beyond is not None else ([], [])
            _locate_points(fn, us + ends[0], infos + ends[1], n_impacts, axis, hold, tol, points)
            points[:] = [pt for pt in points if lo <= pt.value <= hi]
            if stopped == "step below min_step" and infos[-1].z[2] < IMPACT_GRAZING_VELOCITY:
                stopped += " (the impact velocity falls to zero: a grazing of the impact)"
            elif stopped == "step below min_step" and len(us) >= 2:
                end = _probe_end(fam, us, infos[-1])
                if end is not None:
                    points.append(end)
                    stopped += f" ({end.detail})"
        except KeyboardInterrupt:
            stopped = "interrupted"
    mm = np.array([np.max(np.abs(o.multipliers)) if o else np.nan for o in orbits])
    if stopped == "interrupted":
        warnings.warn(f"continuation interrupted: {len(orbits)} points done", RuntimeWarning, stacklevel=3)
    bif = [(pt.value, pt.kind) for pt in points]
    return Branch(axis, values, orbits, mm, bif, hold, stopped == "interrupted", "arclength", s, tuple(points),
                  stopped)
