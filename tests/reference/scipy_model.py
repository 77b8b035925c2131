"""Independent SciPy reference for the hybrid stick-slip / vibro-impact model.

Plain numpy + scipy re-implementation of eqs. (1)-(6) of "self-excited
percussive-rotary drilling" (bit m1 on spring k1 dragged at speed v, striker m2
coupled through k2/c2, Kelvin-Voigt contact k0/c0 behind a gap), used only to
cross-check the C++ simulator.  Each smooth piece is integrated by
``scipy.integrate.solve_ivp`` with terminal, directional event functions; the
discrete state (bit mode, contact flag) is updated between pieces.

State ``y = (x1, x2, v1, v2)`` is relative to the drive; the absolute bit
velocity is ``u = v1 + v``.  SI units throughout.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy.integrate import solve_ivp

STICK, FWD, BWD = "stick", "slip_forward", "slip_backward"
_FLOAT_NAMES = ("m1", "m2", "k1", "k2", "c2", "v", "mu", "g", "v_cr", "gap", "k0", "c0")


class _Params:
    """Parameters resolved from a dict or an attribute object (all required)."""

    def __init__(self, params):
        if isinstance(params, _Params):
            self.__dict__.update(params.__dict__)
            return
        get = (params.__getitem__ if isinstance(params, Mapping)
               else lambda name: getattr(params, name))
        for name in _FLOAT_NAMES:
            setattr(self, name, float(get(name)))
        self.impact = bool(get("impact"))
        self.added_friction = str(get("added_friction"))
        if self.added_friction not in ("normal_force", "literal"):
            raise ValueError("added_friction must be 'normal_force' or 'literal'")


def shape(s, v_cr):
    """Falling-rising friction characteristic of eq. (1) for s >= 0."""
    r = s / v_cr
    return 1.0 - r + r ** 3 / 3.0


def contact_formula(p, y):
    """k0*(x2 - gap) + c0*v2, the candidate contact force of eq. (6)."""
    return p.k0 * (y[1] - p.gap) + p.c0 * y[3]


def contact_force(p, y, contact):
    """Contact force I: the formula while in contact (and impact on), else 0."""
    return contact_formula(p, y) if (p.impact and contact) else 0.0


def applied_force(p, y, contact):
    """A = -k1*x1 - k2*(x1 - x2)  (+ mu*I in the 'literal' reading, eq. 2/4)."""
    a = -p.k1 * y[0] - p.k2 * (y[0] - y[1])
    if p.added_friction == "literal":
        a += p.mu * contact_force(p, y, contact)
    return a


def static_threshold(p, y, contact):
    """Fs = mu*N with N = m1*g + I ('normal_force') or N = m1*g ('literal')."""
    n = p.m1 * p.g
    if p.added_friction == "normal_force":
        n += contact_force(p, y, contact)
    return p.mu * n


def friction_force(params, y, mode, contact):
    """Friction F on the bit such that m1*v1' = A - F in the given mode.

    slip_forward: Fs*shape(u); slip_backward: -Fs*shape(-u); stick: F = A
    (the reaction that holds the bit; |A| <= Fs while the stick is valid).
    """
    p = _Params(params)
    fs = static_threshold(p, y, contact)
    u = y[2] + p.v
    if mode == FWD:
        return fs * shape(u, p.v_cr)
    if mode == BWD:
        return -fs * shape(-u, p.v_cr)
    return applied_force(p, y, contact)


def _rhs(t, y, p, mode, contact):
    """Vector field of one smooth piece (fixed bit mode and contact flag)."""
    a = applied_force(p, y, contact)
    if mode == STICK:
        dx1, a1 = -p.v, 0.0          # v1 stays exactly -v
    else:
        dx1 = y[2]
        a1 = (a - friction_force(p, y, mode, contact)) / p.m1
    a2 = (-p.c2 * y[3] - p.k2 * (y[1] - y[0]) - contact_force(p, y, contact)) / p.m2
    return np.array([dx1, y[3], a1, a2])


def _mode_at_rest(p, y, contact):
    """Bit mode for u == 0: stick if |A| <= Fs, else slip in the sign of A."""
    a, fs = applied_force(p, y, contact), static_threshold(p, y, contact)
    if abs(a) <= fs:
        return STICK
    return FWD if a > 0 else BWD


def _event(fn, direction, t_arm=None):
    """Terminal event; if t_arm is given it is held on its non-firing side
    (constant +-1) for t < t_arm so a zero at the segment start cannot re-fire."""
    if t_arm is None:
        f = fn
    else:
        idle = 1.0 if direction < 0 else -1.0

        def f(t, y):
            return fn(t, y) if t >= t_arm else idle
    f.terminal = True
    f.direction = direction
    return f


def _make_events(p, mode, contact, t_arm_u, t_arm_c):
    """(tags, event functions) for the current discrete state."""
    tags, evs = [], []
    if mode == FWD:          # u falls to 0
        tags.append("u")
        evs.append(_event(lambda t, y: y[2] + p.v, -1, t_arm_u))
    elif mode == BWD:        # u rises to 0
        tags.append("u")
        evs.append(_event(lambda t, y: y[2] + p.v, +1, t_arm_u))
    else:                    # stick: A reaches +Fs (rising) or -Fs (falling)
        tags.append("A+")
        evs.append(_event(lambda t, y: applied_force(p, y, contact)
                          - static_threshold(p, y, contact), +1))
        tags.append("A-")
        evs.append(_event(lambda t, y: applied_force(p, y, contact)
                          + static_threshold(p, y, contact), -1))
    if p.impact:
        if contact:          # formula falls to 0 (force never tensile)
            tags.append("off")
            evs.append(_event(lambda t, y: contact_formula(p, y) / p.k0, -1, t_arm_c))
        else:                # x2 - gap > 0 and formula > 0  <=>  h > 0  (h continuous)
            tags.append("on")
            evs.append(_event(lambda t, y: (y[1] - p.gap) + min(0.0, p.c0 * y[3] / p.k0),
                              +1, t_arm_c))
    return tags, evs


def simulate_scipy(params, t_end, y0=None, t_eval=None, method="LSODA", rtol=1e-10,
                   atol=1e-12, max_events=100000, guard=1e-7):
    """Simulate the hybrid model on [0, t_end].

    Parameters: ``params`` dict or object with m1, m2, k1, k2, c2, v, mu, g, v_cr,
    gap, k0, c0, impact, added_friction; ``y0`` = (x1, x2, v1, v2), default zeros;
    ``t_eval`` sorted sample times in [0, t_end] (default 1001 uniform points);
    ``guard`` [s]: after a transition the event family that just fired (u = 0
    after a slip start, contact after a contact event) is disarmed for this long.
    Raises RuntimeError after ``max_events`` handled events or a solver failure.

    Returns dict: "t", "y" (len(t), 4), "mode" (list of str per sample),
    "contact" (bool array per sample), "events" (list of (t, kind, y) with kind in
    stick/slip/reversal/contact_on/contact_off; y is the post-event state),
    "y_end", "mode_end", "contact_end", "n_handled" (events incl. unrecorded
    grazing re-entries).  A sample at an event time gets the post-event state.
    """
    p = _Params(params)
    t_end = float(t_end)
    y = np.zeros(4) if y0 is None else np.array(y0, dtype=float).reshape(4)
    t_eval = (np.linspace(0.0, t_end, 1001) if t_eval is None
              else np.asarray(t_eval, dtype=float).ravel())
    if t_eval.size and (np.any(np.diff(t_eval) < 0) or t_eval[0] < 0 or t_eval[-1] > t_end):
        raise ValueError("t_eval must be sorted and inside [0, t_end]")
    n = t_eval.size
    ys, modes, contacts = np.empty((n, 4)), [None] * n, np.zeros(n, dtype=bool)

    contact = bool(p.impact and y[1] >= p.gap and contact_formula(p, y) > 0)
    u0 = y[2] + p.v
    guard_u = False
    if u0 > 0:
        mode = FWD
    elif u0 < 0:
        mode = BWD
    else:
        mode = _mode_at_rest(p, y, contact)
        guard_u = mode != STICK
    guard_c = False
    events, k, n_handled, t = [], 0, 0, 0.0

    while True:
        if mode == STICK:
            y[2] = -p.v
        tags, evs = _make_events(p, mode, contact, t + guard if guard_u else None,
                                 t + guard if guard_c else None)
        if t < t_end:
            def fun(tt, yy, _m=mode, _c=contact):
                return _rhs(tt, yy, p, _m, _c)
            sol = solve_ivp(fun, (t, t_end), y, method=method, rtol=rtol, atol=atol,
                            events=evs, dense_output=True)
            if sol.status < 0:
                raise RuntimeError(f"solve_ivp failed at t={t}: {sol.message}")
            fired = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
        else:
            sol, fired = None, []
        t_stop = min(fired)[0] if (sol is not None and sol.status == 1 and fired) else t_end
        final = t_stop >= t_end
        k0_ = k                                   # sample [t, t_stop) (or [t, t_end])
        while k < n and (t_eval[k] < t_stop or (final and t_eval[k] <= t_end)):
            k += 1
        if k > k0_:
            ys[k0_:k] = (np.tile(y, (k - k0_, 1)) if sol is None
                         else sol.sol(t_eval[k0_:k]).T)
            if mode == STICK:
                ys[k0_:k, 2] = -p.v
            modes[k0_:k] = [mode] * (k - k0_)
            contacts[k0_:k] = contact
        if final:
            if sol is not None:
                y = sol.y[:, -1].copy() if not fired else sol.y_events[min(fired)[1]][0].copy()
            if mode == STICK:
                y[2] = -p.v
            break

        t_ev, i = min(fired)
        t, y, tag = float(t_ev), sol.y_events[i][0].copy(), tags[i]
        n_handled += 1
        if n_handled > max_events:
            raise RuntimeError(f"more than max_events={max_events} events (t={t})")
        guard_u = guard_c = False
        if tag == "u":                             # slip ended: u reached 0
            y[2] = -p.v
            new = _mode_at_rest(p, y, contact)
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
                new = _mode_at_rest(p, y, contact)
                if new != STICK:
                    mode, guard_u = new, True
                    events.append((t, "slip", y.copy()))

    return {"t": t_eval, "y": ys, "mode": modes, "contact": contacts, "events": events,
            "y_end": y, "mode_end": mode, "contact_end": contact, "n_handled": n_handled}


PAPER_PARAMS = dict(m1=250.0, m2=100.0, k1=156250.0, k2=35156.0, c2=250.0, v=1.5,
                    mu=0.4, g=9.81, v_cr=3.0, gap=0.05, k0=9e6, c0=0.1,
                    impact=True, added_friction="normal_force")
