"""Lyapunov exponents (vibrodrill.lyapunov): Benettin's QR method on the core's variational equations."""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.analysis.measures import CHAOS_FLOOR, REGIMES, classify
from vibrodrill.lyapunov import LYAPUNOV_INTERVAL, largest_over
from vibrodrill.plotting.maps import REGIME_COLORS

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
    assert np.isnan(largest_over(times, trace, 11.0)[0])


def test_classify_splits_irregular_by_the_largest_exponent():
    """Behaviour: where the section does not repeat, a clearly positive exponent reads chaotic, one within its
    tolerance of zero quasi-periodic, and without one the label stays irregular; the two labels have colours."""
    assert classify(True, True, 0, False) == "irregular"
    assert classify(True, True, 0, False, lyapunov=5.0, lyapunov_spread=0.5) == "chaotic"
    assert classify(True, True, 0, False, lyapunov=5.0, lyapunov_spread=2.0) == "quasi_periodic"
    assert classify(True, True, 0, False, lyapunov=0.5 * CHAOS_FLOOR, lyapunov_spread=0.0) == "quasi_periodic"
    assert classify(True, True, 1, False, lyapunov=5.0, lyapunov_spread=0.1) == "periodic_vibro_impact"
    assert {"quasi_periodic", "chaotic"} <= set(REGIMES) <= set(REGIME_COLORS)


def test_sweep_gains_the_lyapunov_column():
    """Behaviour: sweep(lyapunov=True) fills the column with the largest exponent of each point's tail (the
    one summarize reads from the same run), NaN without it."""
    grid = {"beta": [0.3, 0.6]}
    on = vd.sweep(ORBIT_PARAMS, grid, t_end=20.0, lyapunov=True, progress=False, workers=1)
    off = vd.sweep(ORBIT_PARAMS, grid, t_end=20.0, progress=False, workers=1)
    assert np.isnan(off.column("lyapunov")).all() and np.isfinite(on.column("lyapunov")).all()
    assert on.settings["lyapunov_interval"] == LYAPUNOV_INTERVAL
    p = on.params[1]
    assert p is not None
    r = vd.simulate(p, 20.0, t_eval=10.0 + 2e-3 * np.arange(5001), variational=True,
                    lyapunov_interval=LYAPUNOV_INTERVAL)
    assert vd.summarize(r, t_from=10.0).lyapunov == pytest.approx(on.column("lyapunov")[1], rel=1e-9)
