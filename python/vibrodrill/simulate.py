"""Run one simulation: a thin layer over the C++ hybrid integrator."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from . import _core
from .params import Params

MethodName = Literal["bdf", "adams", "dopri5", "verner", "auto"]
FrictionName = Literal["switched", "regularised", "sign"]
EventLocationName = Literal["roots", "step_end"]
_METHODS = {
    "bdf": _core.Method.Bdf,
    "adams": _core.Method.Adams,
    "dopri5": _core.Method.DormandPrince,
    "verner": _core.Method.Verner,
}
_EXPLICIT = ("dopri5", "verner")

#: Below this regularisation width [m/s] the tanh friction is stiff for an explicit pair (docs/performance.md,
#: section 6: Dormand-Prince's cost grows like 1/epsilon below 1e-5 m/s).
AUTO_STIFF_EPSILON = 1e-5
#: Below this regularisation width [m/s], BDF needs rtol <= ``BDF_NARROW_RTOL`` (docs/performance.md, section 6:
#: at epsilon = 1e-7 and rtol 1e-8 its answer is wrong by 1.6e-2 against 4e-7 at rtol 1e-10); a warning says so.
BDF_NARROW_EPSILON = 1e-6
BDF_NARROW_RTOL = 1e-10
#: Contact damping above this multiple of critical makes the contact's fast real eigenvalue stiff.
AUTO_STIFF_CONTACT_DAMPING = 10.0


def choose_method(params: Params, friction: str = "switched", epsilon: float | None = None) -> tuple[str, str]:
    """The method ``method="auto"`` picks for a scene, and why.

    Measured in ``docs/performance.md``: Dormand-Prince is the cheapest method at the default and looser
    tolerances on the paper's scenes, with and without impact (Adams wins below about 1e-10), and its cost does not depend on the contact stiffness ``k0``
    (a blow's half period must be resolved anyway). Only a stiff formulation calls for BDF: regularised friction
    narrower than ``AUTO_STIFF_EPSILON``, or an overdamped contact (``c0`` above ``AUTO_STIFF_CONTACT_DAMPING``
    times critical, ``2 sqrt(k0 m2)``), whose fast real eigenvalue ``c0/m2`` an explicit pair cannot step over.
    """
    if friction == "regularised" and epsilon is not None and epsilon < AUTO_STIFF_EPSILON:
        return "bdf", f"regularised friction with epsilon = {epsilon:g} m/s < {AUTO_STIFF_EPSILON:g} is stiff"
    critical = 2.0 * math.sqrt(params.k0 * params.m2)
    if params.impact and params.c0 > AUTO_STIFF_CONTACT_DAMPING * critical:
        return "bdf", (f"contact damping c0 = {params.c0:g} N s/m > {AUTO_STIFF_CONTACT_DAMPING:g} x critical "
                       f"({critical:.3g}) is stiff")
    return "dopri5", ("non-stiff scene: the explicit Dormand-Prince pair, the cheapest at the default and looser "
                      "tolerances")

_FRICTIONS = {
    "switched": _core.Friction.Switched,
    "regularised": _core.Friction.Regularised,
    "sign": _core.Friction.Sign,
}
_EVENT_LOCATIONS = {"roots": _core.EventLocation.Roots, "step_end": _core.EventLocation.StepEnd}
#: What replaces the exact switching of eq 3 in each friction formulation (recorded in ``Result.settings``).
SMOOTHING = {
    "switched": None,
    "regularised": "tanh(x'/epsilon)",
    "sign": "sign(x'), sign(0) = 0; contact of eq 6 evaluated pointwise",
}

#: Bit mode codes used in ``Result.mode`` and ``Events.mode``.
STICK, SLIP_FORWARD, SLIP_BACKWARD = 0, 1, 2
BIT_MODES: tuple[str, ...] = tuple(_core.BIT_MODES)
EVENT_KINDS: tuple[str, ...] = tuple(_core.EVENT_KINDS)
ENERGY_COLUMNS: tuple[str, ...] = tuple(_core.ENERGY_COLUMNS)

#: Default sampling interval when ``t_eval`` is None [s].
DEFAULT_SAMPLE_INTERVAL = 1e-3


@dataclass(frozen=True)
class Events:
    """Columnar event log.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Event times [s].
    kind : ndarray of str, shape (n,)
        ``"stick"``, ``"slip"``, ``"reversal"``, ``"contact_on"`` or ``"contact_off"``.
    state : ndarray, shape (n, 4)
        State ``(x1, x2, x1', x2')`` right after the reset [m, m, m/s, m/s].
    mode : ndarray of int8, shape (n,)
        Bit mode after the event (``STICK``, ``SLIP_FORWARD``, ``SLIP_BACKWARD``).
    contact : ndarray of bool, shape (n,)
        Whether striker and bit touch after the event.
    recovered : ndarray of bool, shape (n,)
        True where the crossing began and ended inside one solver step and was found through the
        guard's extremum (a grazing contact, a very short stick).
    """

    t: np.ndarray
    kind: np.ndarray
    state: np.ndarray
    mode: np.ndarray
    contact: np.ndarray
    recovered: np.ndarray
    phi: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.t.size)

    def of_kind(self, kind: str) -> np.ndarray:
        """Times [s] of the events of one kind."""
        if kind not in EVENT_KINDS:
            raise ValueError(f"kind = {kind!r} is out of range: must be one of {EVENT_KINDS}")
        return self.t[self.kind == kind]


@dataclass(frozen=True)
class Result:
    """One run: samples at ``t``, the event log, solver counters and the settings used.

    Attributes
    ----------
    t : ndarray
        Sample times [s].
    x1, x2 : ndarray
        Bit and striker displacement relative to the drive [m] (eq 2).
    v1, v2 : ndarray
        Their velocities relative to the drive [m/s].
    x_abs : ndarray
        Absolute bit displacement ``x1 + v t`` [m].
    bit_velocity : ndarray
        Absolute bit velocity ``x' = x1' + v`` [m/s] (exactly 0 in stick).
    friction : ndarray
        Friction force ``F_r`` [N] of eq 3, positive when it opposes forward sliding; in stick it
        balances the applied force.
    contact_force : ndarray
        Contact force of eq 6 [N], never negative.
    mode : ndarray of int8
        Bit mode at each sample: ``STICK`` (0), ``SLIP_FORWARD`` (1), ``SLIP_BACKWARD`` (2).
    contact : ndarray of bool
        Whether striker and bit touch at each sample.
    events : Events
        The event log.
    stats : dict
        Counters accumulated across re-initialisations (steps, rhs_evals, jac_evals, root_evals, events,
        ...) and the time spent in each mode [s].
    energy : dict of ndarray or None
        With ``energy=True``: drive work, friction, damper and contact dissipation, external work of the
        literal eq-4 term, stored energy and the balance residual at each sample [J].
    energy_end : dict of float or None
        The same quantities at ``t_end``.
    y_end : ndarray, shape (4,)
        State at ``t_end``.
    settings : dict
        Every approximation of the run: method, rtol, atol, max_step, detect_grazing, ...
    params : Params
        The parameters used.
    """

    t: np.ndarray
    y: np.ndarray
    x_abs: np.ndarray
    friction: np.ndarray
    contact_force: np.ndarray
    mode: np.ndarray
    contact: np.ndarray
    events: Events
    stats: dict[str, Any]
    energy: dict[str, np.ndarray] | None
    energy_end: dict[str, float] | None
    y_end: np.ndarray
    settings: dict[str, Any]
    params: Params
    phi_end: np.ndarray | None = None
    _core_solution: Any = field(repr=False, compare=False, default=None)

    @property
    def x1(self) -> np.ndarray:
        return self.y[:, 0]

    @property
    def x2(self) -> np.ndarray:
        return self.y[:, 1]

    @property
    def v1(self) -> np.ndarray:
        return self.y[:, 2]

    @property
    def v2(self) -> np.ndarray:
        return self.y[:, 3]

    @property
    def bit_velocity(self) -> np.ndarray:
        """Absolute bit velocity ``x1' + v`` [m/s]; exactly zero in stick."""
        u = self.y[:, 2] + self.params.v
        return np.where(self.mode == STICK, 0.0, u)


def _check_finite_real(name: str, value: Any, lo: float, lo_inclusive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ValueError(f"{name} = {value!r} is out of range: must be a real number")
    x = float(value)
    ok = math.isfinite(x) and (x >= lo if lo_inclusive else x > lo)
    if not ok:
        raise ValueError(f"{name} = {value!r} is out of range: must be finite and {'>=' if lo_inclusive else '>'} {lo}")
    return x


def make_options(
    method: MethodName = "bdf",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    *,
    max_step: float | None = None,
    max_steps: int | None = None,
    max_events: int | None = None,
    detect_grazing: bool = True,
    energy: bool = False,
    variational: bool = False,
    friction: FrictionName = "switched",
    epsilon: float | None = None,
    event_location: EventLocationName = "roots",
    fixed_step: float | None = None,
) -> _core.Options:
    """The C++ solver options, validated (``ValueError`` naming the bad argument)."""
    if method not in _METHODS:
        # "auto" is resolved by simulate (choose_method needs the parameters); the options need the method itself
        raise ValueError(f"method = {method!r} is out of range: make_options needs one of {sorted(_METHODS)} "
                         "(simulate also takes 'auto')")
    if friction not in _FRICTIONS:
        raise ValueError(f"friction = {friction!r} is out of range: must be one of {sorted(_FRICTIONS)}")
    if event_location not in _EVENT_LOCATIONS:
        raise ValueError(
            f"event_location = {event_location!r} is out of range: must be one of {sorted(_EVENT_LOCATIONS)}"
        )
    o = _core.Options()
    o.method = _METHODS[method]
    o.friction = _FRICTIONS[friction]
    o.event_location = _EVENT_LOCATIONS[event_location]
    if friction == "regularised":
        if epsilon is None:
            raise ValueError("epsilon = None is out of range: friction='regularised' needs a width epsilon > 0 [m/s]")
        o.epsilon = _check_finite_real("epsilon", epsilon, 0.0)
    elif epsilon is not None:
        raise ValueError(f"epsilon = {epsilon!r} is out of range: must be None unless friction='regularised'")
    if fixed_step is not None:
        o.fixed_step = _check_finite_real("fixed_step", fixed_step, 0.0)
        if method not in _EXPLICIT:
            raise ValueError(
                f"fixed_step = {fixed_step!r} is out of range: must be None with method={method!r} "
                f"(a fixed step needs an explicit method, one of {list(_EXPLICIT)})"
            )
    if friction == "sign":
        if fixed_step is None:
            raise ValueError(
                "fixed_step = None is out of range: friction='sign' has no event location and needs a fixed "
                f"step h > 0 [s] with method in {list(_EXPLICIT)}"
            )
        if event_location != "roots":
            raise ValueError(
                f"event_location = {event_location!r} is out of range: friction='sign' has no guards, so it "
                "must be 'roots' (the default)"
            )
    o.rtol = _check_finite_real("rtol", rtol, 0.0)
    o.atol = _check_finite_real("atol", atol, 0.0)
    if max_step is not None:
        o.max_step = _check_finite_real("max_step", max_step, 0.0)
    if max_steps is not None:
        o.max_steps = int(_check_finite_real("max_steps", max_steps, 1.0, lo_inclusive=True))
    if max_events is not None:
        o.max_events = int(_check_finite_real("max_events", max_events, 1.0, lo_inclusive=True))
    o.detect_grazing = bool(detect_grazing)
    o.energy = bool(energy)
    o.variational = bool(variational)
    o.validate()
    return o


def simulate(
    params: Params | None = None,
    t_end: float = 60.0,
    y0: Sequence[float] | np.ndarray | None = None,
    t_eval: Sequence[float] | np.ndarray | None = None,
    method: MethodName = "auto",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    *,
    max_step: float | None = None,
    max_steps: int | None = None,
    max_events: int | None = None,
    detect_grazing: bool = True,
    energy: bool = False,
    variational: bool = False,
    friction: FrictionName = "switched",
    epsilon: float | None = None,
    event_location: EventLocationName = "roots",
    fixed_step: float | None = None,
) -> Result:
    """Simulate the drill (eqs 2, 3, 4, 6) from ``t = 0`` to ``t_end``.

    Parameters
    ----------
    params : Params, optional
        Model parameters; default ``Params()`` (the paper's case).
    t_end : float
        End time [s] (> 0).
    y0 : array_like of 4 floats, optional
        Initial ``(x1, x2, x1', x2')`` relative to the drive [m, m, m/s, m/s]. Default zeros: the paper's
        launch, the bit sliding with the drive (absolute velocity ``v``) with unstretched springs.
    t_eval : array_like, optional
        Sample times [s], strictly increasing inside ``[0, t_end]``, taken from the solver's dense output
        (CVODE's or ARKODE's interpolant; no re-integration). ``None``: every ``DEFAULT_SAMPLE_INTERVAL`` (1 ms). An empty array: events only
        (no samples; the cheapest run).
    method : {"bdf", "adams", "dopri5", "verner", "auto"}
        ``"bdf"``, ``"adams"``: CVODE's linear multistep families (BDF with Newton and the analytic Jacobian,
        Adams-Moulton with fixed-point iteration). ``"dopri5"``: ARKODE's explicit Dormand-Prince 5(4)
        (Simulink's ode45, which the paper used); ``"verner"``: ARKODE's explicit Verner 6(5) pair. All
        locate events by root finding on their dense output. ``"auto"`` (the default): the cheapest for the
        scene (:func:`choose_method`: Dormand-Prince unless the formulation is stiff; an explicit pair whenever
        ``fixed_step`` is given); the choice and its reason are recorded in ``settings["method"]`` and
        ``settings["method_choice"]``. Pass a method by name to pin it (``"bdf"`` was the default before
        0.2; it is the one to pin for results comparable with earlier runs).
    rtol, atol : float
        Relative and absolute tolerances (> 0); ``atol`` in state units [m, m/s].
    max_step : float, optional
        Largest internal step [s] (default unbounded).
    max_steps, max_events : int, optional
        Budgets over the whole run; exceeding one raises ``BudgetError``.
    detect_grazing : bool
        Also track each guard's extremum so that a crossing that starts and ends inside one step (a
        grazing contact, a very short stick) is found. On by default; off only to measure its cost.
    energy : bool
        Integrate the energy accounting (drive work and dissipations) alongside the state.
    variational : bool
        Integrate the variational equations with the saltation matrix at every event: ``events.phi`` and
        ``phi_end`` then hold the hybrid flow's state-transition matrix from ``t = 0`` (switched friction,
        located events only). Used by :mod:`vibrodrill.limit_cycle` for Floquet multipliers.
    friction : {"switched", "regularised", "sign"}
        ``"switched"`` (default): exact stick / forward / backward slip modes, switched at located events.
        ``"regularised"``: ``sgn(x')`` replaced by ``tanh(x'/epsilon)`` in one smooth field, no bit modes
        (the bit creeps at ``|x'| ~ epsilon`` instead of sticking); contact stays event-driven.
        ``"sign"``: plain ``sgn(x')`` with ``sgn(0) = 0`` and the contact of eq 6 evaluated pointwise, no
        modes and no event location; needs ``fixed_step`` and an explicit method. Without bit modes
        ``Result.mode`` is the sign of ``x'`` (``STICK`` only where ``x' == 0`` exactly).
    epsilon : float, optional
        Regularisation width [m/s] (> 0), required with ``friction="regularised"`` and only there.
    event_location : {"roots", "step_end"}
        ``"roots"`` (default): crossings located by root finding. ``"step_end"``: the paper's Simulink-style
        test (section 4.1), the guards' signs checked only at step ends and the mode switched at the first
        step end past the crossing (event times err by up to one step; no grazing detection).
    fixed_step : float, optional
        A fixed step [s] (> 0) for ``"dopri5"`` or ``"verner"`` (no error control); default adaptive.

    Returns
    -------
    Result

    Raises
    ------
    ValueError
        For a parameter or argument out of range (the message names it, its value and the valid range).
    SolverError, ZenoError, BudgetError
        On a solver failure, accumulating events, or an exhausted budget (with ``t`` and ``mode``).

    Warns
    -----
    RuntimeWarning
        When BDF (chosen or picked by ``"auto"``) runs regularised friction with ``epsilon < 1e-6`` m/s at
        ``rtol > 1e-10``: measured wrong there (docs/performance.md, section 6).
    """
    p = Params() if params is None else params
    if not isinstance(p, Params):
        raise ValueError(f"params = {params!r} is out of range: must be a vibrodrill.Params")
    t_end_f = _check_finite_real("t_end", t_end, 0.0)
    if y0 is None:
        y0_arr = np.zeros(4)
    else:
        y0_arr = np.asarray(y0, dtype=float).reshape(-1)
        if y0_arr.shape != (4,) or not np.all(np.isfinite(y0_arr)):
            raise ValueError(f"y0 = {y0!r} is out of range: must be 4 finite numbers (x1, x2, x1', x2')")
    if t_eval is None:
        n = int(math.floor(t_end_f / DEFAULT_SAMPLE_INTERVAL + 1e-9)) + 1
        t_eval_arr = np.arange(n) * DEFAULT_SAMPLE_INTERVAL
    else:
        t_eval_arr = np.asarray(t_eval, dtype=float).reshape(-1)
        if t_eval_arr.size:
            if not np.all(np.isfinite(t_eval_arr)) or t_eval_arr[0] < 0 or t_eval_arr[-1] > t_end_f:
                raise ValueError(
                    f"t_eval spans [{t_eval_arr.min()}, {t_eval_arr.max()}] which is out of range: "
                    f"must lie inside [0, t_end = {t_end_f}]"
                )
            if np.any(np.diff(t_eval_arr) <= 0):
                k = int(np.argmax(np.diff(t_eval_arr) <= 0)) + 1
                raise ValueError(f"t_eval[{k}] = {t_eval_arr[k]} is out of range: t_eval must be strictly increasing")
    choice = None
    if method == "auto":
        if friction == "sign":
            method, choice = "dopri5", "plain sign friction needs an explicit fixed-step method"
        elif fixed_step is not None:
            method, choice = "dopri5", "a fixed step needs an explicit method"
        else:
            method, choice = choose_method(p, friction, epsilon)
    if (method == "bdf" and friction == "regularised" and epsilon is not None and 0 < epsilon < BDF_NARROW_EPSILON
            and rtol > BDF_NARROW_RTOL):
        warnings.warn(
            f"BDF with regularised friction epsilon = {epsilon:g} m/s < {BDF_NARROW_EPSILON:g} at rtol = {rtol:g}: "
            f"measured wrong by 1.6e-2 at epsilon 1e-7, rtol 1e-8 (docs/performance.md, section 6); use "
            f"rtol <= {BDF_NARROW_RTOL:g}",
            RuntimeWarning,
            stacklevel=2,
        )
    options = make_options(
        method,
        rtol,
        atol,
        max_step=max_step,
        max_steps=max_steps,
        max_events=max_events,
        detect_grazing=detect_grazing,
        energy=energy,
        variational=variational,
        friction=friction,
        epsilon=epsilon,
        event_location=event_location,
        fixed_step=fixed_step,
    )
    sol = _core.simulate(p.to_core(), options, t_end_f, y0_arr.tolist(), t_eval_arr.tolist())
    res = _wrap(sol, p, method, friction, event_location)
    res.settings["method_choice"] = choice  # None unless method="auto"
    return res


def _wrap(sol: Any, p: Params, method: str, friction: str = "switched", event_location: str = "roots") -> Result:
    kinds = np.asarray(EVENT_KINDS, dtype="<U11")
    o_var = bool(sol.options.variational)
    events = Events(
        t=sol.event_t,
        kind=kinds[sol.event_kind] if len(sol.event_kind) else np.empty(0, dtype="<U11"),
        state=sol.event_state,
        mode=sol.event_bit_mode,
        contact=sol.event_contact.astype(bool),
        recovered=sol.event_recovered.astype(bool),
        phi=sol.event_phi.reshape(-1, 4, 4) if o_var else None,
    )
    o = sol.options
    settings = {
        "method": method,
        "rtol": o.rtol,
        "atol": o.atol,
        "max_step": o.max_step if o.max_step > 0 else math.inf,
        "max_steps": o.max_steps,
        "max_events": o.max_events,
        # the extremum companions exist only where guards exist and roots are located
        "detect_grazing": bool(o.detect_grazing and event_location == "roots"
                               and (friction == "switched" or (friction == "regularised" and p.impact))),
        "energy": o.energy,
        "variational": o.variational,
        "contact_guards": p.impact and friction != "sign",
        "added_friction": p.added_friction,
        "friction": friction,
        "smoothing": SMOOTHING[friction],
        "epsilon": o.epsilon if friction == "regularised" else None,
        "event_location": event_location if friction != "sign" else None,
        "fixed_step": o.fixed_step if o.fixed_step > 0 else None,
        "t_end": sol.t_end,
    }
    energy = energy_end = None
    if o.energy:
        e = sol.energy
        energy = {name: e[:, i] for i, name in enumerate(ENERGY_COLUMNS)}
        energy_end = {name: float(v) for name, v in zip(ENERGY_COLUMNS, sol.energy_end)}
    return Result(
        t=sol.t,
        y=sol.y,
        x_abs=sol.x_abs,
        friction=sol.friction,
        contact_force=sol.contact_force,
        mode=sol.bit_mode,
        contact=sol.contact.astype(bool),
        events=events,
        stats=dict(sol.stats),
        energy=energy,
        energy_end=energy_end,
        y_end=np.asarray(sol.y_end),
        settings=settings,
        params=p,
        phi_end=np.asarray(sol.phi_end).reshape(4, 4) if o_var else None,
        _core_solution=sol,
    )
