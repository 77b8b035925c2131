"""Linear analysis and run summaries."""

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.analysis.signal import fft_frequency, upward_crossings


def test_natural_frequencies_match_closed_form_and_paper():
    p = vd.Params()
    nf = vd.natural_frequencies(p)
    a, b, c = p.m1 * p.m2, -(p.m1 * p.k2 + p.m2 * (p.k1 + p.k2)), p.k1 * p.k2
    w2 = np.roots([a, b, c])
    np.testing.assert_allclose(sorted(nf.undamped), sorted(np.sqrt(w2)), rtol=1e-12)
    assert nf.undamped[0] == pytest.approx(29.34, rel=2e-3)  # section 4.2.1 reports 29.34 and 15.97 rad/s
    assert nf.undamped[1] == pytest.approx(15.97, rel=2e-3)
    assert (nf.omega1, nf.ratio) == (25.0, pytest.approx(0.75, abs=1e-4))
    assert nf.sliding_growth_rate[0] > 0  # v < v_cr: steady sliding is self-excited


def test_upward_crossings_of_a_sinusoid():
    t = np.linspace(0, 10, 100001)
    x = np.sin(2 * np.pi * 1.3 * t - 0.4)
    c = upward_crossings(t, x)
    np.testing.assert_allclose(np.diff(c), 1 / 1.3, atol=1e-6)
    assert c[0] == pytest.approx(0.4 / (2 * np.pi * 1.3), abs=1e-6)


def test_summary_of_no_impact_stick_slip():
    r = vd.simulate(vd.Params(impact=False), t_end=60.0)
    s = vd.summarize(r, t_from=40.0)
    nf = vd.natural_frequencies(r.params)
    # the self-excited cycle locks near the upper normal frequency (paper: 29.29 rad/s)
    assert s.frequency == pytest.approx(nf.sliding_frequency[0], rel=0.01)
    assert 0 < s.stick_fraction < 0.2
    assert s.impacts_per_cycle == 0
    with pytest.raises(ValueError, match="t_from"):
        vd.summarize(r, t_from=100.0)


def test_fft_frequency_on_a_prime_length_uses_a_fast_length_and_stays_accurate():
    # 15001 samples (= 7 x 2143) would send numpy's FFT to Bluestein's algorithm; the estimate runs over the last
    # 15000 (2^3 3 5^4) and still finds a 29.3 rad/s tone to a small fraction of the bin width (2 pi / 30 s).
    from vibrodrill.analysis.signal import _smooth_length_at_most

    assert _smooth_length_at_most(15001) == 15000 and _smooth_length_at_most(7) == 6
    assert _smooth_length_at_most(1 << 14) == 1 << 14
    t = 30.0 + 0.002 * np.arange(15001)
    w = fft_frequency(t, np.sin(29.3 * t + 0.4))
    assert abs(w - 29.3) < 0.01 * 2 * np.pi / 30.0


def test_summarize_and_impacts_convert_their_window_strictly():
    r = vd.simulate(vd.Params(gap=0.01), t_end=4.0, y0=[0.0, -0.06, 0.0, 0.0])
    with pytest.raises(TypeError, match=r"t_from = '1.0' has type str: must be a real number"):
        vd.summarize(r, t_from="1.0")
    with pytest.raises(TypeError, match=r"t_from = '1.0' has type str: must be a real number"):
        vd.impacts(r, t_from="1.0")
    with pytest.raises(ValueError, match=r"period = -1.0 is out of range"):
        vd.impacts(r, period=-1.0)
    assert len(vd.impacts(r, t_from=np.float64(1.0))) == len(vd.impacts(r, t_from=1))


def test_impacts_refuses_a_window_that_ends_before_it_starts():
    # It returned 0 impacts without a word for t_from = 2.5, t_to = 0.5 (FINDINGS N14).
    r = vd.simulate(vd.Params(gap=0.02), t_end=3.0, y0=[0.0, -0.06, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"t_to = 0.5 is out of range: must be > t_from = 2.5 s"):
        vd.impacts(r, t_from=2.5, t_to=0.5)
    with pytest.raises(ValueError, match=r"t_to = 1.0 is out of range: must be > t_from = 1.0 s"):
        vd.impacts(r, t_from=1.0, t_to=1.0)
    assert len(vd.impacts(r, t_from=0.5, t_to=2.5)) > 0


def test_a_stable_period_1_vibro_impact_orbit_with_two_striker_velocity_maxima_is_periodic_vibro_impact():
    """At beta 0.1, omega2/omega1 0.675 of the paper's scene the motion is a stable period-1 vibro-impact cycle (one
    blow and one stick per period, Floquet multipliers inside the unit circle) whose striker velocity has two
    maxima per period: the regime is the orbit's, periodic vibro-impact; the extra oscillation is a descriptor
    beside it."""
    p = vd.Params().with_ratios(beta=0.1, frequency_ratio=0.675)
    r = vd.simulate(p, t_end=60.0, t_eval=30.0 + 1e-3 * np.arange(30001))
    s = vd.summarize(r, t_from=30.0)
    orbit = vd.find_periodic_orbit(p, z0=None, n_impacts=1)
    assert orbit.stable and np.max(np.abs(orbit.multipliers)) < 0.9
    assert orbit.events.count("contact_on") == 1 and orbit.events.count("stick") == 1
    assert s.striker_extra_oscillation and s.impacts_per_cycle == 1.0 and s.period_n == 1
    assert s.regime == "periodic_vibro_impact" and "weak_impact_extra_oscillation" not in vd.analysis.REGIMES


def test_read_sections_settles_on_a_repeating_or_a_steadily_spread_section_not_on_a_decaying_one():
    """Two windows of 16 section samples: a repeating section (period 3) and a chaotic one (the logistic map at
    r = 4, whose spread is steady) have settled; a transient decaying geometrically (multiplier 0.8) has not, nor
    one closing in on a period-2 orbit (whose range stays that of the orbit's two points)."""
    from vibrodrill.analysis.measures import SETTLE_WINDOW, section_period, spread_alike

    n = 2 * SETTLE_WINDOW
    x = np.empty(n)
    x[0] = 0.3
    for k in range(1, n):
        x[k] = 4.0 * x[k - 1] * (1.0 - x[k - 1])
    assert section_period(x, 1e-6) == 0 and spread_alike(x)
    decaying = 1.0 + 0.8 ** np.arange(n) * np.cos(2.5 * np.arange(n))
    assert section_period(decaying, 1e-6) == 0 and not spread_alike(decaying)
    closing_in = np.tile([0.2, 0.7], SETTLE_WINDOW) + 0.9 ** np.arange(n) * 0.05  # onto a period-2 orbit
    assert section_period(closing_in, 1e-6) == 0 and np.ptp(closing_in[:16]) < 2 * np.ptp(closing_in[16:])
    assert not spread_alike(closing_in)
    assert section_period(np.tile([0.1, 0.5, 0.2], 11), 1e-6) == 3
    assert not spread_alike(x[:-1])  # fewer than two windows: not judged settled


def test_the_trend_reading_tells_the_build_up_from_rest_from_the_settled_motion():
    """Fact (measured on the paper's case, the TREND_* constants): a 20-s run from rest is still building up (the
    section rises through its window, rho near 1), a 60-s run's irregular tail is not drifting, and a period-1
    cycle's section hardly spreads. Each holds for the launch from rest and one 1e-12 off."""
    from vibrodrill.analysis import section_trend, settled

    for y0 in ([0.0, 0.0, 0.0, 0.0], [0.0, 1e-12, 0.0, 0.0]):
        short = vd.simulate(vd.Params(), t_end=20.0, y0=y0)
        trend = section_trend(short, vd.summarize(short).t_from)
        assert trend.drifting and trend.rho > 0.9
        assert not settled(vd.summarize(short), short)
        long = vd.simulate(vd.Params(), t_end=60.0, y0=y0)
        assert not section_trend(long, 30.0).drifting and settled(vd.summarize(long), long)
        cycle = vd.simulate(vd.Params(gap=0.01, c0=60000.0), t_end=60.0, y0=y0)
        assert section_trend(cycle, 30.0).spread < 1e-4


def test_the_sweep_reading_is_summarize_s_reading_bit_for_bit():
    """Invariant: read_tail (what a sweep point reads) and summarize read the same window, sections, counts and
    regime, on an impacting, a stick-slip and a stopped-early run."""
    from vibrodrill.analysis.measures import read_tail

    for r in (vd.simulate(vd.Params(), t_end=20.0), vd.simulate(vd.Params(impact=False), t_end=20.0),
              vd.simulate(vd.Params(gap=0.01, c0=60000.0), t_end=20.0, y0=[0.0, 1e-12, 0.0, 0.0])):
        s, tail = vd.summarize(r, t_from=10.0), read_tail(r, t_from=10.0)
        assert (s.regime, s.cycles, s.period_n, s.settled) == (tail.regime, tail.cycles, tail.sections.period,
                                                               tail.sections.settled)
        np.testing.assert_array_equal(
            [s.frequency, s.stick_fraction, s.impacts_per_cycle, s.reversals_per_cycle, s.striker_velocity_swing],
            [tail.frequency, tail.stick_fraction, tail.per_cycle(tail.impacts), tail.per_cycle(tail.reversals),
             tail.striker_velocity_swing])
        assert s.striker_extra_oscillation == tail.striker_extra_oscillation


def test_a_failed_run_has_not_settled():
    """settled() of a failed summary (no window, t_from NaN) is False, not the empty trend's 'no drift'."""
    from vibrodrill.analysis import settled
    from vibrodrill.analysis.measures import failed_summary

    assert not settled(failed_summary(), vd.simulate(vd.Params(), t_end=1.0))
