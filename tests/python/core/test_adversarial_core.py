"""Adversarial inputs to the session's core features (Lyapunov exponents, re-integrated event states, cheap
samples): each test names the fault class it guards against and failed before its fix."""

from __future__ import annotations

import re

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.analysis.lyapunov import largest_over

# The README's stable period-1 orbit (stick, slip and one impact per period).
ORBIT_PARAMS = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)


@pytest.mark.parametrize("interval", [1e-300, 1e-12, 1e-7])
def test_a_lyapunov_interval_whose_qr_steps_cannot_fit_the_step_budget_is_refused_up_front(interval):
    """Behaviour (an input the run cannot finish is refused before it starts): every QR step restarts the
    integrator, which takes at least one step before the next, so more than max_steps QR steps over t_end cannot
    finish. Such an interval is a ValueError naming lyapunov_interval, its value and the valid range (t_end / the
    budget); before, it ran until the step budget stopped it (a BudgetError at t = 3.5e-6 s of 1 s)."""
    with pytest.raises(ValueError, match=re.escape(f"lyapunov_interval = {interval!r} is out of range: must be >= "
                                                   "1e-06 s for t_end = 1.0 s and the step budget 1000000")):
        vd.simulate(vd.Params(), 1.0, t_eval=[], variational=True, lyapunov_interval=interval)
    # the bound follows the budget given: 2000 steps over 1 s allow an interval of 5e-4 s at the least
    with pytest.raises(ValueError, match=r"lyapunov_interval = 0\.0001 is out of range: must be >= 0\.0005 s"):
        vd.simulate(vd.Params(), 1.0, t_eval=[], variational=True, lyapunov_interval=1e-4, max_steps=2000)


def test_an_interval_at_the_bound_runs_and_agrees_with_the_default():
    """Invariant (the exponents do not depend on the QR interval) at the new bound itself (t_end / max_steps =
    1e-5 s): the spectrum there agrees with the default interval's."""
    fine = vd.lyapunov_exponents(vd.Params(), 0.5, t_transient=0.0, interval=1e-5, max_steps=50_000,
                                  method="dopri5")
    default = vd.lyapunov_exponents(vd.Params(), 0.5, t_transient=0.0)
    assert fine.complete and fine.times.size > 5000  # a QR step at nearly every one of the run's steps
    np.testing.assert_allclose(fine.exponents, default.exponents, rtol=1e-5, atol=1e-6)


NAMED = [
    ({"t_transient": 1e-200},
     r"^t_transient = 1e-200 is out of range \(as the transient run's t_end; 0 skips that run\): must be >= 1e-150 s"),
    ({"interval": 1e-9},
     r"^interval = 1e-09 is out of range \(as the Lyapunov run's lyapunov_interval\): must be >= 5e-07 s"),
    ({"t_transient": 1e-140 * (1 - 2**-52)},
     r"^t_end - t_transient = 2\.3\d*e-156 is out of range \(as the Lyapunov run's t_end\): must be >= 1e-150 s"),
]


def test_a_fixed_step_run_takes_any_interval_a_qr_step_at_most_each_step():
    """Behaviour: a fixed step takes t_end / fixed_step steps whatever the interval, so the budget's bound does not
    apply to it: an interval below a step gives one QR step a step (0.1 s / 1e-4 s = 1000 of them, within a
    5000-step budget whose bound t_end / max_steps would be 2e-5 s), and the spectrum is that of the default
    interval on the same fixed step."""
    fixed = {"method": "dopri5", "fixed_step": 1e-4, "max_steps": 5000}
    fine = vd.lyapunov_exponents(vd.Params(), 0.1, t_transient=0.0, interval=1e-6, **fixed)
    coarse = vd.lyapunov_exponents(vd.Params(), 0.1, t_transient=0.0, interval=0.01, **fixed)
    assert fine.complete and fine.times.size == pytest.approx(1000, abs=2)
    np.testing.assert_allclose(fine.exponents, coarse.exponents, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize(("kwargs", "message"), NAMED)
def test_lyapunov_exponents_names_the_argument_the_caller_passed(kwargs, message):
    """Behaviour (a ValueError names the parameter the caller passed): lyapunov_exponents derives two runs from
    its arguments; the core's message about the transient run's t_end names t_transient, the one about the
    window's QR interval names interval (before: "t_end = 1e-200", "lyapunov_interval = 1e-09", which the caller
    never passed)."""
    t_end = 1e-140 if kwargs.get("t_transient", 0.0) > 1e-150 else 1.0
    with pytest.raises(ValueError, match=message):
        vd.lyapunov_exponents(vd.Params(), t_end, **kwargs)


DERIVED = [
    dict(t_end=1e10),  # the default t_transient = 5e9 s is beyond the transient run's bound
    dict(t_end=1e10, t_transient=1.0),
    dict(t_end=3e9, t_transient=1e9),  # k0's bound over the transient's span
    dict(t_end=1.0, interval=1e-12),
    dict(t_end=2.0, t_transient=1.0, interval=1e-12),
    dict(t_end=2.0, t_transient=1.0, max_step=5e-324),
    dict(t_end=1e-140, t_transient=1e-200),
]


@pytest.mark.parametrize("kwargs", DERIVED, ids=[str(k) for k in DERIVED])
def test_messages_about_the_derived_runs_name_only_what_the_caller_wrote(kwargs):
    """Behaviour (messages name what the caller wrote): every message about the two runs lyapunov_exponents derives
    blames an argument the caller passed (or t_end, whose half is the default transient), and writes the runs' spans
    in the caller's arguments: lyapunov_exponents(Params(), 1e10) blamed "t_transient = 5e9", never passed."""
    with pytest.raises(ValueError) as e:
        vd.lyapunov_exponents(vd.Params(), **kwargs)
    text = str(e.value)
    assert text.split(" = ")[0] in {*kwargs, "t_end - t_transient", "k0"}, text
    assert "lyapunov_interval =" not in text, text
    assert "t_transient" in kwargs or not re.search(r"t_transient = \d", text), text  # no value never passed
    for value in re.findall(r"\bt_end = ([^ ;:,)]+)", text):  # a bare t_end is the caller's own
        assert float(value) == kwargs["t_end"], text


def test_other_messages_of_the_derived_runs_are_unchanged():
    """Behaviour: only the derived names are renamed; a solver option's message reads as simulate's."""
    with pytest.raises(ValueError, match=r"^rtol = 1\.0 is out of range: must be <= 0\.001"):
        vd.lyapunov_exponents(ORBIT_PARAMS, 1.0, rtol=1.0)


@pytest.mark.parametrize(("args", "name", "error"), [
    (([0.1, 0.2, 0.3], np.ones((3, 4)), "a"), "t_from", TypeError),
    (([0.1, 0.2, 0.3], np.ones((3, 4)), float("nan")), "t_from", ValueError),
    (([0.1, 0.2, 0.3], np.ones((3, 4)), True), "t_from", TypeError),
    (([0.1, 0.2], np.ones((3, 4)), 0.0), "trace", ValueError),
    (([0.1, 0.2, 0.3], [[1.0, 0.0, 0.0, 0.0]] * 2, 0.0), "trace", ValueError),
    (([0.1, 0.2, 0.3], np.ones((3, 3)), 0.0), "trace", ValueError),
    (([0.1, 0.2, 0.3], "abc", 0.0), "trace", TypeError),
    (([0.1, 0.1, 0.3], np.ones((3, 4)), 0.0), "times", ValueError),
    (([0.3, 0.2, 0.1], np.ones((3, 4)), 0.0), "times", ValueError),
    (([0.1, float("inf"), 0.3], np.ones((3, 4)), 0.0), "times", ValueError),
    ((np.ones((3, 1)), np.ones((3, 4)), 0.0), "times", ValueError),
])
def test_largest_over_refuses_malformed_traces_naming_the_argument(args, name, error):
    """Behaviour (the one rule: a value of the wrong type is a TypeError, of the right type out of range a
    ValueError, each naming the argument): a str t_from read as NaN, a trace of the wrong length failed inside
    numpy's broadcasting and repeated times divided by zero (NaN with a RuntimeWarning)."""
    form = "has type" if error is TypeError else "is out of range"
    with pytest.raises(error, match=rf"(?s)^{name} = .* {form}.*: must be"):
        largest_over(*args)


def test_largest_over_takes_lists_and_reads_a_linear_growth_exactly():
    """Analytic: sums growing as 2 t give the exponent 2 over any window, with zero spread; lists are arrays."""
    times = [0.5, 1.0, 1.5, 2.0, 2.5]
    trace = [[2.0 - 0.5 / t, 0.0, 0.0, float("-inf")] for t in times]  # sums 2 t - 0.5
    lam, spread = largest_over(times, trace, 1.0)
    assert lam == pytest.approx(2.0, rel=1e-14) and spread == pytest.approx(0.0, abs=1e-13)


def test_a_long_interval_neither_overflows_nor_loses_the_smaller_exponents():
    """Invariant (Benettin's sums are additive: the exponents do not depend on when the QR steps fall) for an
    interval longer than the run: the frame is re-orthonormalised as soon as Phi has stretched by 1e8, so
    interval = 1e300 gives the default interval's spectrum on the periodic orbit (to 1e-6), and finite exponents
    on the paper's chaotic scene over 300 s (before: NaN exponents there, and a SolverError over 800 s once Phi
    overflowed)."""
    y0 = vd.simulate(ORBIT_PARAMS, 15.0, t_eval=[]).y_end
    kw = {"y0": y0, "t_transient": 0.0, "method": "dopri5"}
    long = vd.lyapunov_exponents(ORBIT_PARAMS, 200.0, interval=1e300, **kw)
    default = vd.lyapunov_exponents(ORBIT_PARAMS, 200.0, **kw)
    assert long.exponents[3] == default.exponents[3] == -np.inf  # the orbit sticks
    np.testing.assert_allclose(long.exponents[:3], default.exponents[:3], rtol=1e-6, atol=1e-6)
    assert long.times.size > 2  # QR steps the stretch asked for, not only the final one
    chaotic = vd.lyapunov_exponents(vd.Params(), 300.0, t_transient=0.0, interval=1e300)
    assert np.all(np.isfinite(chaotic.exponents)) and not np.isnan(chaotic.trace).any()
    # the paper's impact scene is chaotic: another QR schedule is another rounding of the trajectory, so the two
    # estimates agree within the convergence their traces show (measured: 1.21 and 1.26 1/s, spreads 0.02, 0.16)
    reference = vd.lyapunov_exponents(vd.Params(), 300.0, t_transient=0.0)
    assert abs(chaotic.largest - reference.largest) <= 2.0 * max(chaotic.spread, reference.spread)
