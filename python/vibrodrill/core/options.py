"""Solver options as one frozen object, from the keyword arguments of ``simulate`` to the core's ``Options``."""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .. import _core
from .._support import checks as _fields
from .params import Params

MethodName = Literal["bdf", "adams", "dopri5", "verner", "fehlberg8", "auto"]
FrictionName = Literal["switched", "regularised", "sign"]
EventLocationName = Literal["roots", "step_end"]

#: The Python names of the core's enumerators. ``"auto"`` is not one: ``SolverOptions.resolve`` turns it into one.
METHODS: dict[str, _core.Method] = {
    "bdf": _core.Method.Bdf,
    "adams": _core.Method.Adams,
    "dopri5": _core.Method.DormandPrince,
    "verner": _core.Method.Verner,
    "fehlberg8": _core.Method.Fehlberg,
}
FRICTIONS: dict[str, _core.Friction] = {
    "switched": _core.Friction.Switched,
    "regularised": _core.Friction.Regularised,
    "sign": _core.Friction.Sign,
}
EVENT_LOCATIONS: dict[str, _core.EventLocation] = {
    "roots": _core.EventLocation.Roots,
    "step_end": _core.EventLocation.StepEnd,
}
#: What replaces the exact switching of eq 3 in each friction formulation (recorded in ``Result.settings``).
SMOOTHING: dict[str, str | None] = {
    "switched": None,
    "regularised": "tanh(x'/epsilon)",
    "sign": "sign(x'), sign(0) = 0; contact of eq 6 evaluated pointwise",
}

#: The default step budget per simulated second and its floor (``max_steps=None``), and the default bound on the
#: samples of one run (``max_samples``): the core's constants.
STEPS_PER_SECOND: int = _core.STEPS_PER_SECOND
STEP_FLOOR: int = _core.STEP_FLOOR
MAX_SAMPLES: int = _core.MAX_SAMPLES
#: The core's field table of ``Options`` (name, kind, unit, doc, range).
FIELDS: dict[str, _core.Field] = _fields.table(_core.Options)
#: Core fields that stay at the core's defaults: the Zeno guard and the dense-output switch of the benchmarks.
CORE_ONLY: tuple[str, ...] = ("zeno_events", "zeno_dt", "own_dense_output")
_CORE_VALUES: dict[str, Mapping[str, Any]] = {
    "method": METHODS, "friction": FRICTIONS, "event_location": EVENT_LOCATIONS
}
_NAMES: dict[str, Mapping[str, Any]] = {**_CORE_VALUES, "method": {**METHODS, "auto": None}}
_CORE = _core.Options()  # the core's defaults, which SolverOptions takes rather than restating

#: Below this regularisation width [m/s], BDF needs rtol <= ``BDF_NARROW_RTOL`` (docs/performance.md, section 6:
#: at epsilon = 1e-7 and rtol 1e-8 its answer is wrong by 1.6e-2 against 4e-7 at rtol 1e-10); a warning says so.
BDF_NARROW_EPSILON = 1e-6
BDF_NARROW_RTOL = 1e-10
#: Dormand-Prince 5(4)'s stability limit on the negative real axis: an explicit step h is stable for an
#: eigenvalue lambda when ``abs(h lambda) <= 3.3`` or so.
DOPRI5_STABILITY_LIMIT = 3.3
#: ``method="auto"`` calls a scene stiff, and picks BDF, when the step its tolerance implies is more than this many
#: times Dormand-Prince's stability step. Measured (tests/python/core/test_hardening.py, the extreme grid): an explicit
#: pair held below its accurate step by a factor r costs about r times its own accurate steps (c2 = 1e6 N s/m:
#: r = 5.5, 5.3x BDF's work; v_cr = 0.1 m/s: r = 5.1, 1.3x), while BDF on a scene whose stiffness it only visits
#: (regularised friction at epsilon = 1e-4 m/s, r = 20) costs at most 1.4x Dormand-Prince's work.
AUTO_STIFFNESS = 3.0
#: The step the tolerance implies, TOLERANCE_STEP rtol^(1/5) / omega: measured on the paper's scenes,
#: Dormand-Prince steps 2.1-2.3 rtol^(1/5) / omega at rtol 1e-12 to 1e-8 (omega the bit's frequency).
TOLERANCE_STEP = 2.0
#: On a non-stiff scene ``method="auto"`` takes Verner 6(5) below this rtol and Dormand-Prince 5(4) at and above it
#: (docs/performance.md, section 13e; ``bench/auto_rule.py``: 60-s runs from rest of the paper's scenes, three
#: launches 1e-12 apart, on the -O2 library). From rtol 1e-6 down Verner is cheaper than Dormand-Prince at the same
#: rtol (1.0-1.9x; at the default 1e-8 1.3-1.8x, with half the steps) and more accurate (2-20x in final state), on
#: every scene but one point (1e-10 without impact: 1.8e-9 against 1.2e-9); at 1e-5 Dormand-Prince is the cheaper
#: on all three scenes (by 3-10 %). Fehlberg 7(8) is the cheapest to a given final-state error but at the same rtol
#: is 2.5x less accurate than Dormand-Prince without impact, and its samples (degree-5 dense output over its long
#: steps) are worse at every tolerance: it is never picked, only pinned.
HIGH_ORDER_RTOL = 1e-5
#: Eigenvalues with a damping ratio ``-Re(lambda) / abs(lambda)`` up to this one (and growing ones) oscillate:
#: motion the solution follows, unless it dies out faster than the slowest of them turns a radian. The rest are
#: transients that an implicit method steps over and an explicit one must stay stable on.
RESOLVED_DAMPING = 0.5


#: The bit's states at which each mode's Jacobian is taken: where its rates are largest, sliding with the drive
#: (u = v) and just off rest (u -> 0+, where eq 1's slope and tanh's are steepest), and the stick (switched
#: friction) or the creep at u = 0 (the smooth formulations). Each is (name, x1' [m/s] as a multiple of -v, bit mode).
_BIT_STATES = (("slide at u = v", 0.0, 1), ("slide from rest", 1.0 - 1e-9, 1))


def _bit_states(params: Params, friction: str) -> list[tuple[str, float, int]]:
    """The bit's (name, x1' [m/s], bit mode) at which the modes' Jacobians are taken (``_BIT_STATES``)."""
    v = params.v
    states = [(name, -v * share, bit) for name, share, bit in _BIT_STATES]
    states.append(("stick", -v, 0) if friction == "switched" else ("creep at u = 0", -v, 1))
    return states


def blow_speed(params: Params, y0: np.ndarray | None = None) -> float:
    """The striker speed [m/s] of the blow the stiffness test puts the touching modes through: the drive speed
    ``v`` (the bit swings by about ``v`` between stick and sliding with the drive, and the striker follows it), or
    faster when the launch holds more energy: ``sqrt(2 E0 / m2)``, with ``E0`` the launch's kinetic, spring and
    contact-spring energy in the drive frame (eq 6's ``k0 (x2 - gap)^2 / 2`` for a launch inside the contact),
    what that energy would give the striker as its speed, rounded up to a power of two (launches of about the same
    energy share one choice, and ``SolverOptions.resolve``'s cache)."""
    v = params.v
    if y0 is None:
        return v
    x1, x2, u1, u2 = (float(c) for c in y0)
    pen = x2 - params.gap if params.impact else 0.0
    d = x1 - x2  # products, not powers: a float power overflows with an OverflowError, a product to inf
    e0 = 0.5 * (params.m1 * u1 * u1 + params.m2 * u2 * u2 + params.k1 * x1 * x1 + params.k2 * d * d
                + (params.k0 * pen * pen if pen > 0.0 else 0.0))
    w = math.sqrt(2.0 * e0 / params.m2)
    if not (v < w < 2.0**1000):  # a non-finite launch is the core's to refuse
        return v
    return 2.0 ** math.ceil(math.log2(w))


def _mode_jacobians(params: Params, friction: str, epsilon: float | None,
                    w: float) -> list[tuple[str, bool, Any]]:
    """The Jacobians of every mode the scene can enter, as (name, touching, J): the free modes at the bit's states
    of ``_bit_states``, and with impact the touching modes at the same bit states, at the two extremes of a blow
    at the striker speed ``w`` [m/s] (``blow_speed``): its first touch (``x2 = gap``, ``x2' = w``: eq 6's force
    ``c0 w``) and its deepest point (``x2' = 0`` at the penetration ``w sqrt(m2 / k0)`` of an undamped contact:
    the force ``w sqrt(k0 m2)``). In the normal-force reading of eq 4 that force multiplies the friction's slope
    in the bit's row, which is how a contact makes a scene stiff that is not stiff in free flight."""
    core, eps = params.to_core(), 0.0 if epsilon is None else epsilon
    law = FRICTIONS[friction]
    contacts = [("", 0.0, 0.0, False)]
    if params.impact and params.k0 > 0.0:
        deepest = params.gap + w * math.sqrt(params.m2 / params.k0)
        contacts += [(f", touching at the first touch of a blow at {w:.3g} m/s", params.gap, w, True),
                     (f", touching at the deepest point of a blow at {w:.3g} m/s", deepest, 0.0, True)]
    return [(bit_name + contact_name, touching, _core.jacobian(core, [0.0, x2, u1, u2], bit, touching, law, eps))
            for bit_name, u1, bit in _bit_states(params, friction) for contact_name, x2, u2, touching in contacts]


def _blow_rate(params: Params) -> float:
    """The fastest rate of the contact itself [1/s], ``|lambda|`` of the striker on the springs ``k2 + k0`` and
    the dashpots ``c2 + c0``: a blow lasts about as long as its slowest oscillation (an underdamped contact,
    ``pi / omega``) or a few of its fast time constants (an overdamped one lets go that soon), so an explicit pair
    needs steps of about ``1 / rate`` through a blow anyway."""
    p = params
    block = np.array([[0.0, 1.0], [-(p.k0 + p.k2) / p.m2, -(p.c0 + p.c2) / p.m2]])
    return float(np.abs(np.linalg.eigvals(block)).max())


def _stiffness_numbers(spectra: list[tuple[str, np.ndarray]], rtol: float,
                       omega_floor: float = 0.0) -> tuple[float, str, float, float]:
    """(stiffness, stiffest state, rho, omega) of a group of modes' spectra: the spectral radius ``rho`` over the
    group against the fastest followed motion ``omega`` (at least ``omega_floor``), see ``choose_method``."""
    rho, stiffest = 0.0, ""
    for name, lam in spectra:
        if lam.size and np.abs(lam).max() > rho:
            rho, stiffest = float(np.abs(lam).max()), name
    lam = np.concatenate([s for _, s in spectra])
    mag = np.abs(lam)
    oscillating = -lam.real <= RESOLVED_DAMPING * mag  # lightly damped, or growing
    slowest = float(mag[oscillating].min()) if oscillating.any() else float(mag.min()) if mag.size else 1.0
    followed = oscillating & (-lam.real <= slowest)
    omega = max(float(mag[followed].max()) if followed.any() else slowest, omega_floor)
    h_tol = TOLERANCE_STEP * rtol ** 0.2 / omega
    h_stab = DOPRI5_STABILITY_LIMIT / rho if rho > 0 else math.inf
    return h_tol / h_stab, stiffest, rho, omega


def choose_method(params: Params, friction: str = "switched", epsilon: float | None = None,
                  rtol: float = _CORE.rtol, y0: np.ndarray | None = None) -> tuple[str, str]:
    """The method ``method="auto"`` picks for a scene, and why (the reason carries the numbers).

    Stiffness is decided from the eigenvalues of the Jacobians (the core's analytic ones) of every mode the scene
    can enter, the touching modes included (``_mode_jacobians``): their spectral radius ``rho`` sets
    Dormand-Prince's stability step ``3.3 / rho`` (``DOPRI5_STABILITY_LIMIT``); the fastest motion the solution
    must follow, ``omega``, sets the step the tolerance implies, ``TOLERANCE_STEP rtol^(1/5) / omega`` (a
    fifth-order pair). The motion followed: the eigenvalues that oscillate (damping ratio at most
    ``RESOLVED_DAMPING``, or growing) and live at least about a radian of the slowest of them (a striker ringing at
    1e5 rad/s that its dashpot stills in 0.1 ms is a transient, not motion to follow). The free and the touching
    modes are weighed apart, each against its own motion: in contact that includes the blow itself, which lasts
    about as long as the contact's own fastest rate (``_blow_rate``), so the contact spring and dashpot alone never
    make a scene stiff (measured: k0 from 1e3 to 1e12 N/m with c0 up to 1000x critical, Dormand-Prince stays at
    0.6x BDF's steps); the friction they load does, in the normal-force reading, where a blow's force multiplies
    the slope of eq 1 (a 5-kg bit on the rising branch at 20 m/s hit with 1e8 N: rates of 1e9 1/s, which every
    explicit pair fails on, at x1'' = inf). The blow is one at ``blow_speed(params, y0)``. When the stability
    step is more than ``AUTO_STIFFNESS`` times shorter in either group the scene is stiff and BDF steps over what
    the explicit pair must creep through. Otherwise the explicit pair that is cheapest at this ``rtol`` on the
    paper's scenes (docs/performance.md, "Crossovers"): Verner 6(5) below ``HIGH_ORDER_RTOL`` (1e-5; so at the
    default 1e-8), Dormand-Prince at and above it.

    Parameters
    ----------
    params : Params
        The scene.
    friction : {"switched", "regularised", "sign"}
        Its formulation of eq 3.
    epsilon : float, optional
        The regularisation width [m/s] of ``friction="regularised"``.
    rtol : float
        The relative tolerance.
    y0 : ndarray, shape (4,), optional
        The launch ``(x1, x2, x1', x2')`` [m, m, m/s, m/s]: a launch holding more energy than a striker at the
        drive speed can throw harder blows (``blow_speed``); default the drive speed.

    Raises
    ------
    TypeError
        When ``params`` is not a ``vibrodrill.Params``.
    """
    _fields.require("params", params, Params)
    return _choose(params, friction, epsilon, rtol, blow_speed(params, y0))


def _choose(params: Params, friction: str, epsilon: float | None, rtol: float, w: float) -> tuple[str, str]:
    """``choose_method`` for a blow at the striker speed ``w`` [m/s]."""
    free: list[tuple[str, np.ndarray]] = []
    touching: list[tuple[str, np.ndarray]] = []
    for name, touches, jac in _mode_jacobians(params, friction, epsilon, w):
        lam = np.linalg.eigvals(np.asarray(jac, dtype=float).reshape(4, 4))
        (touching if touches else free).append((name, lam[np.abs(lam) > 0]))  # less the held bit's zero rates
    stiffness, stiffest, rho, omega = _stiffness_numbers(free, rtol)
    if touching:
        group = _stiffness_numbers(touching, rtol, omega_floor=max(omega, _blow_rate(params)))
        if group[0] > stiffness * (1.0 + 1e-9):  # ties keep the free numbers (the paper's scenes)
            stiffness, stiffest, rho, omega = group
    h_tol = TOLERANCE_STEP * rtol ** 0.2 / omega
    h_stab = DOPRI5_STABILITY_LIMIT / rho if rho > 0 else math.inf
    smoothing = f", regularised friction with epsilon = {epsilon:g} m/s" if friction == "regularised" else ""
    numbers = (f"Dormand-Prince's stability step {DOPRI5_STABILITY_LIMIT:g}/rho = {h_stab:.3g} s (spectral radius rho "
               f"= {rho:.3g} 1/s, {stiffest}{smoothing}) against the step {TOLERANCE_STEP:g} rtol^(1/5)/omega = "
               f"{h_tol:.3g} s that rtol = {rtol:g} implies for the motion at omega = {omega:.3g} rad/s: stiffness "
               f"{stiffness:.3g}")
    if stiffness > AUTO_STIFFNESS:
        return "bdf", f"stiff scene: {numbers} > {AUTO_STIFFNESS:g}"
    if rtol < HIGH_ORDER_RTOL:
        return "verner", (f"non-stiff scene, the explicit Verner 6(5) pair (the cheapest below rtol "
                          f"{HIGH_ORDER_RTOL:g}, rtol = {rtol:g}): {numbers} <= {AUTO_STIFFNESS:g}")
    return "dopri5", (f"non-stiff scene, the explicit Dormand-Prince pair (the cheapest at rtol >= "
                      f"{HIGH_ORDER_RTOL:g}, rtol = {rtol:g}): {numbers} <= {AUTO_STIFFNESS:g}")


@dataclass(frozen=True)
class SolverOptions:
    """How one run is integrated: method, tolerances, budgets and the formulation of eqs 3 and 6.

    Built from ``simulate``'s keyword arguments (``simulate(p, method="bdf", rtol=1e-10)``) or given whole
    (``simulate(p, options=SolverOptions(...))``). Values are converted strictly into the core's types when the
    object is made; the rules between them (and every range) are the core's, checked by :meth:`to_core`.

    Parameters
    ----------
    method : {"auto", "bdf", "adams", "dopri5", "verner", "fehlberg8"}
        ``"bdf"``, ``"adams"``: CVODE's linear multistep families (BDF with Newton and the analytic Jacobian,
        Adams-Moulton with fixed-point iteration). ``"dopri5"``: ARKODE's explicit Dormand-Prince 5(4)
        (Simulink's ode45, which the paper used); ``"verner"``: ARKODE's explicit Verner 6(5) pair;
        ``"fehlberg8"``: ARKODE's explicit Fehlberg 7(8) pair (13 stages, order 8: tight tolerances). All locate
        events by root finding on their dense output; the explicit pairs then take the state at the event from a
        real step of the method (``reintegrate_events``). ``"auto"`` (the default): the cheapest for the scene
        (:func:`choose_method`: BDF where the eigenvalues of the scene make it stiff at this ``rtol``, else
        Verner below ``rtol = 1e-5`` (the default 1e-8 included) and Dormand-Prince at and above it; Dormand-Prince
        whenever ``fixed_step`` is given or the friction is ``"sign"``), resolved by :meth:`resolve`. Pass a method
        by name to pin it (results then do not move when the crossovers of ``auto`` are re-measured).
    rtol, atol : float
        Relative tolerance, in [1e-15, 1e-3] (below 1e-15 is below double precision; above 1e-3 the error control
        no longer holds the answer: at 1e-2 the state was wrong by 87 % after 2 s), and absolute tolerance in state
        units [m, m/s], in [1e-30, 1e-3] (1e-3 m is the motion's own scale).
    max_step : float, optional
        Largest internal step [s] (> 0); ``None``: unbounded.
    max_steps : int, optional
        Budget of internal steps over the whole run (>= 1); exceeding it raises ``BudgetError``. ``None`` (the
        default): scaled with the run, ``STEPS_PER_SECOND`` (100 000) per simulated second of ``t_end``, at least
        ``STEP_FLOOR`` (1 000 000); the budget used is recorded in ``settings["max_steps"]``.
    max_events : int
        Budget of discrete events over the whole run (>= 1); exceeding it raises ``BudgetError``.
    max_samples : int
        Largest number of samples a run may record (``t_eval``, or the default grid), default ``MAX_SAMPLES``
        (2**25, about 2.5 GB of result arrays); more raise ``ValueError`` with the count and the memory they would
        take, before anything is allocated.
    detect_grazing : bool
        Also track each guard's extremum so that a crossing that starts and ends inside one step (a grazing
        contact, a very short stick) is found. On by default; off only to measure its cost.
    energy : bool
        Integrate the energy accounting (drive work and dissipations) alongside the state.
    variational : bool
        Integrate the variational equations with the saltation matrix at every event: ``events.phi`` and
        ``phi_end`` then hold the hybrid flow's state-transition matrix from ``t = 0`` (switched friction,
        located events only).
    lyapunov_interval : float, optional
        Model time [s] (> 0) between re-orthonormalisations of the state-transition matrix (Benettin's QR
        method), which then holds an orthonormal frame rather than Phi; the running Lyapunov exponents are
        recorded at each (``Result.lyapunov_times``, ``Result.lyapunov_trace``). Needs ``variational=True``.
        ``None`` (the default): off. :func:`vibrodrill.lyapunov_exponents` sets both.
    friction : {"switched", "regularised", "sign"}
        ``"switched"`` (default): exact stick / forward / backward slip modes of eq 3, switched at located
        events. ``"regularised"``: ``sgn(x')`` replaced by ``tanh(x'/epsilon)`` in one smooth field, no bit
        modes (the bit creeps at ``|x'| ~ epsilon`` instead of sticking); contact stays event-driven.
        ``"sign"``: plain ``sgn(x')`` with ``sgn(0) = 0`` and the contact of eq 6 evaluated pointwise, no modes
        and no event location; needs ``fixed_step`` and an explicit method.
    epsilon : float, optional
        Regularisation width [m/s] (> 0), required with ``friction="regularised"`` and only there.
    event_location : {"roots", "step_end"}
        ``"roots"`` (default): crossings located by root finding. ``"step_end"``: the paper's Simulink-style
        test (section 4.1), the guards' signs checked only at step ends (event times err by up to one step).
    fixed_step : float, optional
        A fixed step [s] (> 0) for ``"dopri5"``, ``"verner"`` or ``"fehlberg8"`` (no error control); ``None``:
        adaptive.
    reintegrate_events : bool
        Explicit pairs only: the state at a located event from a real step of the method from the step's start,
        with the event time refined on such steps (on by default: the pairs then keep their order through events,
        docs/performance.md); ``False`` restarts from ARKODE's dense output at the root, only to measure the
        difference. CVODE's methods keep their own interpolant either way.
    """

    method: MethodName = "auto"
    rtol: float = _CORE.rtol
    atol: float = _CORE.atol
    max_step: float | None = None
    max_steps: int | None = None
    max_events: int = _CORE.max_events
    max_samples: int = _CORE.max_samples
    detect_grazing: bool = _CORE.detect_grazing
    energy: bool = _CORE.energy
    variational: bool = _CORE.variational
    lyapunov_interval: float | None = None
    friction: FrictionName = "switched"
    epsilon: float | None = None
    event_location: EventLocationName = "roots"
    fixed_step: float | None = None
    reintegrate_events: bool = _CORE.reintegrate_events

    def __post_init__(self) -> None:
        _fields.convert_fields(self, FIELDS, _NAMES)

    def replace(self, **changes: Any) -> SolverOptions:
        """A copy with some fields changed; an unknown name is a ``TypeError`` that lists the valid ones."""
        unknown = sorted(set(changes) - set(NAMES))
        if unknown:
            raise TypeError(f"unknown solver option {unknown[0]!r}: the options are {list(NAMES)}")
        if all(type(v) in _PLAIN for v in changes.values()):
            # keyed on each value's type name and repr, so that True and 1, or 0.0 and -0.0, are different changes
            # (the names of the plain types differ; a type object itself is not Hashable to a type checker)
            return _replaced(self, tuple((k, type(v).__name__, repr(v), v) for k, v in changes.items()))
        return dataclasses.replace(self, **changes)

    def resolve(self, params: Params, y0: np.ndarray | None = None) -> tuple[SolverOptions, str | None]:
        """These options with a concrete method for the scene, and why it was picked (``None`` if it was given).

        ``"auto"`` becomes Dormand-Prince for a fixed step or sign friction (which need an explicit pair), else
        what :func:`choose_method` picks for ``params`` launched from ``y0`` (a converted 4-state; default the
        paper's launch).
        """
        _fields.require("params", params, Params)
        if self.method != "auto":
            return self, None
        return _resolve_auto(self, params, blow_speed(params, y0))

    def to_core(self) -> _core.Options:
        """The C++ options, validated by the core (``ValueError`` naming the option, its value and its range)."""
        if self.method == "auto":
            raise ValueError(f"method = 'auto' is out of range: to_core needs one of {sorted(METHODS)}; "
                             "resolve(params) picks one for a scene")
        o = _fields.fill(_core.Options(), self, FIELDS, _CORE_VALUES)
        o.validate()
        return o


#: The value types a cached ``SolverOptions.replace`` takes (anything else, a numpy scalar, is converted anew).
_PLAIN = (bool, int, float, str, type(None))


@functools.lru_cache(maxsize=1024)
def _replaced(options: SolverOptions, changes: tuple[tuple[str, str, str, Any], ...]) -> SolverOptions:
    """``dataclasses.replace`` for ``SolverOptions.replace``, cached: the strict conversion of all sixteen fields
    costs about as much as the core's set-up of a short run, and the Poincare map, continuation and sweeps ask for
    the same few changes at every call. A ``ValueError`` is not cached."""
    return dataclasses.replace(options, **{k: v for k, _, _, v in changes})


@functools.lru_cache(maxsize=1024)
def _resolve_auto(options: SolverOptions, params: Params, w: float) -> tuple[SolverOptions, str]:
    """``SolverOptions.resolve`` for ``method="auto"``: a pure function of two frozen, validated values, cached
    because the eigenvalues of :func:`choose_method` cost several times the core's own set-up, and a Poincare
    map, a continuation or a warm sweep asks again for the same scene thousands of times (the launch enters only
    through ``blow_speed``, one value for every launch at most as energetic as a striker at the drive speed). A
    ``ValueError`` is not cached (it is raised again on every call)."""
    options.replace(method="dopri5").to_core()  # the core's checks first: the choice reads rtol and epsilon
    if options.friction == "sign":
        method, reason = "dopri5", "plain sign friction needs an explicit fixed-step method"
    elif options.fixed_step is not None:
        method, reason = "dopri5", "a fixed step needs an explicit method"
    else:
        method, reason = _choose(params, options.friction, options.epsilon, options.rtol, w)
    return options.replace(method=method), reason


#: The option names, in order (``simulate``'s keyword shortcuts).
NAMES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(SolverOptions))
