"""Analysis of a run on signals with known answers, and `vibrodrill paper` end to end."""


import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.analysis import classify, failed_summary
from vibrodrill.analysis.measures import REGIMES
from vibrodrill.analysis.signal import detect_period, fft_frequency, local_maxima, settling_index
from vibrodrill.cli import main
from vibrodrill.core.simulation import SLIP_FORWARD, STICK


def test_fft_frequency_of_a_pure_sinusoid():
    # 40 s at 1 ms of sin(w t): the interpolated peak is within 3 % of one bin (0.157 rad/s)
    t = np.arange(40001) * 1e-3
    for w in (23.7, 29.29, 31.0):
        assert fft_frequency(t, 0.02 * np.sin(w * t + 0.3) + 0.5) == pytest.approx(w, abs=5e-3)
    with pytest.raises(ValueError, match="uniform"):
        fft_frequency(np.r_[t[:100], t[101:200]], np.sin(t[:199]))


def test_detect_period_on_known_sequences():
    assert detect_period(np.full(30, 2.5)) == 1
    assert detect_period(np.tile([1.0, 2.0], 15)) == 2
    assert detect_period(np.tile([1.0, 1.5, 3.0], 10)) == 3
    rng = np.random.default_rng(1)
    assert detect_period(rng.uniform(1, 2, 60)) == 0  # irregular
    assert detect_period(np.tile([1.0, 1.0005], 15), rtol=1e-3) == 1  # within tolerance


def test_settling_index_of_a_decaying_sequence():
    v = 1.0 + 0.5 * 0.8 ** np.arange(100)  # converges to 1; 1 % of 1 reached after log(0.02)/log(0.8) = 17.5
    assert settling_index(v, rtol=0.01) == 18


def test_local_maxima_refined_by_parabola():
    t = np.arange(0, 10, 0.01)
    tm, xm = local_maxima(t, np.cos(2 * np.pi * t / 2.5))
    np.testing.assert_allclose(tm, [2.5, 5.0, 7.5], atol=1e-4)
    np.testing.assert_allclose(xm, 1.0, atol=1e-4)


def test_summary_stick_fraction_and_regime_on_the_coulomb_block_cycle():
    # 1-DOF block (striker decoupled, k2 -> 0) with falling friction: a steady stick-slip cycle whose stick
    # fraction the samples must reproduce against the event log.
    p = vd.Params(m1=1.0, k1=100.0, k2=1e-9, m2=1.0, c2=0.0, mu=0.5, v=0.2, v_cr=0.5, impact=False)
    r = vd.simulate(p, t_end=40.0, t_eval=np.arange(400001) * 1e-4)
    s = vd.summarize(r, t_from=20.0)
    ev = r.events
    st, sl = ev.of_kind("stick"), ev.of_kind("slip")
    sl = sl[sl > st[0]]
    n = min(st.size, sl.size)
    period = np.median(np.diff(st[st > 20]))
    expected = np.median(sl[:n] - st[:n]) / period
    assert s.stick_fraction == pytest.approx(expected, abs=2e-3)
    assert s.period == pytest.approx(period, rel=1e-4)
    assert s.period_n == 1 and s.regime == "stick_slip"


def test_classify_reads_the_event_log_and_the_section_period_and_failed_summary():
    """The class is the event log (stick, impact) and the section period: period 1 with impacts is periodic
    vibro-impact, more is multi-cycle, none is irregular where the sections have settled, else unsettled."""
    assert classify(False, False, 1) == "slip_only"
    assert classify(True, False, 1) == "stick_slip"
    assert classify(False, True, 1) == "periodic_vibro_impact"
    assert classify(False, True, 2) == "multi_cycle"
    assert classify(False, True, 0) == "irregular"
    assert classify(False, True, 0, settled=False) == "unsettled"
    assert classify(True, True, 0, oscillating=False) == "unsettled"
    assert failed_summary().regime == "failed" and set(REGIMES) >= {"failed", "irregular"}


def test_impacts_table_on_the_paper_case():
    r = vd.simulate(vd.Params(), t_end=40.0, t_eval=np.arange(400001) * 1e-4)
    imp = vd.impacts(r, t_from=30.0)
    assert len(imp) > 5
    assert np.all(imp.t_off > imp.t_on) and np.all(imp.striker_velocity > 0)
    np.testing.assert_allclose(imp.energy, 0.5 * r.params.m2 * imp.striker_velocity**2)
    # momentum balance of the striker over each contact: m2 (x2'_on - x2'_off) = J + int (k2 (x2 - x1) + c2 x2') dt
    p = r.params
    off_state = {t: s for t, s in zip(r.events.t, r.events.state)}
    for t_on, t_off, v_on, j in zip(imp.t_on, imp.t_off, imp.striker_velocity, imp.impulse):
        w = (r.t > t_on) & (r.t < t_off)
        spring = p.k2 * (r.x2[w] - r.x1[w]) + p.c2 * r.v2[w]
        tt = r.t[w]
        s_int = np.sum(0.5 * (spring[1:] + spring[:-1]) * np.diff(tt))
        v_off = off_state[t_off][3]
        assert j == pytest.approx(p.m2 * (v_on - v_off) - s_int, rel=0.03, abs=0.5)
    assert np.all((imp.phase >= 0) & (imp.phase < 1.5))


def test_paper_cli_end_to_end_quick(tmp_path):
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out), "--quick", "--quiet"]) == 0
    names = {p.name for p in out.glob("*.png")}
    for n in (6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27):
        assert any(name.startswith(f"fig{n:02d}_") for name in names), f"figure {n} missing"
    assert {"calibration_v_cr.png", "calibration_gap.png", "design_map.png"} <= names
    report = (out / "REPRODUCTION.md").read_text()
    for claim in ("29.34, 15.97", "29.29", "27.45", "4 m/s", "0.75-0.8", "beta = 0.1", "beta = 1.3",
                  "sqrt((k1+k2)/m1)", "calibrated v_cr", "calibrated gap"):
        assert claim in report, claim
    assert report.count("| reproduced |") >= 3  # the frequencies of eq 5 at least


def _synthetic_result(t, v1, mode, p):
    """A Result built by hand: relative velocity v1 and bit modes given, no events."""
    n = t.size
    y = np.zeros((n, 4))
    y[:, 2] = v1
    empty = np.empty(0)
    ev = vd.Events(t=empty, kind=np.empty(0, dtype="<U11"), state=np.empty((0, 4)), mode=empty.astype(np.int8),
                   contact=empty.astype(bool), recovered=empty.astype(bool))
    return vd.Result(t=t, y=y, x_abs=p.v * t, friction=0 * t, contact_force=0 * t, mode=mode,
                     contact=np.zeros(n, bool), events=ev, stats={}, energy=None, energy_end=None,
                     y_end=y[-1], settings={}, params=p)


def test_summary_on_a_synthetic_signal_with_known_stick_fraction_and_frequency():
    p = vd.Params()
    t = np.arange(200001) * 1e-4  # 20 s
    w = 2 * np.pi * 4.0  # 4 cycles per second
    phase = (w * t) % (2 * np.pi)
    ps = 2 * np.pi * 0.15  # the first 15 % of each cycle at rest, then one smooth slide
    u = np.where(phase < ps, 0.0, 3.0 * np.sin(np.pi * (phase - ps) / (2 * np.pi - ps)))
    v1 = u - p.v
    mode = np.where(phase < ps, STICK, SLIP_FORWARD).astype(np.int8)
    s = vd.summarize(_synthetic_result(t, v1, mode, p), t_from=5.0)
    assert s.frequency == pytest.approx(w, rel=1e-6)
    assert s.stick_fraction == pytest.approx(0.15, abs=1e-3)
    assert s.cycles == 59 and s.regime == "stick_slip"
