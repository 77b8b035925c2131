"""Run one simulation: a thin layer over the C++ hybrid integrator."""

from __future__ import annotations

import dataclasses
import functools
import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

from .. import _core
from .._core import BudgetError, IntegrationError, Interrupted, SolverError, ZenoError
from .._support import checks as _fields
from .._support.display import html_repr, short_repr, text
from .._support.frozen import freeze
from .._support.parallel import Cancel, watched
from .options import (
    AUTO_STIFFNESS,
    BDF_NARROW_EPSILON,
    BDF_NARROW_RTOL,
    DOPRI5_STABILITY_LIMIT,
    MAX_SAMPLES,
    NAMES,
    SMOOTHING,
    STEP_FLOOR,
    STEPS_PER_SECOND,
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
    "AUTO_STIFFNESS",
    "BDF_NARROW_EPSILON",
    "BDF_NARROW_RTOL",
    "BIT_MODES",
    "DEFAULT_SAMPLE_INTERVAL",
    "DOPRI5_STABILITY_LIMIT",
    "ENERGY_COLUMNS",
    "EVENT_KINDS",
    "MAX_SAMPLES",
    "SLIP_BACKWARD",
    "SLIP_FORWARD",
    "SMOOTHING",
    "STEPS_PER_SECOND",
    "STEP_FLOOR",
    "STICK",
    "BudgetError",
    "Cancel",
    "EventLocationName",
    "Events",
    "FrictionName",
    "IntegrationError",
    "Interrupted",
    "MethodName",
    "Result",
    "SolverError",
    "SolverOptions",
    "SolverShortcuts",
    "ZenoError",
    "choose_method",
    "make_options",
    "simulate",
]

#: The names of the core's codes, indexed by code (its EnumTables of BitMode and EventKind).
BIT_MODES: tuple[str, ...] = tuple(_core.BIT_MODES)
EVENT_KINDS: tuple[str, ...] = tuple(_core.EVENT_KINDS)
#: Bit mode codes used in ``Result.mode`` and ``Events.mode``.
STICK, SLIP_FORWARD, SLIP_BACKWARD = (BIT_MODES.index(name) for name in ("stick", "slip_forward", "slip_backward"))
ENERGY_COLUMNS: tuple[str, ...] = tuple(_core.ENERGY_COLUMNS)

#: Default sampling interval of the trajectory ``simulate`` returns when ``t_eval`` is None [s] (a sweep's tail
#: has its own, coarser spacing: ``sweeps.TAIL_SAMPLE_INTERVAL``).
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

    __repr__ = short_repr
    _repr_html_ = html_repr

    def __post_init__(self) -> None:
        freeze(self)

    def __reduce__(self) -> tuple[Any, ...]:
        return _pickle_state(self)

    def __len__(self) -> int:
        return int(self.t.size)

    def of_kind(self, kind: str) -> np.ndarray:
        """Times [s] of the events of one kind."""
        _fields.to_choice("kind", kind, EVENT_KINDS)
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
        With ``energy=True``, the columns ``ENERGY_COLUMNS`` at each sample [J]: drive work; friction, damper
        and contact dissipation; the contact release (the contact-spring energy ``k0 (x2 - gap)^2 / 2`` still
        stored when a damped contact of eq 6 lets go at zero force above the gap, less what re-engaging above
        the gap stores again); external work of the literal eq-4 term; stored energy; and the balance residual
        ``stored - stored(0) - (drive - dissipations - release + external)``.
    energy_end : dict of float or None
        The same quantities at ``t_end``.
    y_end : ndarray, shape (4,)
        State at ``t_end``.
    settings : dict
        Every approximation of the run: method, rtol, atol, max_step, max_steps (the budget used),
        detect_grazing and reintegrate_events (as the core decided them), ...; ``sundials_build``, the SUNDIALS
        the core links ("debian-source <version> -O2", Debian's source package built by
        ``scripts/build_sundials.sh``, or "system <version>"); ``t_end`` where the run ended, ``t_requested``,
        ``stop_reason`` (``"reached_t_end"``, or the early stop's ``"interrupted"``, ``"budget"``, ``"zeno"``,
        ``"solver_failure"``), and ``stopped``: None, or why an early stop ended it (the ``result`` of
        ``Interrupted``, ``SolverError``, ``ZenoError``, ``BudgetError``).
    params : Params
        The parameters used.
    phi_end : ndarray, shape (4, 4), or None
        With ``variational=True``: the hybrid flow's state-transition matrix from ``t = 0`` to ``t_end`` (with
        ``lyapunov_interval``, the orthonormal frame at ``t_end``: the last QR step is taken there).
    lyapunov_times, lyapunov_trace : ndarray or None
        With ``lyapunov_interval``: the times of the QR steps [s], and the running Lyapunov exponents there
        (shape (n, 4), 1/s, in the order of the frame's columns; the fourth is ``-inf`` from the first
        slip -> stick switch on). See :func:`vibrodrill.lyapunov_exponents`.

    Every array is read-only: the samples are views on the core's own buffers (no copy), and a ``Result`` is
    frozen. It pickles and deep-copies (its arrays then travel as plain copies, read-only again on arrival), so
    it can come back from a process pool.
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
    lyapunov_times: np.ndarray | None = None
    lyapunov_trace: np.ndarray | None = None
    _core_solution: Any = field(repr=False, compare=False, default=None)

    def __post_init__(self) -> None:
        freeze(self)

    def __reduce__(self) -> tuple[Any, ...]:
        return _pickle_state(self)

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

    __repr__ = short_repr
    _repr_html_ = html_repr

    def _display_rows(self) -> list[tuple[str, Any]]:
        s = self.settings
        kinds, counts = np.unique(self.events.kind, return_counts=True)
        return [
            ("samples", text(f"{self.t.size} at t = {self.t[0]:g} to {self.t[-1]:g} s" if self.t.size else "none")),
            ("t_end", s.get("t_end")),
            ("complete", s.get("stopped") is None),
            *([("stopped", s["stopped"])] if s.get("stopped") is not None else []),
            ("method", s.get("method")),
            ("rtol", s.get("rtol")),
            ("events", text(f"{len(self.events)}" + (" (" + ", ".join(
                f"{k} {c}" for k, c in zip(kinds.tolist(), counts.tolist())) + ")" if len(self.events) else ""))),
            ("steps", self.stats.get("steps")),
            ("params", self.params),
        ]

    def to_pandas(self) -> Any:
        """The samples as a ``pandas.DataFrame`` indexed by ``t`` [s]: ``x1, x2, v1, v2, x_abs, bit_velocity,
        friction, contact_force, mode, contact`` (and ``energy_*`` with ``energy=True``); units in ``df.attrs``.

        Needs pandas (``pip install 'vibrodrill[pandas]'``).

        Examples
        --------
        >>> import vibrodrill as vd
        >>> df = vd.simulate(vd.Params(), t_end=1.0).to_pandas()
        >>> df.shape, df.index.name
        ((1001, 10), 't')
        """
        from .._support.export import result_to_pandas

        return result_to_pandas(self)

    def to_xarray(self) -> Any:
        """The run as an ``xarray.Dataset``: the samples over the dimension ``t`` [s] and the event log over
        ``event``, with units on each variable and the settings and parameters (as JSON) as attributes, ready
        for ``to_netcdf``.

        Needs xarray (``pip install 'vibrodrill[xarray]'``).

        Examples
        --------
        >>> import vibrodrill as vd
        >>> ds = vd.simulate(vd.Params(), t_end=1.0).to_xarray()
        >>> ds.sizes["t"], ds.attrs["method"]
        (1001, 'verner')
        """
        from .._support.export import result_to_xarray

        return result_to_xarray(self)


def _pickle_state(obj: Any) -> tuple[Any, ...]:
    """Pickle a frozen result through its constructor, so that its arrays (plain copies in the pickle) come back
    read-only; the core's buffer owner stays behind (the copies no longer need it)."""
    return (type(obj), tuple(None if f.name == "_core_solution" else getattr(obj, f.name)
                             for f in dataclasses.fields(obj)))


class SolverShortcuts(TypedDict, total=False):
    """The keyword shortcuts of :func:`simulate`: the fields of :class:`SolverOptions`, for type checkers.

    ``tests/python/core/test_fields.py`` checks that the two list the same names with the same types.
    """

    method: MethodName
    rtol: float
    atol: float
    max_step: float | None
    max_steps: int | None
    max_events: int
    max_samples: int
    detect_grazing: bool
    energy: bool
    variational: bool
    lyapunov_interval: float | None
    friction: FrictionName
    epsilon: float | None
    event_location: EventLocationName
    fixed_step: float | None
    reintegrate_events: bool


#: ``SolverOptions()``, made once: it is frozen, and converting its fields costs more than the core's set-up.
_DEFAULT_OPTIONS = SolverOptions()


def make_options(**options: Any) -> _core.Options:
    """The core's options for a concrete method: ``SolverOptions(**options).to_core()`` (validated by the core)."""
    return SolverOptions(**options).to_core()


def simulate(
    params: Params | None = None,
    t_end: float = 60.0,
    y0: Sequence[float] | np.ndarray | None = None,
    t_eval: Sequence[float] | np.ndarray | None = None,
    options: SolverOptions | None = None,
    cancel: Cancel | None = None,
    **shortcuts: Unpack[SolverShortcuts],
) -> Result:
    """Simulate the drill (eqs 2, 3, 4, 6) from ``t = 0`` to ``t_end``.

    Parameters
    ----------
    params : Params, optional
        Model parameters; default ``Params()`` (the paper's case).
    t_end : float
        End time [s]: finite, >= 1e-150 (below it the solvers' step arithmetic underflows) and short enough for
        double-precision time to resolve the bit's period near ``t_end`` (the message gives the bound, about
        1e9 s for the paper's case).
    y0 : array_like of 4 floats, optional
        Initial ``(x1, x2, x1', x2')`` relative to the drive [m, m, m/s, m/s], exactly shape (4,). Default
        zeros: the paper's launch, the bit sliding with the drive (absolute velocity ``v``) with unstretched
        springs.
    t_eval : array_like, optional
        Sample times [s]: one-dimensional, finite, strictly increasing inside ``[0, t_end]``, at most
        ``max_samples`` of them, taken from the solver's dense output (CVODE's or ARKODE's interpolant; no
        re-integration). ``None``: every ``DEFAULT_SAMPLE_INTERVAL`` (1 ms), their number checked against
        ``max_samples`` before the grid is made. An empty array: events only (no samples; the cheapest run).
    options : SolverOptions, optional
        How to integrate: method, tolerances, budgets, formulation (default ``SolverOptions()``: method
        ``"auto"``, rtol 1e-8, atol 1e-10, switched friction, located events).
    cancel : object with ``is_set()``, optional
        Polled about every 10 ms of wall time (a ``threading.Event``): once it is set the run stops with
        ``Interrupted``. This is how a worker thread's run is cancelled, since Python runs signal handlers only
        in the main thread; a run in the main thread also honours Ctrl-C (SIGINT) within about 10 ms. A run in a
        task of a package fan-out (a sweep's point, a boundary search's orbit, at any depth of nesting) also
        polls that fan-out's token (``_support.parallel.watched``), so stopping the fan-out stops it.
    **shortcuts
        Any field of :class:`SolverOptions` by name (``method="bdf"``, ``rtol=1e-10``, ``energy=True``,
        ``friction="regularised"``, ``epsilon=1e-4``...), applied over ``options``. With ``method="auto"`` the
        method picked and the reason, with its numbers, are recorded in ``settings["method"]`` and
        ``settings["method_choice"]``.

    Returns
    -------
    Result

    Raises
    ------
    ValueError
        For a parameter or argument out of range (the message names it, its value and the valid range).
    TypeError
        For ``params``, ``options`` or ``cancel`` of the wrong type, or a keyword that is not a field of
        :class:`SolverOptions` (the message lists them).
    SolverError, ZenoError, BudgetError
        On a solver failure, accumulating events, or an exhausted budget (with ``t``, ``mode`` and ``result``,
        the run up to the last settled time: samples and events so far, stats, ``settings["t_end"]`` where it
        stopped and ``settings["stopped"]`` why).
    Interrupted
        A ``KeyboardInterrupt``: Ctrl-C during the run, or ``cancel`` set; with ``t``, ``mode`` and ``result``
        as above.

    Warns
    -----
    RuntimeWarning
        When BDF (chosen or picked by ``"auto"``) runs regularised friction with ``epsilon < 1e-6`` m/s at
        ``rtol > 1e-10``: measured wrong there (docs/performance.md, section 6).

    Examples
    --------
    >>> import vibrodrill as vd
    >>> r = vd.simulate(vd.Params(), t_end=1.0)          # the paper's case, 1 s from rest (milliseconds)
    >>> r.t.size, r.settings["method"], r.settings["stopped"] is None
    (1001, 'verner', True)
    """
    p, given = _checked_call(params, options, cancel, shortcuts)
    y = _state(y0)
    opts, choice = given.resolve(p, y)
    _warn_if_bdf_is_measured_wrong(opts)
    core_options = _core_options(opts)
    t_end_f = _fields.to_real("t_end", t_end, "must be finite and > 0")  # its range is the core's
    times = _sample_times(t_eval, t_end_f, core_options)
    wrap = _Wrapper(p, opts.method, opts.friction, opts.event_location, choice)
    try:
        sol = _core.simulate(p._core_view(), core_options, t_end_f, y, times, watched(cancel))
    except (IntegrationError, Interrupted) as e:
        wrap.attach(e)
        raise
    return wrap(sol)


def _checked_call(params: Params | None, options: SolverOptions | None, cancel: Cancel | None,
                  shortcuts: Mapping[str, object]) -> tuple[Params, SolverOptions]:
    """``simulate``'s scene and options, their types checked (``TypeError`` naming the argument), the keyword
    shortcuts applied over ``options``."""
    p = Params() if params is None else params
    _fields.require("params", p, Params)
    if options is not None:
        _fields.require("options", options, SolverOptions)
    if cancel is not None and not callable(getattr(cancel, "is_set", None)):
        raise TypeError(f"cancel = {_fields.value_text(cancel)} has type {type(cancel).__name__}: must have an "
                        "is_set() method (a threading.Event)")
    unknown = sorted(set(shortcuts) - set(NAMES))
    if unknown:
        raise TypeError(f"simulate() got an unexpected keyword argument {unknown[0]!r}: the solver options are "
                        f"{list(NAMES)}")
    given = options if options is not None else _DEFAULT_OPTIONS
    return p, (given.replace(**shortcuts) if shortcuts else given)


@functools.lru_cache(maxsize=256)
def _core_options(o: SolverOptions) -> _core.Options:
    """``o.to_core()``, made once per options value (every field of a ``SolverOptions`` is converted strictly, so
    equal options make the same struct); only read by a run, never handed out. A ``ValueError`` is not cached."""
    return o.to_core()


def _state(y0: Sequence[float] | np.ndarray | None) -> np.ndarray:
    """``y0`` as the core's 4-state, exactly shape (4,) (a (4, 1) array is refused, not flattened); its values
    are the core's to check."""
    return np.zeros(4) if y0 is None else _fields.to_state("y0", y0)


def _sample_times(t_eval: Sequence[float] | np.ndarray | None, t_end: float, o: _core.Options) -> np.ndarray:
    """The sample times: ``t_eval`` strictly as a one-dimensional float array (the core checks its values and
    its count), or every ``DEFAULT_SAMPLE_INTERVAL``, their count checked against ``max_samples`` first."""
    if t_eval is not None:
        return _fields.to_reals("t_eval", t_eval, "must be a one-dimensional sequence of real sample times [s]")
    if not (math.isfinite(t_end) and t_end > 0):
        return np.empty(0)  # no default grid over a bad span: the core refuses t_end itself
    n = math.floor(t_end / DEFAULT_SAMPLE_INTERVAL + 1e-9) + 1
    _core.check_sample_count(
        float(n), o, f"t_end = {t_end!r}",
        f"sampled every DEFAULT_SAMPLE_INTERVAL = {DEFAULT_SAMPLE_INTERVAL:g} s (t_eval = None, so t_end <= "
        f"{(o.max_samples - 1) * DEFAULT_SAMPLE_INTERVAL:g} s), it gives ")
    times = np.arange(n) * DEFAULT_SAMPLE_INTERVAL
    # k * 1e-3 can round one ulp past t_end (1900 * 1e-3 = 1.9000000000000001 > 1.9): the last sample is t_end.
    return np.minimum(times, t_end, out=times)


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


@dataclass(frozen=True)
class _Wrapper:
    """How a core Solution becomes a Result: the run's parameters, method and formulation, and why the method."""

    params: Params
    method: str
    friction: str = "switched"
    event_location: str = "roots"
    choice: str | None = None

    def __call__(self, sol: Any, stopped: str | None = None) -> Result:
        res = _wrap(sol, self.params, self.method, self.friction, self.event_location)
        res.settings["method_choice"] = self.choice  # None unless method="auto"
        res.settings["stopped"] = stopped
        return res

    def attach(self, e: IntegrationError | Interrupted) -> None:
        """Give an early stop its ``result``, the run up to the last settled time, in place of the core's
        ``solution`` (which cannot be pickled; the result's arrays view it, so nothing is copied)."""
        sol = getattr(e, "solution", None)
        e.result = None if sol is None else self(sol, stopped=f"{type(e).__name__}: {e}")
        if hasattr(e, "solution"):
            del e.solution


def _wrap(sol: Any, p: Params, method: str, friction: str = "switched", event_location: str = "roots") -> Result:
    kinds = np.asarray(EVENT_KINDS, dtype="<U11")
    o_var = bool(sol.options.variational)
    # int8 codes 0/1 read as bool without a copy
    events = Events(
        t=sol.event_t,
        kind=kinds[sol.event_kind] if len(sol.event_kind) else np.empty(0, dtype="<U11"),
        state=sol.event_state,
        mode=sol.event_bit_mode,
        contact=sol.event_contact.view(np.bool_),
        recovered=sol.event_recovered.view(np.bool_),
        phi=sol.event_phi.reshape(-1, 4, 4) if o_var else None,
    )
    o = sol.options
    settings = {
        "method": method,
        "rtol": o.rtol,
        "atol": o.atol,
        "max_step": o.max_step if o.max_step > 0 else math.inf,
        "max_steps": o.max_steps,  # the budget the run used (scaled with t_end unless given)
        "max_events": o.max_events,
        "max_samples": o.max_samples,
        "detect_grazing": sol.detect_grazing,  # the core's decision: located guards only
        "energy": o.energy,
        "variational": o.variational,
        "lyapunov_interval": o.lyapunov_interval if o.lyapunov_interval > 0 else None,
        "contact_guards": p.impact and friction != "sign",
        "added_friction": p.added_friction,
        "friction": friction,
        "smoothing": SMOOTHING[friction],
        "epsilon": o.epsilon if friction == "regularised" else None,
        "event_location": event_location if friction != "sign" else None,
        "fixed_step": o.fixed_step if o.fixed_step > 0 else None,
        "reintegrate_events": sol.reintegrate_events,  # the core's decision: explicit pairs only
        "sundials_build": _core.SUNDIALS_BUILD,  # "debian-source <version> -O2" or "system <version>"
        "t_end": sol.t_end,  # where the run ended: t_requested, or where an early stop settled last
        "t_requested": sol.t_requested,
        "stop_reason": sol.stop_reason,
        "stopped": None,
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
        contact=sol.contact.view(np.bool_),
        events=events,
        stats=dict(sol.stats),
        energy=energy,
        energy_end=energy_end,
        y_end=np.asarray(sol.y_end),
        settings=settings,
        params=p,
        phi_end=np.asarray(sol.phi_end).reshape(4, 4) if o_var else None,
        lyapunov_times=sol.lyapunov_times if o.lyapunov_interval > 0 else None,
        lyapunov_trace=sol.lyapunov_trace if o.lyapunov_interval > 0 else None,
        _core_solution=sol,
    )
