"""Run one simulation: a thin layer over the C++ hybrid integrator."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

from . import _core
from ._fields import to_real
from .options import (
    AUTO_STIFF_CONTACT_DAMPING,
    AUTO_STIFF_EPSILON,
    BDF_NARROW_EPSILON,
    BDF_NARROW_RTOL,
    NAMES,
    SMOOTHING,
    EventLocationName,
    FrictionName,
    MethodName,
    SolverOptions,
    choose_method,
)
from .params import Params

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = [
    "AUTO_STIFF_CONTACT_DAMPING",
    "AUTO_STIFF_EPSILON",
    "BDF_NARROW_EPSILON",
    "BDF_NARROW_RTOL",
    "BIT_MODES",
    "DEFAULT_SAMPLE_INTERVAL",
    "ENERGY_COLUMNS",
    "EVENT_KINDS",
    "SLIP_BACKWARD",
    "SLIP_FORWARD",
    "SMOOTHING",
    "STICK",
    "EventLocationName",
    "Events",
    "FrictionName",
    "MethodName",
    "Result",
    "SolverOptions",
    "SolverShortcuts",
    "choose_method",
    "make_options",
    "simulate",
]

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


class SolverShortcuts(TypedDict, total=False):
    """The keyword shortcuts of :func:`simulate`: the fields of :class:`SolverOptions`, for type checkers.

    ``tests/python/test_boundary.py`` checks that the two list the same names with the same types.
    """

    method: MethodName
    rtol: float
    atol: float
    max_step: float | None
    max_steps: int
    max_events: int
    detect_grazing: bool
    energy: bool
    variational: bool
    friction: FrictionName
    epsilon: float | None
    event_location: EventLocationName
    fixed_step: float | None


def make_options(**options: Any) -> _core.Options:
    """The core's options for a concrete method: ``SolverOptions(**options).to_core()`` (validated by the core)."""
    return SolverOptions(**options).to_core()


def simulate(
    params: Params | None = None,
    t_end: float = 60.0,
    y0: Sequence[float] | np.ndarray | None = None,
    t_eval: Sequence[float] | np.ndarray | None = None,
    options: SolverOptions | None = None,
    **shortcuts: Unpack[SolverShortcuts],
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
        (CVODE's or ARKODE's interpolant; no re-integration). ``None``: every ``DEFAULT_SAMPLE_INTERVAL`` (1 ms).
        An empty array: events only (no samples; the cheapest run).
    options : SolverOptions, optional
        How to integrate: method, tolerances, budgets, formulation (default ``SolverOptions()``: method
        ``"auto"``, rtol 1e-8, atol 1e-10, switched friction, located events).
    **shortcuts
        Any field of :class:`SolverOptions` by name (``method="bdf"``, ``rtol=1e-10``, ``energy=True``,
        ``friction="regularised"``, ``epsilon=1e-4``...), applied over ``options``. With ``method="auto"`` the
        method picked and the reason are recorded in ``settings["method"]`` and ``settings["method_choice"]``.

    Returns
    -------
    Result

    Raises
    ------
    ValueError
        For a parameter or argument out of range (the message names it, its value and the valid range).
    TypeError
        For a keyword that is not a field of :class:`SolverOptions` (the message lists them).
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
    if options is not None and not isinstance(options, SolverOptions):
        raise ValueError(f"options = {options!r} is out of range: must be a vibrodrill.SolverOptions")
    unknown = sorted(set(shortcuts) - set(NAMES))
    if unknown:
        raise TypeError(f"simulate() got an unexpected keyword argument {unknown[0]!r}: the solver options are "
                        f"{list(NAMES)}")
    given = options if options is not None else SolverOptions()
    opts, choice = given.replace(**shortcuts).resolve(p)
    _warn_if_bdf_is_measured_wrong(opts)
    t_end_f = to_real("t_end", t_end)  # its range is the core's
    sol = _core.simulate(p.to_core(), opts.to_core(), t_end_f, _state(y0), _sample_times(t_eval, t_end_f))
    res = _wrap(sol, p, opts.method, opts.friction, opts.event_location)
    res.settings["method_choice"] = choice  # None unless method="auto"
    return res


def _state(y0: Sequence[float] | np.ndarray | None) -> list[float]:
    """``y0`` as the core's 4-state. Its values are the core's to check; the length is the one check kept here,
    because the binding's ``std::array<double, 4>`` refuses any other length with a ``TypeError`` that names
    nothing."""
    if y0 is None:
        return [0.0, 0.0, 0.0, 0.0]
    y = np.asarray(y0, dtype=float).reshape(-1)
    if y.shape != (4,):
        raise ValueError(f"y0 = {y0!r} is out of range: must be 4 finite numbers (x1, x2, x1', x2')")
    return y.tolist()


def _sample_times(t_eval: Sequence[float] | np.ndarray | None, t_end: float) -> list[float]:
    """The sample times: ``t_eval`` as floats (the core checks them), or every ``DEFAULT_SAMPLE_INTERVAL``."""
    if t_eval is not None:
        return np.asarray(t_eval, dtype=float).reshape(-1).tolist()
    if not (math.isfinite(t_end) and t_end > 0):
        return []  # no default grid over a bad span: the core refuses t_end itself
    n = math.floor(t_end / DEFAULT_SAMPLE_INTERVAL + 1e-9) + 1
    return (np.arange(n) * DEFAULT_SAMPLE_INTERVAL).tolist()


def _warn_if_bdf_is_measured_wrong(o: SolverOptions) -> None:
    eps = o.epsilon
    if (o.method == "bdf" and o.friction == "regularised" and eps is not None and 0 < eps < BDF_NARROW_EPSILON
            and o.rtol > BDF_NARROW_RTOL):
        warnings.warn(
            f"BDF with regularised friction epsilon = {eps:g} m/s < {BDF_NARROW_EPSILON:g} at rtol = {o.rtol:g}: "
            f"measured wrong by 1.6e-2 at epsilon 1e-7, rtol 1e-8 (docs/performance.md, section 6); use "
            f"rtol <= {BDF_NARROW_RTOL:g}",
            RuntimeWarning,
            stacklevel=3,
        )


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
