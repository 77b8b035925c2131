"""Independent SciPy reference for the hybrid stick-slip / vibro-impact model.

Plain numpy + scipy re-implementation of eqs. (1)-(6) of "self-excited
percussive-rotary drilling" (bit m1 on spring k1 dragged at speed v, striker m2
coupled through k2/c2, Kelvin-Voigt contact k0/c0 behind a gap), used only to
cross-check the C++ simulator.  Each smooth piece is integrated by
``scipy.integrate.solve_ivp`` with terminal, directional event functions; the
discrete state (bit mode, contact flag) is updated between pieces by the hybrid
logic of ``hybrid_model.py``, which the CVODE-from-Python baseline
(``cvode_model.py``) shares.

State ``y = (x1, x2, v1, v2)`` is relative to the drive; the absolute bit
velocity is ``u = v1 + v``.  SI units throughout.
"""
from __future__ import annotations

from scipy.integrate import solve_ivp

from .hybrid_model import (
    BWD,
    FWD,
    PAPER_PARAMS,
    STICK,
    Segment,
    applied_force,
    contact_force,
    contact_formula,
    friction_force,
    shape,
    simulate_hybrid,
    static_threshold,
)

__all__ = ["BWD", "FWD", "PAPER_PARAMS", "STICK", "applied_force", "contact_force", "contact_formula",
           "friction_force", "shape", "simulate_scipy", "static_threshold"]


def _solve_ivp_segment(method, rtol, atol):
    """A SegmentIntegrator on ``solve_ivp``: terminal, directional events; samples from its dense output."""

    def integrate(fun, t0, t_end, y, gs, t_out):
        evs = []
        for g in gs:
            f = g.function()
            f.terminal = True
            f.direction = g.direction
            evs.append(f)
        # solve_ivp is looked up at call time, so that a benchmark can wrap it to count evaluations
        sol = solve_ivp(fun, (t0, t_end), y, method=method, rtol=rtol, atol=atol, events=evs, dense_output=True)
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed at t={t0}: {sol.message}")
        fired = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
        if sol.status == 1 and fired:
            t_stop, i = min(fired)
            return Segment(float(t_stop), sol.y_events[i][0].copy(), i, lambda ts: sol.sol(ts).T)
        return Segment(t_end, sol.y[:, -1].copy(), None, lambda ts: sol.sol(ts).T)

    return integrate


def simulate_scipy(params, t_end, y0=None, t_eval=None, method="LSODA", rtol=1e-10,
                   atol=1e-12, max_events=100000, guard=1e-7):
    """Simulate the hybrid model on [0, t_end] with ``solve_ivp(method=method)`` for each smooth piece.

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
    grazing re-entries), "segments".  A sample at an event time gets the post-event state.
    """
    return simulate_hybrid(params, t_end, _solve_ivp_segment(method, rtol, atol), y0=y0, t_eval=t_eval,
                           max_events=max_events, guard=guard)
