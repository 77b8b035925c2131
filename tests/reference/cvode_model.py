"""CVODE driven from Python: the baseline a Python user could otherwise build for the hybrid drill model.

The same event-driven model as ``scipy_model.py`` (eqs. (1)-(6); the bit modes, contact flag, guards and
resets of ``hybrid_model.py``, shared with it), with each smooth piece integrated by SUNDIALS CVODE through
pycvodes: Adams-Moulton with fixed-point iteration (the scenes are not stiff), a Python right-hand side and
Python guard functions handed to CVODE's root finding, and a fresh CVODE run from every event (what
``integrate_adaptive(..., return_on_root=True)`` does). Benchmarks only: it measures how far the
compiled core is ahead of the fastest thing a Python user could otherwise use.

pycvodes builds against the installed SUNDIALS (Debian's 6.4 here) without LAPACK or KLU:
``PYCVODES_NO_LAPACK=1 PYCVODES_NO_KLU=1 pip install -e ".[bench]"``. Without it ``available()`` is False and
``simulate_cvode`` raises ImportError with that hint.

State ``y = (x1, x2, v1, v2)`` relative to the drive [m, m, m/s, m/s]; SI units throughout.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .hybrid_model import Segment, simulate_hybrid

try:
    import pycvodes
except ImportError:  # an optional benchmark dependency
    pycvodes = None

INSTALL_HINT = 'PYCVODES_NO_LAPACK=1 PYCVODES_NO_KLU=1 pip install -e ".[bench]"'


def available() -> bool:
    """Whether pycvodes (the CVODE binding this baseline drives) is installed."""
    return pycvodes is not None


def cvode_callbacks(fun, fns):
    """The right-hand side and the root function in the form pycvodes calls them, ``(t, y, out)`` with the
    output written in place, from ``fun(t, y) -> dy/dt`` and the guard functions ``fns``."""

    def rhs(t, y, out):
        out[:] = fun(t, y)

    def roots(t, y, out):
        for i, g in enumerate(fns):
            out[i] = g(t, y)

    return rhs, roots


def _cvode_segment(rtol, atol, max_steps, counters):
    """A SegmentIntegrator on pycvodes: CVODE Adams from (t0, y0) to the first guard crossing.

    pycvodes passes neither root directions nor which root fired, so both are worked out here from the guard
    values at the returned root, where CVODE's bracket has already changed sign: a guard fired if it is on its
    firing side (or zero) there. Every guard starts a piece on its non-firing side (the resets and the disarm
    window see to that), so its first zero is a crossing in its own direction; a root with no guard on its
    firing side is a crossing the other way, which scipy's directional events ignore, so the piece goes on.
    """

    def run(fun, t0, y0, t_end, fns):
        rhs, roots = cvode_callbacks(fun, fns)
        x, ys, info = pycvodes.integrate_adaptive(
            rhs, None, y0, t0, t_end, atol, rtol, method="adams", iter_type="functional",
            roots=roots, nroots=len(fns), return_on_root=True, nsteps=max_steps)
        counters["nfev"] += int(info["nfev"])
        counters["steps"] += int(info["n_steps"])
        counters["root_evals"] += int(info["n_root_evals"])
        counters["cvode_runs"] += 1
        return float(x[-1]), np.array(ys[-1], dtype=float)

    def integrate(fun, t0, t_end, y, gs, t_out):
        fns = [g.function() for g in gs]
        y0 = np.array(y, dtype=float)
        sample = _sampler(fun, t0, y0, rtol, atol, max_steps)
        t, yy = t0, y0
        while True:
            t, yy = run(fun, t, yy, t_end, fns)
            if t >= t_end:
                return Segment(t_end, yy, None, sample)
            fired = [i for i, g in enumerate(gs) if g.direction * fns[i](t, yy) >= 0]
            if fired:
                return Segment(t, yy, fired[0], sample)
            counters["wrong_direction_roots"] += 1

    return integrate


def _sampler(fun, t0, y0, rtol, atol, max_steps):
    """Samples of a piece from CVODE's own interpolant: the piece again from (t0, y0) without guards, output at
    the sample times (the same steps as the run that found its end). Only sampled runs pay for it."""
    rhs, _ = cvode_callbacks(fun, [])

    def sample(ts):
        ts = np.asarray(ts, dtype=float)
        out = np.empty((ts.size, 4))
        at_start = ts <= t0
        out[at_start] = y0
        later = ts[~at_start]
        if later.size:
            ys, _ = pycvodes.integrate_predefined(rhs, None, y0, np.concatenate(([t0], later)), atol, rtol,
                                                  method="adams", iter_type="functional", nsteps=max_steps)
            out[~at_start] = ys[1:]
        return out

    return sample


def simulate_cvode(params: Any, t_end: float, y0: Sequence[float] | None = None,
                   t_eval: Sequence[float] | np.ndarray | None = None, rtol: float = 1e-10, atol: float = 1e-12,
                   max_events: int = 100000, guard: float = 1e-7, max_steps: int = 1000000) -> dict[str, Any]:
    """Simulate the hybrid model (eqs. 1-6) on [0, t_end] with CVODE (Adams, from Python) for each smooth piece.

    Parameters
    ----------
    params : dict or object
        m1, m2 [kg], k1, k2, k0 [N/m], c2, c0 [N s/m], v, v_cr [m/s], mu [-], g [m/s^2], gap [m], impact,
        added_friction (a ``vibrodrill.Params`` will do).
    t_end : float
        End time [s].
    y0 : 4 floats, optional
        (x1, x2, v1, v2) relative to the drive [m, m, m/s, m/s]; default zeros (the paper's launch).
    t_eval : array_like, optional
        Sorted sample times in [0, t_end] [s]; default 1001 uniform points; ``[]`` for events only (the timed
        case: samples cost a second CVODE pass over each piece).
    rtol, atol : float
        CVODE's tolerances.
    max_events : int
        Budget of handled events.
    guard : float
        Disarm window after a transition [s] (as ``scipy_model.simulate_scipy``).
    max_steps : int
        CVODE's step budget per piece.

    Returns
    -------
    dict
        The result of ``scipy_model.simulate_scipy`` ("t", "y", "mode", "contact", "events", "y_end", ...) and
        the counters of the runs that find the events: "nfev" (right-hand sides), "steps", "root_evals",
        "cvode_runs" (one per piece, one more after each root crossed the wrong way) and
        "wrong_direction_roots".

    Raises
    ------
    ImportError
        Without pycvodes (the message says how to install it).
    RuntimeError
        After ``max_events`` events, or on a CVODE failure.
    """
    if pycvodes is None:
        raise ImportError(f"the CVODE-from-Python baseline needs pycvodes: {INSTALL_HINT}")
    counters = dict(nfev=0, steps=0, root_evals=0, cvode_runs=0, wrong_direction_roots=0)
    out = simulate_hybrid(params, t_end, _cvode_segment(rtol, atol, max_steps, counters), y0=y0, t_eval=t_eval,
                          max_events=max_events, guard=guard)
    out.update(counters)
    return out
