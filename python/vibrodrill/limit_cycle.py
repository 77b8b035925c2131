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

from . import _core
from ._core import IntegrationError
from ._fields import count_at_least, finite_reals, positive_real, require
from ._frozen import ReadOnlyArrays
from ._parallel import Progress, ProgressArg
from .options import SolverOptions
from .params import DEFAULT_HOLD, HOLDS, Hold, Params, check_axis_names
from .simulation import Result, simulate

_SECTION_AXES = (0, 2, 3)  # x1, x1', x2' (x2 = gap on the section)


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

    @property
    def state(self) -> np.ndarray:
        """The full state ``(x1, x2, x1', x2')`` at the section point."""
        return _embed(self.params, self.z)


def _first_touches(r: Result, p: Params) -> np.ndarray:
    """Indices of the contact_on events on the section (x2 reaching the gap moving in), not re-contacts above it."""
    ev = r.events
    on_gap = np.abs(ev.state[:, 1] - p.gap) <= 1e-9 * max(1.0, p.gap) if len(ev) else np.zeros(0, bool)
    return np.nonzero((ev.kind == "contact_on") & on_gap & (ev.state[:, 3] > 0))[0]


def _embed(p: Params, z: np.ndarray) -> np.ndarray:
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
        r = simulate(p, t_end=horizon, y0=_embed(p, zz), t_eval=[], rtol=rtol, atol=atol, variational=variational)
        on = _first_touches(r, p)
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
        jac = (proj @ phi[k])[np.ix_(_SECTION_AXES, _SECTION_AXES)]
    return y[list(_SECTION_AXES)], float(r.events.t[k]), jac, tuple(str(s) for s in r.events.kind[: k + 1])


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
    """
    p = require("params", params, Params)
    n_impacts = count_at_least("n_impacts", n_impacts, 1)
    t_approach, tol, max_iter = _check_shooting(t_approach, tol, max_iter)
    if z0 is None:
        r = simulate(p, t_end=t_approach, t_eval=[])
        on = _first_touches(r, p)
        if on.size == 0:
            raise ValueError(f"params give no impact in t_approach = {t_approach} s: no periodic vibro-impact orbit")
        z = r.events.state[on[-1]][list(_SECTION_AXES)].copy()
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
    """

    axis: str
    values: np.ndarray
    orbits: list[PeriodicOrbit | None]
    max_multiplier: np.ndarray
    bifurcations: list[tuple[float, str]]
    hold: str = DEFAULT_HOLD
    interrupted: bool = False


def continue_orbit(
    params: Params,
    axis: str,
    values: Sequence[float] | np.ndarray,
    z0: np.ndarray | None = None,
    n_impacts: int = 1,
    progress: ProgressArg = False,
    hold: Hold = DEFAULT_HOLD,
    **shooting: Any,
) -> Branch:
    """Follow a periodic orbit in ``axis`` over ``values``, each solve started from the previous orbit.

    Both stable and unstable orbits are found (Newton does not care about stability), so the branch can be
    drawn through a loss of stability; ``Branch.bifurcations`` names where a multiplier crosses the unit circle.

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
    """
    require("params", params, Params)
    check_axis_names((axis,), "continuation")
    if hold not in HOLDS:
        raise ValueError(f"hold = {hold!r} is out of range: must be one of {list(HOLDS)}")
    vals = np.array(finite_reals("values", values), dtype=float)
    if vals.size < 1:
        raise ValueError(f"values = {values!r} is out of range: must be a non-empty 1-D sequence")
    n_impacts = count_at_least("n_impacts", n_impacts, 1)
    z = None if z0 is None else _section_point("z0", z0)
    _check_shooting_options(shooting)
    orbits: list[PeriodicOrbit | None] = []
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
                except (ValueError, IntegrationError):
                    orb = None
                orbits.append(orb)
                bar.step(failed=orb is None)
        except KeyboardInterrupt:
            interrupted = True
    if interrupted:
        warnings.warn(f"continuation interrupted: {len(orbits)} of {vals.size} values done, the others have no "
                      "orbit", RuntimeWarning, stacklevel=2)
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
    return Branch(axis, vals, orbits, mm, bif, hold, interrupted)
