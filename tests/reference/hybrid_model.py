"""The hybrid stick-slip / vibro-impact model of eqs. (1)-(6), written once for every Python reference driver.

Plain numpy re-implementation of "self-excited percussive-rotary drilling" (bit m1 on spring k1 dragged at
speed v, striker m2 coupled through k2/c2, Kelvin-Voigt contact k0/c0 behind a gap), independent of the C++
simulator it cross-checks. This module holds the discrete part of the model (bit modes, contact flag), the
smooth vector field of each piece, the guards that end a piece and the resets applied at them, and the driver
loop that strings the pieces together. It integrates nothing itself: a driver hands it a ``SegmentIntegrator``
that solves one smooth piece up to its first guard crossing (``scipy_model.py``: ``solve_ivp``;
``cvode_model.py``: SUNDIALS CVODE from Python), so both Python baselines run the same hybrid logic.

State ``y = (x1, x2, v1, v2)`` is relative to the drive; the absolute bit velocity is ``u = v1 + v``.
SI units throughout.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Callable, NamedTuple

import numpy as np

STICK, FWD, BWD = "stick", "slip_forward", "slip_backward"
_FLOAT_NAMES = ("m1", "m2", "k1", "k2", "c2", "v", "mu", "g", "v_cr", "gap", "k0", "c0")


class Params:
    """Parameters resolved from a dict or an attribute object (all required): masses [kg], stiffnesses [N/m],
    dampings [N s/m], drive speed v and v_cr [m/s], mu [-], g [m/s^2], gap [m], impact, added_friction."""

    def __init__(self, params: Any):
        if isinstance(params, Params):
            self.__dict__.update(params.__dict__)
            return
        get = (params.__getitem__ if isinstance(params, Mapping)
               else lambda name: getattr(params, name))
        for name in _FLOAT_NAMES:
            setattr(self, name, float(get(name)))
        self.impact = bool(get("impact"))
        self.added_friction = str(get("added_friction"))
        if self.added_friction not in ("normal_force", "literal"):
            raise ValueError(f"added_friction = {self.added_friction!r} is out of range: must be 'normal_force' "
                             f"or 'literal'")


# ---------------------------------------------------------------------------------------------------------------
# Forces (eqs 1-4, 6)


def shape(s, v_cr):
    """Falling-rising friction characteristic of eq. (1) for s >= 0."""
    r = s / v_cr
    return 1.0 - r + r ** 3 / 3.0


def contact_formula(p, y):
    """k0*(x2 - gap) + c0*v2, the candidate contact force of eq. (6) [N]."""
    return p.k0 * (y[1] - p.gap) + p.c0 * y[3]


def contact_force(p, y, contact):
    """Contact force I [N]: the formula while in contact (and impact on), else 0."""
    return contact_formula(p, y) if (p.impact and contact) else 0.0


def applied_force(p, y, contact):
    """A = -k1*x1 - k2*(x1 - x2)  (+ mu*I in the 'literal' reading, eq. 2/4) [N]."""
    a = -p.k1 * y[0] - p.k2 * (y[0] - y[1])
    if p.added_friction == "literal":
        a += p.mu * contact_force(p, y, contact)
    return a


def static_threshold(p, y, contact):
    """Fs = mu*N [N] with N = m1*g + I ('normal_force') or N = m1*g ('literal')."""
    n = p.m1 * p.g
    if p.added_friction == "normal_force":
        n += contact_force(p, y, contact)
    return p.mu * n


def _friction(p, y, mode, contact):
    fs = static_threshold(p, y, contact)
    u = y[2] + p.v
    if mode == FWD:
        return fs * shape(u, p.v_cr)
    if mode == BWD:
        return -fs * shape(-u, p.v_cr)
    return applied_force(p, y, contact)


def friction_force(params, y, mode, contact):
    """Friction F [N] on the bit such that m1*v1' = A - F in the given mode (eq. 3).

    slip_forward: Fs*shape(u); slip_backward: -Fs*shape(-u); stick: F = A
    (the reaction that holds the bit; |A| <= Fs while the stick is valid).
    """
    return _friction(Params(params), y, mode, contact)


def vector_field(t, y, p, mode, contact):
    """Vector field of one smooth piece (fixed bit mode and contact flag), eqs. (2)-(6)."""
    a = applied_force(p, y, contact)
    if mode == STICK:
        dx1, a1 = -p.v, 0.0          # v1 stays exactly -v
    else:
        dx1 = y[2]
        a1 = (a - _friction(p, y, mode, contact)) / p.m1
    a2 = (-p.c2 * y[3] - p.k2 * (y[1] - y[0]) - contact_force(p, y, contact)) / p.m2
    return np.array([dx1, y[3], a1, a2])


# ---------------------------------------------------------------------------------------------------------------
# Modes, guards and resets


def mode_at_rest(p, y, contact):
    """Bit mode for u == 0: stick if |A| <= Fs, else slip in the sign of A."""
    a, fs = applied_force(p, y, contact), static_threshold(p, y, contact)
    if abs(a) <= fs:
        return STICK
    return FWD if a > 0 else BWD


@dataclass(frozen=True)
class Guard:
    """One guard of the current piece: the piece ends where ``fn`` crosses zero in ``direction`` (+1 rising,
    -1 falling). With ``t_arm`` set, the guard is held on its non-firing side (constant -+1) for t < t_arm, so
    that a zero at the start of the piece (the crossing that just fired) cannot fire again."""

    tag: str  # "u" (slip ends), "A+" / "A-" (stick breaks), "on" / "off" (contact)
    fn: Callable[[float, np.ndarray], float]
    direction: int
    t_arm: float | None = None

    def function(self) -> Callable[[float, np.ndarray], float]:
        """The guard as a function of (t, y), disarmed before ``t_arm``."""
        if self.t_arm is None:
            return self.fn
        fn, t_arm, idle = self.fn, self.t_arm, (1.0 if self.direction < 0 else -1.0)

        def f(t, y):
            return fn(t, y) if t >= t_arm else idle
        return f


def guards(p, mode, contact, t_arm_u=None, t_arm_c=None):
    """The guards of the current discrete state (bit mode, contact flag)."""
    gs = []
    if mode == FWD:          # u falls to 0
        gs.append(Guard("u", lambda t, y: y[2] + p.v, -1, t_arm_u))
    elif mode == BWD:        # u rises to 0
        gs.append(Guard("u", lambda t, y: y[2] + p.v, +1, t_arm_u))
    else:                    # stick: A reaches +Fs (rising) or -Fs (falling)
        gs.append(Guard("A+", lambda t, y: applied_force(p, y, contact) - static_threshold(p, y, contact), +1))
        gs.append(Guard("A-", lambda t, y: applied_force(p, y, contact) + static_threshold(p, y, contact), -1))
    if p.impact:
        if contact:          # formula falls to 0 (force never tensile)
            gs.append(Guard("off", lambda t, y: contact_formula(p, y) / p.k0, -1, t_arm_c))
        else:                # x2 - gap > 0 and formula > 0  <=>  h > 0  (h continuous)
            gs.append(Guard("on", lambda t, y: (y[1] - p.gap) + min(0.0, p.c0 * y[3] / p.k0), +1, t_arm_c))
    return gs


def initial_state(p, y):
    """(mode, contact, guard_u) at the start: the bit mode from the sign of u (at rest: from the forces), the
    contact from eq. (6); guard_u disarms the u guard when the bit starts to slip from rest."""
    contact = bool(p.impact and y[1] >= p.gap and contact_formula(p, y) > 0)
    u0 = y[2] + p.v
    if u0 > 0:
        return FWD, contact, False
    if u0 < 0:
        return BWD, contact, False
    mode = mode_at_rest(p, y, contact)
    return mode, contact, mode != STICK


def reset(p, tag, t, y, mode, contact, events):
    """Apply the reset of guard ``tag`` at time t to the state y (in place) and the discrete state; append the
    recorded events (t, kind, post-event y) to ``events``. Returns (mode, contact, guard_u, guard_c): which
    guard families are disarmed for a moment after the switch."""
    guard_u = guard_c = False
    if tag == "u":                             # slip ended: u reached 0
        y[2] = -p.v
        new = mode_at_rest(p, y, contact)
        if new == STICK:
            events.append((t, "stick", y.copy()))
        elif new != mode:
            events.append((t, "reversal", y.copy()))
        # else: grazing re-entry into the same slip (A pushes on): unrecorded
        mode, guard_u = new, new != STICK
    elif tag in ("A+", "A-"):                  # stick broken
        mode, guard_u = (FWD if tag == "A+" else BWD), True
        events.append((t, "slip", y.copy()))
    else:                                      # contact on / off
        contact, guard_c = (tag == "on"), True
        events.append((t, "contact_on" if contact else "contact_off", y.copy()))
        if mode == STICK:
            new = mode_at_rest(p, y, contact)
            if new != STICK:
                mode, guard_u = new, True
                events.append((t, "slip", y.copy()))
    return mode, contact, guard_u, guard_c


# ---------------------------------------------------------------------------------------------------------------
# The driver loop


class Segment(NamedTuple):
    """What a SegmentIntegrator returns for one smooth piece started at t0.

    ``t_stop`` [s]: the first guard crossing, or t_end; ``y_stop``: the state there (before any reset);
    ``fired``: index of the guard that crossed at t_stop, None if none did; ``sample``: the states at given
    times inside [t0, t_stop], shape (n, 4) (only called with a prefix of the ``t_out`` it was given).
    """

    t_stop: float
    y_stop: np.ndarray
    fired: int | None
    sample: Callable[[np.ndarray], np.ndarray]


#: (fun(t, y) -> dy/dt, t0, t_end, y0, guards, t_out) -> Segment; t_out are the remaining sample times (>= t0).
SegmentIntegrator = Callable[[Callable[[float, np.ndarray], np.ndarray], float, float, np.ndarray, list,
                              np.ndarray], Segment]


def simulate_hybrid(params: Any, t_end: float, integrate_segment: SegmentIntegrator,
                    y0: Sequence[float] | None = None, t_eval: Sequence[float] | np.ndarray | None = None,
                    max_events: int = 100000, guard: float = 1e-7) -> dict[str, Any]:
    """Simulate the hybrid model (eqs. 1-6) on [0, t_end], one smooth piece at a time.

    Parameters
    ----------
    params : dict or object
        m1, m2 [kg], k1, k2, k0 [N/m], c2, c0 [N s/m], v, v_cr [m/s], mu [-], g [m/s^2], gap [m], impact,
        added_friction.
    t_end : float
        End time [s].
    integrate_segment : SegmentIntegrator
        Solves one smooth piece up to its first guard crossing.
    y0 : 4 floats, optional
        (x1, x2, v1, v2) relative to the drive [m, m, m/s, m/s]; default zeros.
    t_eval : array_like, optional
        Sorted sample times in [0, t_end] [s]; default 1001 uniform points.
    max_events : int
        Budget of handled events.
    guard : float
        After a transition the event family that just fired (u = 0 after a slip start, contact after a contact
        event) is disarmed for this long [s].

    Returns
    -------
    dict
        "t", "y" (len(t), 4), "mode" (list of str per sample), "contact" (bool array per sample), "events"
        (list of (t, kind, y) with kind in stick/slip/reversal/contact_on/contact_off; y is the post-event
        state), "y_end", "mode_end", "contact_end", "n_handled" (events incl. unrecorded grazing re-entries),
        "segments" (smooth pieces integrated). A sample at an event time gets the post-event state.

    Raises
    ------
    RuntimeError
        After ``max_events`` handled events (and whatever the segment integrator raises on a solver failure).
    """
    p = Params(params)
    t_end = float(t_end)
    y = np.zeros(4) if y0 is None else np.array(y0, dtype=float).reshape(4)
    t_eval = (np.linspace(0.0, t_end, 1001) if t_eval is None
              else np.asarray(t_eval, dtype=float).ravel())
    if t_eval.size and (np.any(np.diff(t_eval) < 0) or t_eval[0] < 0 or t_eval[-1] > t_end):
        raise ValueError("t_eval must be sorted and inside [0, t_end]")
    n = t_eval.size
    ys, modes, contacts = np.empty((n, 4)), [None] * n, np.zeros(n, dtype=bool)

    mode, contact, guard_u = initial_state(p, y)
    guard_c = False
    events, k, n_handled, n_segments, t = [], 0, 0, 0, 0.0

    while True:
        if mode == STICK:
            y[2] = -p.v
        gs = guards(p, mode, contact, t + guard if guard_u else None, t + guard if guard_c else None)
        if t < t_end:
            def fun(tt, yy, _m=mode, _c=contact):
                return vector_field(tt, yy, p, _m, _c)
            seg = integrate_segment(fun, t, t_end, y, gs, t_eval[k:])
            n_segments += 1
        else:
            seg = None
        t_stop = seg.t_stop if (seg is not None and seg.fired is not None) else t_end
        final = t_stop >= t_end
        k0_ = k                                   # sample [t, t_stop) (or [t, t_end])
        while k < n and (t_eval[k] < t_stop or (final and t_eval[k] <= t_end)):
            k += 1
        if k > k0_:
            ys[k0_:k] = np.tile(y, (k - k0_, 1)) if seg is None else seg.sample(t_eval[k0_:k])
            if mode == STICK:
                ys[k0_:k, 2] = -p.v
            modes[k0_:k] = [mode] * (k - k0_)
            contacts[k0_:k] = contact
        if final:
            if seg is not None:
                y = seg.y_stop.copy()
            if mode == STICK:
                y[2] = -p.v
            break

        t, y, tag = float(t_stop), seg.y_stop.copy(), gs[seg.fired].tag
        n_handled += 1
        if n_handled > max_events:
            raise RuntimeError(f"more than max_events={max_events} events (t={t})")
        mode, contact, guard_u, guard_c = reset(p, tag, t, y, mode, contact, events)

    return {"t": t_eval, "y": ys, "mode": modes, "contact": contacts, "events": events,
            "y_end": y, "mode_end": mode, "contact_end": contact, "n_handled": n_handled,
            "segments": n_segments}


PAPER_PARAMS = dict(m1=250.0, m2=100.0, k1=156250.0, k2=35156.0, c2=250.0, v=1.5,
                    mu=0.4, g=9.81, v_cr=3.0, gap=0.05, k0=9e6, c0=0.1,
                    impact=True, added_friction="normal_force")
