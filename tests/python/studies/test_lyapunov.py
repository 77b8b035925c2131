"""Lyapunov exponents (vibrodrill.studies.lyapunov): Benettin's QR method on the core's variational equations."""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill import _core
from vibrodrill.analysis.lyapunov import largest_over
from vibrodrill.analysis.measures import CHAOS_FLOOR, CHAOS_SPREAD_FACTOR, REGIMES, classify
from vibrodrill.plotting.maps import REGIME_COLORS
from vibrodrill.studies.lyapunov import LYAPUNOV_INTERVAL

# The README's stable period-1 orbit (stick, slip and one impact per period).
ORBIT_PARAMS = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)


def test_spectrum_is_frozen_descending_and_starts_at_the_transient():
    """Behaviour: the spectrum is a frozen result (read-only arrays, pickles), its exponents descend, its trace
    starts after the transient and ends at t_end, and a stick in the window makes the fourth exactly -inf."""
    s = vd.lyapunov_exponents(vd.Params(impact=False), 60.0, t_transient=30.0)
    assert isinstance(s, vd.LyapunovSpectrum) and s.complete
    assert s.exponents.shape == (4,) and s.trace.shape == (s.times.size, 4)
    assert np.all(np.diff(s.exponents[:3]) <= 0) and s.exponents[3] == -np.inf  # the paper's case sticks
    assert s.largest == s.exponents[0]
    assert s.times[0] > 30.0 and s.times[-1] == pytest.approx(60.0) and (s.t_from, s.t_to) == (30.0, 60.0)
    assert not np.isnan(s.trace).any()
    with pytest.raises(ValueError):
        s.trace[0, 0] = 1.0
    back = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(back.trace, s.trace)
    assert not back.trace.flags.writeable
    # largest_over reads the spectrum's own arrays (absolute times, sums since t_from) with origin = t_from: its
    # spread is .spread, and over a later window it reads what the run's own clock (times - t_from) reads.
    # (Over the whole window it starts at the first QR step, so it leaves out the first interval, where the
    # frame turns from the identity, which .largest includes.)
    assert largest_over(s.times, s.trace, s.t_from, origin=s.t_from)[1] == pytest.approx(s.spread, rel=1e-12)
    late = largest_over(s.times, s.trace, 45.0, origin=s.t_from)
    assert late == pytest.approx(largest_over(s.times - s.t_from, s.trace, 15.0), rel=1e-12)


def test_bad_arguments_name_themselves():
    """Behaviour: bad input is a ValueError naming the argument; the options this function sets are refused."""
    with pytest.raises(ValueError, match="t_transient"):
        vd.lyapunov_exponents(None, 10.0, t_transient=10.0)
    with pytest.raises(ValueError, match="interval"):
        vd.lyapunov_exponents(None, 10.0, interval=0.0)
    with pytest.raises(TypeError, match="variational"):
        vd.lyapunov_exponents(None, 10.0, variational=False)
    with pytest.raises(ValueError, match=r"lyapunov_interval = 0\.1 is out of range: must be 0 unless variational"):
        vd.simulate(vd.Params(), 1.0, lyapunov_interval=0.1)


def test_interrupt_carries_the_partial_spectrum():
    """Behaviour (nothing computed is lost): a cancelled run raises Interrupted with the spectrum up to where it
    stopped."""
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(vd.Interrupted) as info:
        vd.lyapunov_exponents(vd.Params(), 2000.0, t_transient=0.0, cancel=cancel)
    spectrum = info.value.spectrum  # type: ignore[attr-defined]
    assert spectrum is not None and not spectrum.complete and spectrum.t_to < 2000.0


def test_largest_over_a_window_uses_the_additive_sums():
    """Invariant: Benettin's sums are additive, so the exponent over [t_k, t_end] is the growth of the sum of
    log R_11 across it; for a trace whose sum grows at 2 1/s after t = 5 and at 1 1/s before, the window from
    t = 5 reads 2 exactly."""
    times = np.linspace(0.1, 10.0, 100)
    sums = np.where(times <= 5.0, times, 5.0 + 2.0 * (times - 5.0))
    trace = np.column_stack([sums / times, np.zeros_like(times), np.zeros_like(times), np.zeros_like(times)])
    lam, spread = largest_over(times, trace, 5.0)
    assert lam == pytest.approx(2.0, abs=1e-12) and spread == pytest.approx(0.0, abs=1e-12)
    # the same trace on a clock shifted by 100 s reads the same with origin = 100
    assert largest_over(times + 100.0, trace, 105.0, origin=100.0) == pytest.approx((lam, spread), abs=1e-12)
    # the largest is the largest column's window growth, not column 0's when another grows faster
    swapped = trace[:, [1, 0, 2, 3]]
    assert largest_over(times, swapped, 5.0)[0] == pytest.approx(2.0, abs=1e-12)
    assert np.isnan(largest_over(times, trace, 11.0)[0])


def test_classify_splits_irregular_by_the_largest_exponent():
    """Behaviour: where the section does not repeat, a clearly positive exponent reads chaotic, one within its
    tolerance of zero quasi-periodic, and without one the label stays irregular; the two labels have colours."""
    assert classify(True, True, 0) == "irregular"
    assert classify(True, True, 0, lyapunov=5.0, lyapunov_spread=0.5) == "chaotic"
    assert classify(True, True, 0, lyapunov=5.0, lyapunov_spread=3.0) == "quasi_periodic"
    assert classify(True, True, 0, lyapunov=0.5 * CHAOS_FLOOR, lyapunov_spread=0.0) == "quasi_periodic"
    assert classify(True, True, 1, lyapunov=5.0, lyapunov_spread=0.1) == "periodic_vibro_impact"
    assert {"quasi_periodic", "chaotic"} <= set(REGIMES) <= set(REGIME_COLORS)


def test_sweep_gains_the_lyapunov_column():
    """Behaviour: sweep(lyapunov=True) fills the column with the largest exponent of each point's tail (the
    one summarize reads from the same run), NaN without it."""
    grid = {"beta": [0.3, 0.6]}
    on = vd.sweep(ORBIT_PARAMS, grid, t_end=20.0, lyapunov=True, progress=False, workers=1, settle_cap=0.0)
    off = vd.sweep(ORBIT_PARAMS, grid, t_end=20.0, progress=False, workers=1, settle_cap=0.0)
    assert np.isnan(off.column("lyapunov")).all() and np.isfinite(on.column("lyapunov")).all()
    assert on.settings["lyapunov_interval"] == LYAPUNOV_INTERVAL
    p = on.params[1]
    assert p is not None
    r = vd.simulate(p, 20.0, t_eval=10.0 + 2e-3 * np.arange(5001), variational=True,
                    lyapunov_interval=LYAPUNOV_INTERVAL)
    s = vd.summarize(r, t_from=10.0)
    assert s.lyapunov == pytest.approx(on.column("lyapunov")[1], rel=1e-9)
    assert s.lyapunov_spread == pytest.approx(on.column("lyapunov_spread")[1], rel=1e-9)  # the classifier's yardstick
    assert np.isnan(off.column("lyapunov_spread")).all()


# --------------------------------------------------------------------------------------------------------
# Physics checks.


def test_periodic_orbit_exponents_are_zero_and_the_floquet_rates():
    """Cross-check (Floquet): on the README's stable period-1 orbit the exponents are 0 along the flow and
    ln|mu| / period for the nontrivial multipliers of find_periodic_orbit (a complex pair: two equal rates; the
    stick's zero multiplier: -inf). The estimate converges like 1/T: over T = 120 s the zero exponent and the
    pair's mean are within 0.03 1/s, each of the pair (whose finite-time values split by the rotation) within
    0.1 1/s of -8.64 1/s."""
    orb = vd.find_periodic_orbit(ORBIT_PARAMS)
    assert orb.stable and "stick" in orb.events
    rates = np.sort(np.log(np.abs(orb.multipliers[:2])) / orb.period)[::-1]
    s = vd.lyapunov_exponents(ORBIT_PARAMS, 120.0, y0=orb.state, t_transient=0.0, rtol=1e-10, atol=1e-12)
    assert abs(s.exponents[0]) < 0.03
    np.testing.assert_allclose(s.exponents[1:3], rates, atol=0.1)
    assert abs(s.exponents[1:3].mean() - rates.mean()) < 0.03
    assert s.exponents[3] == -np.inf


def test_exponents_do_not_depend_on_the_interval_or_the_method():
    """Invariant: the exponents do not depend on how often the frame is re-orthonormalised, nor on the
    integrator: on the README's orbit, QR steps every 0.01, 0.05 and 0.2 s and BDF against Dormand-Prince agree
    to 1e-5 1/s (measured: 2e-6)."""
    orb = vd.find_periodic_orbit(ORBIT_PARAMS)
    spectra = [
        vd.lyapunov_exponents(ORBIT_PARAMS, 30.0, y0=orb.state, t_transient=0.0, interval=interval, method=method,
                              rtol=1e-10, atol=1e-12).exponents[:3]
        for interval in (0.01, 0.05, 0.2) for method in ("bdf", "dopri5")
    ]
    for other in spectra[1:]:
        np.testing.assert_allclose(other, spectra[0], rtol=0, atol=1e-5)


def _two_trajectory_estimate(p: vd.Params, y0: np.ndarray, t_window: float, tau: float, kw: dict) -> float:
    """Benettin's renormalised separation of two trajectories (no variational equations): every tau the
    perturbed state is pulled back to a distance d0 along the separation, and the logs of the stretches add up.
    The first 10 s align the separation with the most unstable direction and are not counted."""
    d0 = 1e-8  # far above the integration error at rtol 1e-10 (1e-12 m), far below the motion (1e-2 m)
    y = np.asarray(y0, dtype=float)
    e = np.array([1.0, -0.5, 0.3, 0.2])
    z = y + d0 * e / np.linalg.norm(e)
    total = elapsed = 0.0
    for k in range(round((t_window + 10.0) / tau)):
        a = vd.simulate(p, tau, y0=y, t_eval=[], **kw).y_end
        b = vd.simulate(p, tau, y0=z, t_eval=[], **kw).y_end
        d = float(np.linalg.norm(b - a))
        if k * tau >= 10.0:
            total += np.log(d / d0)
            elapsed += tau
        y, z = a, a + d0 * (b - a) / d
    return total / elapsed


def test_largest_exponent_agrees_with_two_trajectories_on_the_paper_impact_scene():
    """Cross-check (two trajectories): on the paper's impact scene (Params(), irregular: no section repeats) the
    largest exponent from the variational equations agrees with Benettin's renormalised separation of two nearby
    trajectories to 10 % over a 300-s window (measured over 600 s: 1.256 against 1.284 1/s; the two follow
    different realisations of the same chaotic motion, which the finite window averages differently). It is
    clearly positive: the sweep reads the point as chaotic."""
    p = vd.Params()
    kw = {"rtol": 1e-10, "atol": 1e-12, "method": "dopri5"}
    y60 = vd.simulate(p, 60.0, t_eval=[], **kw).y_end
    s = vd.lyapunov_exponents(p, 300.0, y0=y60, t_transient=0.0, **kw)
    two = _two_trajectory_estimate(p, y60, 300.0, 0.2, kw)
    assert s.largest == pytest.approx(two, rel=0.1)
    assert s.largest > max(CHAOS_SPREAD_FACTOR * s.spread, CHAOS_FLOOR)


def _liouville(p: vd.Params, t_end: float, y0: list[float], dt: float) -> tuple[float, float, float]:
    """log |det Phi| from the spectrum (the sum of the exponents times the time), the integral of the vector
    field's divergence (trace of the core's analytic Jacobian, by the trapezoid rule on dt samples), and the
    sum of log |det S| over the events, S = I + (f+ - f-) grad(g)^T / (grad(g) . f-), so det S =
    (grad(g) . f+) / (grad(g) . f-), from the core's vector field on either side of each switch."""
    t = np.minimum(np.arange(0.0, t_end + dt / 2, dt), t_end)
    r = vd.simulate(p, t_end, y0=y0, t_eval=t, variational=True, lyapunov_interval=LYAPUNOV_INTERVAL,
                    rtol=1e-10, atol=1e-12)
    assert r.lyapunov_times is not None and r.lyapunov_trace is not None
    assert "stick" not in set(r.events.kind)
    core = p.to_core()
    div = [np.trace(np.reshape(_core.jacobian(core, y, int(m), bool(c), _core.Friction.Switched, 0.0), (4, 4)))
           for y, m, c in zip(r.y, r.mode, r.contact)]
    gradients = {"reversal": [0.0, 0.0, 1.0, 0.0], "contact_on": [0.0, 1.0, 0.0, 0.0],
                 "contact_off": [0.0, p.k0, 0.0, p.c0]}
    ev = r.events
    log_det = 0.0
    for k in range(len(ev)):
        before = (r.mode[0], r.contact[0]) if k == 0 else (ev.mode[k - 1], ev.contact[k - 1])
        f_plus = np.array(_core.vector_field(core, ev.state[k], int(ev.mode[k]), bool(ev.contact[k])))
        f_minus = np.array(_core.vector_field(core, ev.state[k], int(before[0]), bool(before[1])))
        g = np.array(gradients[str(ev.kind[k])])
        log_det += float(np.log(abs(g @ f_plus / (g @ f_minus))))
    return float(r.lyapunov_trace[-1].sum() * r.lyapunov_times[-1]), float(np.trapezoid(div, r.t)), log_det


@pytest.mark.parametrize("gap", [0.03, 0.005])
def test_sum_of_exponents_is_the_divergence_plus_the_saltation_determinants(gap):
    """Invariant (Liouville with jumps): without sticking, log |det Phi(T)| = integral of trace J + sum of
    log |det S|, so the exponents sum to the time average of the divergence plus the saltation determinants'
    logs per unit time. The scene: the bit launched with its spring stretched 0.15 m on a light friction
    (mu = 0.1), so it reverses 28 times in 3 s without sticking (each reversal's det S = x1''+ / x1''- != 1); with
    gap = 0.005 m it also strikes 13 times. Agreement to 1e-6 of the determinant's log (measured 4e-8, 2e-7: the
    trapezoid rule's error across the events)."""
    p = vd.Params(mu=0.1, gap=gap, impact=gap < 0.01)
    total, divergence, log_det = _liouville(p, 3.0, [0.15, 0.0, 0.0, 0.0], 2e-5)
    assert abs(log_det) > 1.0  # the reversals' saltations change the volume: the check sees them
    assert total == pytest.approx(divergence + log_det, abs=1e-6 * abs(total))


def test_sum_of_exponents_on_the_paper_impact_scene():
    """Invariant (Liouville): the paper's impact scene never sticks once settled (88 blows in 30 s), and its
    contact switches keep the volume (det S = 1: the velocities and, at release, the accelerations are
    continuous), so the exponents sum to the time average of the divergence alone, to 1e-6."""
    p = vd.Params()
    y60 = list(vd.simulate(p, 60.0, t_eval=[]).y_end)
    total, divergence, log_det = _liouville(p, 30.0, y60, 1e-4)
    assert abs(log_det) < 1e-12
    assert total == pytest.approx(divergence, abs=1e-6 * abs(total))


def test_sweep_reads_the_paper_impact_scene_as_chaotic_and_the_orbit_as_periodic():
    """Behaviour (the regime labels): the paper's impact scene, irregular by its sections, reads "chaotic" with
    the exponent (about 1.4 1/s over the 30-s tail); without it, "irregular"; the README's stable orbit stays
    periodic either way (its section repeats, the exponent is not consulted)."""
    points = [{"gap": 0.03}]
    off = vd.sweep(vd.Params(), points=points, t_end=60.0, progress=False, workers=1)
    on = vd.sweep(vd.Params(), points=points, t_end=60.0, lyapunov=True, progress=False, workers=1)
    assert off.column("regime")[0] == "irregular" and on.column("regime")[0] == "chaotic"
    assert on.column("lyapunov")[0] > 1.0
    orbit = vd.sweep(ORBIT_PARAMS, points=[{"gap": 0.02}], t_end=60.0, lyapunov=True, progress=False, workers=1)
    assert orbit.column("regime")[0] == "periodic_vibro_impact" and abs(orbit.column("lyapunov")[0]) < 0.2


def test_phi_end_is_the_orthonormal_frame_at_t_end():
    """Invariant: with lyapunov_interval the last QR step is taken at t_end, so phi_end is orthonormal there
    (Q^T Q = I), whatever the interval, not the matrix grown since the step before (|Q^T Q - I| = 205 with an
    interval of 0.3 s over 1 s)."""
    for interval in (0.3, 0.05):
        r = vd.simulate(vd.Params(), t_end=1.0, t_eval=[], variational=True, lyapunov_interval=interval)
        q = r.phi_end
        assert np.max(np.abs(q.T @ q - np.eye(4))) < 1e-12
        assert r.lyapunov_times[-1] == pytest.approx(1.0)


@pytest.mark.parametrize("kw", [{"friction": "regularised", "epsilon": 1e-3}, {"event_location": "step_end"}])
def test_a_scene_without_located_switches_is_refused_in_the_callers_terms(kw):
    """Behaviour: the exponents need the saltation matrix at located switches; the refusal names the caller's
    options and their valid values, not the variational run lyapunov_exponents adds itself."""
    with pytest.raises(ValueError, match="lyapunov_exponents needs friction='switched' and event_location='roots'"):
        vd.lyapunov_exponents(vd.Params(), 2.0, **kw)


#: A stable steady sliding (v_cr = 1 m/s below the drive speed: no self-excitation, no impact), reached from the
#: paper's launch: every exponent is negative, the frame shrinks uniformly between QR steps.
SLIDING = vd.Params(impact=False, v_cr=1.0)


@pytest.fixture(scope="module")
def sliding_equilibrium():
    y0 = vd.simulate(SLIDING, t_end=40.0, t_eval=[], rtol=1e-12).y_end
    jac = np.asarray(_core.jacobian(SLIDING.to_core(), list(y0), 1, False, _core.Friction.Switched, 0.0))
    return y0, jac.reshape(4, 4)


@pytest.mark.parametrize("interval", [10.0, 20.0, 1e300])
@pytest.mark.parametrize("atol", [1e-12, 1e-10, 1e-7])
def test_a_contracting_frame_keeps_the_jacobians_exponents_at_any_interval_and_atol(sliding_equilibrium, interval,
                                                                                    atol):
    """Analytic fact: at a stable equilibrium the exponents are the real parts of the Jacobian's eigenvalues (here two
    complex pairs, -1.44 and -2.26 1/s twice), and their sum is its trace (Liouville). Long intervals let the frame
    shrink uniformly under atol, which gave -1.12, -1.24, -1.38, -1.47 at interval 20 and atol-dependent exponents at
    1e300; the QR step also fires on shrinking, so every interval and atol gives the default interval's spectrum."""
    y0, jac = sliding_equilibrium
    real = np.sort(np.linalg.eigvals(jac).real)[::-1]
    s = vd.lyapunov_exponents(SLIDING, 60.0, y0=y0, t_transient=0.0, interval=interval, atol=atol)
    reference = vd.lyapunov_exponents(SLIDING, 60.0, y0=y0, t_transient=0.0, atol=1e-12)
    np.testing.assert_allclose(s.exponents, reference.exponents, rtol=0, atol=1e-6)
    assert s.exponents.sum() == pytest.approx(np.trace(jac), rel=1e-6)
    # each complex pair shares its real part: the pair's mean converges like 1/T from the initial frame (5e-3 at
    # T = 60 s)
    pair_means = s.exponents.reshape(2, 2).mean(axis=1)
    np.testing.assert_allclose(pair_means, real.reshape(2, 2).mean(axis=1), atol=1e-2)
    np.testing.assert_allclose(s.exponents, real, atol=0.05)
