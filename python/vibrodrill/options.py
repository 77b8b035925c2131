"""Solver options as one frozen object, from the keyword arguments of ``simulate`` to the core's ``Options``."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from . import _core, _fields
from .params import Params

MethodName = Literal["bdf", "adams", "dopri5", "verner", "auto"]
FrictionName = Literal["switched", "regularised", "sign"]
EventLocationName = Literal["roots", "step_end"]

#: The Python names of the core's enumerators. ``"auto"`` is not one: ``SolverOptions.resolve`` turns it into one.
METHODS: dict[str, _core.Method] = {
    "bdf": _core.Method.Bdf,
    "adams": _core.Method.Adams,
    "dopri5": _core.Method.DormandPrince,
    "verner": _core.Method.Verner,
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

#: The core's field table of ``Options`` (name, kind, unit, doc, range).
FIELDS: dict[str, _core.Field] = _fields.table(_core.Options)
#: Core fields that stay at the core's defaults: the Zeno guard and the kernel switch of the C++ benchmarks.
CORE_ONLY: tuple[str, ...] = ("zeno_events", "zeno_dt", "optimised_kernels")
_CORE_VALUES: dict[str, Mapping[str, Any]] = {
    "method": METHODS, "friction": FRICTIONS, "event_location": EVENT_LOCATIONS
}
_NAMES: dict[str, Mapping[str, Any]] = {**_CORE_VALUES, "method": {**METHODS, "auto": None}}
_CORE = _core.Options()  # the core's defaults, which SolverOptions takes rather than restating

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
    tolerances on the paper's scenes, with and without impact (Adams wins below about 1e-10), and its cost does
    not depend on the contact stiffness ``k0`` (a blow's half period must be resolved anyway). Only a stiff
    formulation calls for BDF: regularised friction narrower than ``AUTO_STIFF_EPSILON``, or an overdamped
    contact (``c0`` above ``AUTO_STIFF_CONTACT_DAMPING`` times critical, ``2 sqrt(k0 m2)``), whose fast real
    eigenvalue ``c0/m2`` an explicit pair cannot step over.
    """
    if friction == "regularised" and epsilon is not None and epsilon < AUTO_STIFF_EPSILON:
        return "bdf", f"regularised friction with epsilon = {epsilon:g} m/s < {AUTO_STIFF_EPSILON:g} is stiff"
    critical = 2.0 * math.sqrt(params.k0 * params.m2)
    if params.impact and params.c0 > AUTO_STIFF_CONTACT_DAMPING * critical:
        return "bdf", (f"contact damping c0 = {params.c0:g} N s/m > {AUTO_STIFF_CONTACT_DAMPING:g} x critical "
                       f"({critical:.3g}) is stiff")
    return "dopri5", ("non-stiff scene: the explicit Dormand-Prince pair, the cheapest at the default and looser "
                      "tolerances")


@dataclass(frozen=True)
class SolverOptions:
    """How one run is integrated: method, tolerances, budgets and the formulation of eqs 3 and 6.

    Built from ``simulate``'s keyword arguments (``simulate(p, method="bdf", rtol=1e-10)``) or given whole
    (``simulate(p, options=SolverOptions(...))``). Values are converted strictly into the core's types when the
    object is made; the rules between them (and every range) are the core's, checked by :meth:`to_core`.

    Parameters
    ----------
    method : {"auto", "bdf", "adams", "dopri5", "verner"}
        ``"bdf"``, ``"adams"``: CVODE's linear multistep families (BDF with Newton and the analytic Jacobian,
        Adams-Moulton with fixed-point iteration). ``"dopri5"``: ARKODE's explicit Dormand-Prince 5(4)
        (Simulink's ode45, which the paper used); ``"verner"``: ARKODE's explicit Verner 6(5) pair. All locate
        events by root finding on their dense output. ``"auto"`` (the default): the cheapest for the scene
        (:func:`choose_method`: Dormand-Prince unless the formulation is stiff; an explicit pair whenever
        ``fixed_step`` is given or the friction is ``"sign"``), resolved by :meth:`resolve`. Pass a method by
        name to pin it (``"bdf"`` was the default before 0.2; pin it for results comparable with earlier runs).
    rtol, atol : float
        Relative and absolute tolerances (> 0); ``atol`` in state units [m, m/s].
    max_step : float, optional
        Largest internal step [s] (> 0); ``None``: unbounded.
    max_steps, max_events : int
        Budgets over the whole run; exceeding one raises ``BudgetError``.
    detect_grazing : bool
        Also track each guard's extremum so that a crossing that starts and ends inside one step (a grazing
        contact, a very short stick) is found. On by default; off only to measure its cost.
    energy : bool
        Integrate the energy accounting (drive work and dissipations) alongside the state.
    variational : bool
        Integrate the variational equations with the saltation matrix at every event: ``events.phi`` and
        ``phi_end`` then hold the hybrid flow's state-transition matrix from ``t = 0`` (switched friction,
        located events only).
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
        A fixed step [s] (> 0) for ``"dopri5"`` or ``"verner"`` (no error control); ``None``: adaptive.
    """

    method: MethodName = "auto"
    rtol: float = _CORE.rtol
    atol: float = _CORE.atol
    max_step: float | None = None
    max_steps: int = _CORE.max_steps
    max_events: int = _CORE.max_events
    detect_grazing: bool = _CORE.detect_grazing
    energy: bool = _CORE.energy
    variational: bool = _CORE.variational
    friction: FrictionName = "switched"
    epsilon: float | None = None
    event_location: EventLocationName = "roots"
    fixed_step: float | None = None

    def __post_init__(self) -> None:
        _fields.convert_fields(self, FIELDS, _NAMES)

    def replace(self, **changes: Any) -> SolverOptions:
        """A copy with some fields changed; an unknown name is a ``TypeError`` that lists the valid ones."""
        unknown = sorted(set(changes) - set(NAMES))
        if unknown:
            raise TypeError(f"unknown solver option {unknown[0]!r}: the options are {list(NAMES)}")
        return dataclasses.replace(self, **changes)

    def resolve(self, params: Params) -> tuple[SolverOptions, str | None]:
        """These options with a concrete method for the scene, and why it was picked (``None`` if it was given).

        ``"auto"`` becomes Dormand-Prince for a fixed step or sign friction (which need an explicit pair), else
        what :func:`choose_method` picks for ``params``.
        """
        if self.method != "auto":
            return self, None
        if self.friction == "sign":
            method, reason = "dopri5", "plain sign friction needs an explicit fixed-step method"
        elif self.fixed_step is not None:
            method, reason = "dopri5", "a fixed step needs an explicit method"
        else:
            method, reason = choose_method(params, self.friction, self.epsilon)
        return self.replace(method=method), reason

    def to_core(self) -> _core.Options:
        """The C++ options, validated by the core (``ValueError`` naming the option, its value and its range)."""
        if self.method == "auto":
            raise ValueError(f"method = 'auto' is out of range: to_core needs one of {sorted(METHODS)}; "
                             "resolve(params) picks one for a scene")
        o = _fields.fill(_core.Options(), self, FIELDS, _CORE_VALUES)
        o.validate()
        return o


#: The option names, in order (``simulate``'s keyword shortcuts).
NAMES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(SolverOptions))
