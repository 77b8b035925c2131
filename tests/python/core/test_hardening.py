"""Issue 10's failures, each pinned: interrupts, nothing lost, bounded memory, the energy account with a damped
contact, auto's choice on extreme scenes, strict named input checks, and results that pickle and stay read-only.
"""

import copy
import math
import pickle
import signal
import subprocess
import sys
import threading
import tracemalloc
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill import _core
from vibrodrill._support import checks
from vibrodrill.analysis.lyapunov import largest_over
from vibrodrill.core import simulation
from vibrodrill.core.options import (
    MAX_SAMPLES,
    STEP_FLOOR,
    STEPS_PER_SECOND,
    SolverOptions,
    blow_speed,
    choose_method,
)
from vibrodrill.core.simulation import DEFAULT_SAMPLE_INTERVAL, ENERGY_COLUMNS

#: The launched striker of the C++ reference problems: it reaches the gap in the first cycle, so a short run
#: already has contacts.
LAUNCH = dict(y0=[0.0, -0.06, 0.0, 0.0])
LAUNCHED = vd.Params(gap=0.025)
#: An events-only run that would take about a minute of wall time: only an interrupt ends it early.
ENDLESS = dict(t_end=1e5, t_eval=[])


# ---------------------------------------------------------------------------------------------------- interrupts


class _Polls:
    """A ``cancel`` object that says (``reached``) when the run has polled it ``n`` times, and stops the run only
    once ``then`` is set. What a test does at the run's n-th poll happens inside the run, after at least 8 n solver
    returns (the core reads the clock every 8), however loaded the machine: no sleep decides it."""

    def __init__(self, n: int, then: threading.Event | None = None) -> None:
        self.n, self.count, self.then = n, 0, then
        self.reached = threading.Event()

    def is_set(self) -> bool:
        self.count += 1
        if self.count == self.n:
            self.reached.set()
        return self.then is not None and self.then.is_set()


def _signal_at(polls: _Polls, signum: int) -> threading.Thread:
    """A thread that sends ``signum`` to the main thread once the run has polled ``polls.n`` times."""
    main = threading.main_thread().ident

    def fire() -> None:
        if polls.reached.wait(60.0):  # a hang guard only
            signal.pthread_kill(main, signum)

    thread = threading.Thread(target=fire, daemon=True)
    thread.start()
    return thread


@pytest.fixture(scope="module")
def near_a_blow() -> np.ndarray:
    """The state 0.1 ms before the first blow of the paper's run from rest: a run launched there has events
    within its first few steps (dopri5 at its 1st, BDF by its 16th), so one stopped at its 3rd poll has some."""
    first = vd.simulate(t_end=30.0, t_eval=[]).events
    t_blow = float(first.t[first.kind == "contact_on"][0])
    return vd.simulate(t_end=t_blow - 1e-4, t_eval=[]).y_end


@pytest.mark.parametrize("method", ["dopri5", "bdf"])
def test_sigint_stops_a_running_simulate_early_with_its_result(sigint_raises, method, near_a_blow):
    # Regression: Ctrl-C must not be ignored for the whole run (46 s of a t_end = 1e5 run), nor the result lost.
    # The signal goes once the run has polled three times, so it always arrives inside simulate.
    fallback = threading.Event()  # ends the run after 10 s should the signal be ignored: a failure, not a hang
    threading.Timer(10.0, fallback.set).start()
    polls = _Polls(3, fallback)
    thread = _signal_at(polls, signal.SIGINT)
    with pytest.raises(vd.Interrupted) as info:
        vd.simulate(method=method, cancel=polls, energy=True, y0=near_a_blow, **ENDLESS)
    fallback.set()
    thread.join()
    e = info.value
    # No wall-clock assertion (shared machines): the latency is measured by bench/interrupt_latency.py. That the
    # run stopped at the signal, not at the 10-s fallback, is what the cause says.
    assert isinstance(e, KeyboardInterrupt) and not isinstance(e, vd.IntegrationError)
    assert isinstance(e.__cause__, KeyboardInterrupt)  # the handler's own exception
    assert vd.Interrupted is simulation.Interrupted is _core.Interrupted
    r = e.result
    assert isinstance(r, vd.Result) and 0 < r.settings["t_end"] == e.t < r.settings["t_requested"] == 1e5
    assert r.settings["stopped"].startswith("Interrupted: interrupted at t = ")
    assert len(r.events) == r.stats["events"] > 0 and r.events.t[-1] <= e.t
    assert r.stats["steps"] > 0 and np.all(np.isfinite(r.y_end))
    assert abs(r.energy_end["residual"]) < 1e-6 * r.energy_end["drive_work"]  # the account holds at the stop


def test_ctrl_c_during_a_run_that_would_then_hit_its_budget_ends_with_interrupted():
    # Regression (FINDINGS N11): the run went on to its step budget after the signal, and the pending
    # KeyboardInterrupt fired while the interpreter printed the BudgetError: a CPython object dump, "lost
    # sys.stderr". The budget of this run (4e6 steps) runs out about 3.5 s of CPU after it starts; the signal ends
    # it first. The child says "ready" from the run's own first cancellation poll, so the signal always arrives
    # inside simulate, however loaded the machine (a "ready" printed before the call let a slow child take the
    # signal in Python code, before the run).
    child = ("import vibrodrill as vd\n"
             "class Ready:\n"
             "    said = False\n"
             "    def is_set(self):\n"
             "        if not self.said:\n"
             "            print('ready', flush=True)\n"
             "            self.said = True\n"
             "        return False\n"
             "vd.simulate(t_end=1e5, t_eval=[], max_steps=4_000_000, cancel=Ready())\n")
    proc = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
        proc.send_signal(signal.SIGINT)  # inside simulate (at this poll or the next), long before its budget
        _, err = proc.communicate(timeout=60.0)  # a hang guard only
    finally:
        proc.kill()
    assert proc.returncode != 0
    last = err.strip().splitlines()[-1]
    assert "Interrupted: interrupted at t = " in last  # the traceback ends with the Interrupted
    assert "object address" not in err and "lost sys.stderr" not in err and "BudgetError" not in err


def test_a_signal_handler_that_does_not_raise_lets_the_run_go_on():
    # The hook runs the handlers; only an exception from one stops the run. The signal goes at the run's second
    # poll, so it arrives while the run goes on.
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signal handlers can only be installed from the main thread")
    calls = []
    previous = signal.signal(signal.SIGUSR1, lambda *_: calls.append(1))
    try:
        polls = _Polls(2)
        thread = _signal_at(polls, signal.SIGUSR1)
        r = vd.simulate(t_end=400.0, t_eval=[], cancel=polls)  # about 0.2 s of wall time: many polls
        thread.join()
    finally:
        signal.signal(signal.SIGUSR1, previous)
    assert polls.count > 2 and calls == [1] and r.settings["t_end"] == 400.0 and r.settings["stopped"] is None


def test_cancel_stops_a_run_in_a_worker_thread_early_with_its_result(near_a_blow):
    # Signal handlers run only in the main thread; a worker's run is stopped through `cancel` (a threading.Event),
    # set here once the run has polled three times.
    cancel, out = threading.Event(), {}
    polls = _Polls(3, cancel)

    def worker() -> None:
        try:
            vd.simulate(cancel=polls, y0=near_a_blow, **ENDLESS)
        except vd.Interrupted as e:
            out["e"] = e

    thread = threading.Thread(target=worker)
    thread.start()
    assert polls.reached.wait(60.0)
    cancel.set()
    thread.join(60.0)  # a hang guard only: the run would otherwise take about a minute
    assert not thread.is_alive() and "e" in out
    r = out["e"].result
    assert r.settings["stopped"].startswith("Interrupted") and 0 < r.settings["t_end"] < 1e5
    assert len(r.events) > 0


def test_cancel_set_before_the_run_stops_it_at_once_and_bad_cancel_objects_are_refused():
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(vd.Interrupted) as e:
        vd.simulate(cancel=cancel, **ENDLESS)
    assert e.value.result.settings["t_end"] < 1.0
    with pytest.raises(TypeError, match=r"^cancel = .* must have an is_set\(\) method"):
        vd.simulate(t_end=0.1, t_eval=[], cancel=object())

    class Broken:
        def is_set(self) -> bool:
            raise RuntimeError("the cancel flag broke")

    with pytest.raises(RuntimeError, match="the cancel flag broke"):  # re-raised as it was, not swallowed
        vd.simulate(t_end=100.0, t_eval=[], cancel=Broken())


def test_a_run_in_a_thread_leaves_the_gil_free_while_it_integrates():
    # Load-independent half of the parallelism promise: the polls take the GIL for microseconds, so the main
    # thread keeps running Python all through a worker's run (with a cancel object, which the worker polls).
    cancel = threading.Event()
    worker = threading.Thread(target=lambda: vd.simulate(t_end=600.0, t_eval=[], cancel=cancel))
    spins = 0
    worker.start()
    while worker.is_alive():
        spins += 1
    worker.join()
    assert spins > 10_000


# --------------------------------------------------------------------------------------------------- nothing lost


def test_a_budget_error_carries_the_run_up_to_its_last_settled_time():
    # Regression: a BudgetError discarded everything computed before it.
    with pytest.raises(vd.BudgetError) as info:
        vd.simulate(t_end=10.0, max_steps=1000, energy=True)
    e = info.value
    r = e.result
    stop = r.settings["t_end"]
    assert 0 < stop <= e.t < 10.0 and r.settings["t_requested"] == 10.0
    assert r.settings["stopped"].startswith("BudgetError: step budget max_steps = 1000 exhausted")
    assert r.t.size == math.floor(stop / DEFAULT_SAMPLE_INTERVAL) + 1 and r.t[-1] <= stop  # samples so far
    assert r.stats["steps"] >= 1000 and r.settings["max_steps"] == 1000
    np.testing.assert_array_equal(r.t, vd.simulate(t_end=10.0).t[: r.t.size])  # the same samples, not re-run
    assert abs(r.energy_end["residual"]) < 1e-6 * r.energy_end["drive_work"]


def test_a_solver_error_carries_its_result_and_a_finite_time():
    with pytest.raises(vd.SolverError) as info:
        vd.simulate(t_end=1.0, y0=[1e306, 0.0, 0.0, 0.0], method="dopri5")
    e = info.value
    assert e.t == 0.0 and e.result.settings["t_end"] == 0.0 and e.result.t.tolist() == [0.0]
    assert e.result.settings["stopped"].startswith("SolverError: ERKStepEvolve failed")


@pytest.mark.parametrize("kwargs", [dict(params=vd.Params(v_cr=1e-12)), dict(y0=[1e150, 0.0, 0.0, 0.0])],
                         ids=["v_cr=1e-12", "y0=1e150"])
def test_an_overflow_says_which_component_became_non_finite_and_what_to_do(kwargs):
    # It read only "the right-hand side failed in a recoverable manner, but no recovery is possible" (FINDINGS N9).
    with pytest.raises(vd.SolverError, match=r"the derivative of the state became non-finite \(x1'' = -?inf at t = "
                       r".* s\): the scene is unstable, or too stiff for this method .*try method = 'bdf'"):
        vd.simulate(t_end=1.0, t_eval=[], method="dopri5", **kwargs)


def test_the_default_step_budget_scales_with_the_run_and_max_steps_overrides_it():
    for t_end in (0.5, 100.0):
        r = vd.simulate(t_end=t_end, t_eval=[])
        assert r.settings["max_steps"] == max(STEP_FLOOR, math.ceil(STEPS_PER_SECOND * t_end))
    assert vd.simulate(t_end=1.0, t_eval=[], max_steps=10**6 + 7).settings["max_steps"] == 10**6 + 7
    assert SolverOptions().max_steps is None
    with pytest.raises(ValueError, match=r"^max_steps = 0 is out of range: must be >= 1$"):
        SolverOptions(max_steps=0)


@pytest.mark.parametrize("method", ["bdf", "adams", "dopri5", "verner"])
def test_the_paper_case_at_rtol_1e_12_fits_the_allowance_with_a_wide_margin(method):
    r = vd.simulate(vd.Params(), t_end=60.0, t_eval=[], method=method, rtol=1e-12, atol=1e-14)
    assert r.stats["steps"] * 10 < r.settings["max_steps"] == STEPS_PER_SECOND * 60


# ------------------------------------------------------------------------------------------------- bounded memory


@pytest.mark.parametrize("t_end", [1e15, 1e300])
def test_a_default_grid_too_large_is_refused_before_anything_is_allocated(t_end):
    # Regression: numpy was asked for exabytes (1e15) or failed naming nothing (1e300).
    tracemalloc.start()
    try:
        with pytest.raises(ValueError) as e:
            vd.simulate(t_end=t_end)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    msg = str(e.value)
    assert msg.startswith(f"t_end = {t_end!r} is out of range: sampled every DEFAULT_SAMPLE_INTERVAL = 0.001 s")
    assert "samples, which would take" in msg and f"must give at most max_samples = {MAX_SAMPLES}" in msg
    assert "t_end <= 33554.4 s" in msg
    assert peak < 1e6


def test_t_eval_above_max_samples_is_refused_naming_the_count_and_the_memory():
    ok = vd.simulate(t_end=1.0, max_samples=1001)  # 1001 samples of the default grid: the limit itself
    assert ok.t.size == 1001
    with pytest.raises(ValueError, match=r"^t_end = 1.001 is out of range: .* 1002 samples, which would take 74.1 kB "
                                         r"\(74 bytes each\); must give at most max_samples = 1001"):
        vd.simulate(t_end=1.001, max_samples=1001)
    with pytest.raises(ValueError, match=r"^t_eval = <1002 times> is out of range: 1002 samples, which would take "
                                         r"138 kB \(138 bytes each\)"):  # with the energy columns
        vd.simulate(t_end=1.0, t_eval=np.linspace(0, 1, 1002), max_samples=1001, energy=True)
    assert _core.sample_bytes(MAX_SAMPLES, SolverOptions(method="bdf").to_core()) == 74 * 2**25  # 2.5 GB


def test_events_only_runs_beyond_what_double_precision_time_resolves_name_t_end():
    with pytest.raises(ValueError, match=r"^t_end = 1000000000000000.0 is out of range: must be <= 1022661422.\d* s: "
                                         r"double-precision time near t_end spaces its instants 0.222\d* s apart"):
        vd.simulate(t_end=1e15, t_eval=[])


# --------------------------------------------------------------------------------------------------- energy


ENERGY_GRID = [(c0, k0, reading) for c0 in (0.0, 1e2, 1e4, 1e6) for k0 in (1e3, 1e6, 1e9, 1e12)
               for reading in ("normal_force", "literal")]


@pytest.mark.parametrize("c0, k0, reading", ENERGY_GRID)
def test_the_energy_balance_closes_for_every_contact_law(c0, k0, reading):
    # Regression: with contact damping the residual was the contact-spring energy left at the releases (3.6e-4 of
    # the drive work at c0 = 1e4, whatever the tolerance); it is booked as contact_release now.
    p = LAUNCHED.replace(c0=c0, k0=k0, added_friction=reading)
    r = vd.simulate(p, t_end=3.0, t_eval=[], rtol=1e-10, atol=1e-12, energy=True, **LAUNCH)
    e = r.energy_end
    assert r.events.of_kind("contact_on").size >= 2
    assert abs(e["residual"]) < 1e-8 * e["drive_work"], (e["residual"] / e["drive_work"], e["contact_release"])
    assert e["contact_release"] >= -1e-12 * e["drive_work"]  # releases above the gap give energy up


#: The energy bound of docs/reliability.rst per method, at rtol 1e-10 and atol 1e-12 (the atol it needs: at the
#: default 1e-10 BDF's residual on the literal reading with c0 = 100 N s/m is 1.1e-7). Measured worst over
#: ENERGY_METHOD_GRID: BDF 9.1e-9, Adams 8.3e-10, Dormand-Prince 5.4e-11, Verner 5.1e-12, Fehlberg 3.1e-12.
ENERGY_LAW_BOUND = {"bdf": 2e-8, "adams": 1e-8, "dopri5": 1e-8, "verner": 1e-8, "fehlberg8": 1e-8}
ENERGY_METHOD_GRID = [(c0, k0, reading) for c0 in (0.0, 1e2, 1e4, 1e6) for k0 in (1e3, 9e6, 1e12)
                      for reading in ("normal_force", "literal")]


@pytest.mark.parametrize("method", sorted(ENERGY_LAW_BOUND))
def test_the_energy_bound_holds_for_every_method_at_the_atol_it_states(method):
    """Invariant (energy conservation, README decision 9): the residual stays below the stated fraction of the drive
    work at rtol 1e-10 with atol 1e-12 for every contact law and method; at the default atol BDF does not meet it,
    which is why the bound names its atol."""
    for c0, k0, reading in ENERGY_METHOD_GRID:
        p = LAUNCHED.replace(c0=c0, k0=k0, added_friction=reading)
        e = vd.simulate(p, t_end=3.0, t_eval=[], method=method, rtol=1e-10, atol=1e-12, energy=True,
                        **LAUNCH).energy_end
        assert abs(e["residual"]) < ENERGY_LAW_BOUND[method] * e["drive_work"], (method, c0, k0, reading)
    if method == "bdf":
        p = LAUNCHED.replace(c0=100.0, k0=9e6, added_friction="literal")
        e = vd.simulate(p, t_end=3.0, t_eval=[], method=method, rtol=1e-10, energy=True, **LAUNCH).energy_end
        assert abs(e["residual"]) > 1e-8 * e["drive_work"]  # the default atol 1e-10 is not enough


def test_the_released_energy_is_what_the_old_account_lost():
    p = LAUNCHED.replace(c0=1e4, k0=1e6)
    e = vd.simulate(p, t_end=3.0, t_eval=[], rtol=1e-10, atol=1e-12, energy=True, **LAUNCH).energy_end
    assert e["contact_release"] > 1e-5 * e["drive_work"]  # far above the residual that closes
    assert ENERGY_COLUMNS == ("drive_work", "friction_dissipation", "damper_dissipation", "contact_dissipation",
                              "contact_release", "external_work", "stored", "residual")


def test_the_energy_balance_closes_through_re_engagements_above_the_gap():
    # A soft, damped contact pushed by a stiff spring: after letting go above the gap the law of eq 6 turns
    # compressive again before x2 falls back to the gap; the energy it then stores again is booked back.
    p = vd.Params(k0=1e5, c0=1e3, c2=0.0, k2=1e6, gap=0.0)
    r = vd.simulate(p, t_end=2.0, y0=[0.0, 0.0, 0.0, 1.0], t_eval=[], rtol=1e-10, atol=1e-12, energy=True)
    on = r.events.kind == "contact_on"
    assert np.sum(r.events.state[on, 1] > p.gap + 1e-9) >= 2  # re-engagements above the gap
    e = r.energy_end
    assert abs(e["residual"]) < 1e-8 * e["drive_work"] and e["contact_release"] > 0


# --------------------------------------------------------------------------------------------------- auto


#: Deterministic cost in right-hand-side evaluations: a step of either method also costs its bookkeeping,
#: about 110 evaluations on this 4-state system (docs/performance.md, 5(b): BDF's step is 98x its 1.15
#: evaluations, Dormand-Prince's 17.6x its 7.4, at 13.4 ns an evaluation). Counting evaluations alone would
#: make BDF look 3.8x cheaper on the paper's case, where it is 1.5x slower.
STEP_COST = 110
AUTO_BUDGET = 100_000  # steps in 1 s: a method that needs more "cannot finish" here
SETTLED = vd.simulate(vd.Params(impact=False), t_end=40.0, t_eval=[]).y_end
AUTO_GRID = [
    ("paper", LAUNCHED, {}), ("m1=1e5", LAUNCHED.replace(m1=1e5), {}), ("m2=1e-6", LAUNCHED.replace(m2=1e-6), {}),
    ("m2=1e-3", LAUNCHED.replace(m2=1e-3), {}), ("m2=1e4", LAUNCHED.replace(m2=1e4), {}),
    ("m2=1e-6,c2=0", LAUNCHED.replace(m2=1e-6, c2=0.0), {}), ("m2=1e-2,k2=1e8", LAUNCHED.replace(m2=1e-2, k2=1e8), {}),
    ("k1=1", LAUNCHED.replace(k1=1.0), {}), ("k1=1e9", LAUNCHED.replace(k1=1e9), {}),
    ("k2=1", LAUNCHED.replace(k2=1.0), {}), ("k0=1e3", LAUNCHED.replace(k0=1e3), {}),
    ("k0=1e12", LAUNCHED.replace(k0=1e12), {}), ("c2=0", LAUNCHED.replace(c2=0.0), {}),
    ("c2=1e6", LAUNCHED.replace(c2=1e6), {}), ("c2=1e8", LAUNCHED.replace(c2=1e8), {}),
    ("c0=20x critical", LAUNCHED.replace(c0=20 * 2 * (9e6 * 100.0) ** 0.5), {}),
    ("k0=1e12,c0=1e9", LAUNCHED.replace(k0=1e12, c0=1e9), {}), ("v_cr=1e-3", LAUNCHED.replace(v_cr=1e-3), {}),
    ("v_cr=0.1", LAUNCHED.replace(v_cr=0.1), {}), ("mu=5", LAUNCHED.replace(mu=5.0), {}),
    *[(f"regularised eps={eps:g}", vd.Params(impact=False), dict(friction="regularised", epsilon=eps, y0=SETTLED))
      for eps in (1e-3, 1e-4, 1e-5, 1e-6)],
]


def _cost(p: vd.Params, method: str, kw: dict) -> tuple[float | None, str]:
    args = {**LAUNCH, **kw}
    try:
        r = vd.simulate(p, t_end=1.0, t_eval=[], method=method, max_steps=AUTO_BUDGET, **args)
    except vd.IntegrationError:
        return None, method
    return r.stats["rhs_evals"] + STEP_COST * r.stats["steps"], r.settings["method"]


@pytest.mark.parametrize("name, p, kw", AUTO_GRID, ids=[g[0] for g in AUTO_GRID])
def test_auto_finishes_whenever_bdf_or_dopri5_does_at_no_more_than_3x_the_better(name, p, kw):
    # Regression: a feather-weight striker (m2 = 1e-6) or an extreme dashpot made auto pick Dormand-Prince, which
    # spent the whole step budget in 0.07 s of simulated time.
    bdf, _ = _cost(p, "bdf", kw)
    dopri5, _ = _cost(p, "dopri5", kw)
    auto, picked = _cost(p, "auto", kw)
    finished = [c for c in (bdf, dopri5) if c is not None]
    if not finished:
        # Nothing to compare the cost with: then auto, like both methods, must stop with a typed
        # IntegrationError within the budget (any other exception fails inside _cost), not finish by luck or hang.
        assert auto is None, f"{name}: auto ({picked}) finished where neither bdf nor dopri5 did"
        return
    assert auto is not None, f"{name}: auto ({picked}) did not finish"
    assert auto <= 3 * min(finished), (name, picked, auto, bdf, dopri5)


#: Scenes whose stiffest mode is a contact: a 5-kg bit on eq 1's rising branch (v_cr = 0.065 m/s, driven at 5-60
#: m/s) launched 10 mm inside a contact of 4.7e9-4.7e11 N/m, so each blow's force multiplies the friction's slope
#: (the normal-force reading of eq 4) to rates of 1e9 1/s and more. In free flight none of them is stiff.
CONTACT_STIFF_BASE = vd.Params(m1=5.0, m2=0.7, k1=150.0, k2=1.5e7, c2=0.1, v=20.0, mu=1e-3, g=40.0, v_cr=0.065,
                               gap=1.6e-3, k0=4.7e10, c0=0.007)
CONTACT_STIFF_LAUNCH = [0.043, 0.012, -0.8, 2.05]
CONTACT_STIFF = [
    *[(f"k0={k0:g},mu={mu:g}", CONTACT_STIFF_BASE.replace(k0=k0, mu=mu)) for k0 in (4.7e9, 4.7e10, 4.7e11)
      for mu in (3e-4, 3e-3)],
    *[(f"v={v:g}", CONTACT_STIFF_BASE.replace(v=v)) for v in (5.0, 20.0, 60.0)],
    ("k2=1.5e5", CONTACT_STIFF_BASE.replace(k2=1.5e5)),
]


@pytest.mark.parametrize("name, p", CONTACT_STIFF, ids=[c[0] for c in CONTACT_STIFF])
def test_auto_finishes_where_a_contact_is_the_stiffest_mode(name, p):
    """Invariant: auto finishes whenever a method does, also where only the touching modes are stiff (every explicit
    pair stops there with x1'' = inf, BDF finishes); the reason names the touching mode."""
    assert choose_method(p.replace(impact=False))[0] == "verner", name  # not stiff in free flight
    kw = dict(t_end=0.6, y0=CONTACT_STIFF_LAUNCH, t_eval=[], max_steps=AUTO_BUDGET)
    assert vd.simulate(p, method="bdf", **kw).settings["t_end"] == 0.6
    r = vd.simulate(p, **kw)
    assert r.settings["t_end"] == 0.6 and r.settings["method"] == "bdf", name
    assert "touching at the deepest point of a blow" in r.settings["method_choice"], r.settings["method_choice"]


def test_a_launch_deep_in_the_contact_sets_the_blow_of_the_stiffness_test():
    """The blow speed of auto's stiffness test: the drive speed for a launch of no more energy, else the speed the
    launch's energy (a contact spring compressed by 10 mm at 4.7e10 N/m: 2.5 MJ) would give the striker."""
    p = CONTACT_STIFF_BASE
    assert blow_speed(p) == blow_speed(p, np.zeros(4)) == p.v
    e0 = 0.5 * (p.m1 * 0.8**2 + p.m2 * 2.05**2 + p.k1 * 0.043**2 + p.k2 * 0.031**2 + p.k0 * (0.012 - p.gap) ** 2)
    w = blow_speed(p, np.array(CONTACT_STIFF_LAUNCH))
    assert (2 * e0 / p.m2) ** 0.5 <= w < 2 * (2 * e0 / p.m2) ** 0.5  # rounded up to a power of two
    assert choose_method(p.replace(v=5.0))[0] == "verner"  # a blow at 5 m/s does not make it stiff
    assert choose_method(p.replace(v=5.0), y0=np.array(CONTACT_STIFF_LAUNCH))[0] == "bdf"


def test_auto_records_its_numbers():
    why = vd.simulate(vd.Params(m2=1e-6), t_end=0.1, t_eval=[]).settings["method_choice"]
    assert why.startswith("stiff scene: Dormand-Prince's stability step 3.3/rho = ")
    for number in ("spectral radius rho = 2.5e+08 1/s", "omega = 25", "stiffness 1.52e+05 > 3"):
        assert number in why, why
    method, why = choose_method(vd.Params(), rtol=1e-8)
    assert method == "verner" and why.startswith("non-stiff scene") and "stiffness 0.0152 <= 3" in why
    assert choose_method(vd.Params(), rtol=1e-5)[0] == "dopri5"


# ------------------------------------------------------------------------------------------ strict named checks


@pytest.mark.parametrize("kwargs, message", [
    (dict(max_steps=1e30), r"^max_steps = 1e\+30 is out of range: must be an integer that fits"),
    (dict(rtol=1.0), r"^rtol = 1.0 is out of range: must be <= 0.001 \(above it the error control"),
    (dict(atol=5e-324), r"^atol = 5e-324 is out of range: must be >= 1e-30"),
    (dict(atol=1.0), r"^atol = 1.0 is out of range: must be <= 0.001"),
    (dict(max_step=5e-324), r"^max_step = 5e-324 is out of range: must be >= 1.4\d*e-14 s for t_end = 1.0 s"),
    (dict(method="dopri5", fixed_step=2.0), r"^fixed_step = 2.0 is out of range: must be <= t_end = 1.0 s"),
    (dict(method="rk45"), r"^method = 'rk45' is out of range: must be one of \["),
    (dict(y0=np.zeros((4, 1))), r"(?s)^y0 = array\(.* is out of range: must be 4 real numbers .* shape \(4,\)$"),
    (dict(y0=[0.0] * 5), r"^y0 = \[0.0, 0.0, 0.0, 0.0, 0.0\] is out of range"),
    (dict(y0=[0.0, math.inf, 0.0, 0.0]), r"^y0\[1\] = inf is out of range: must be finite$"),
    (dict(t_eval=[[0.0, 0.5]]), r"^t_eval = \[\[0.0, 0.5\]\] is out of range: must be a one-dimensional"),
    (dict(t_eval=[0.0, math.nan]), r"^t_eval\[1\] = nan is out of range: must be finite and strictly increasing"),
    (dict(t_end=1e-300), r"^t_end = 1e-300 is out of range: must be >= 1e-150 s"),
    (dict(t_end=5e-324), r"^t_end = 5e-324 is out of range: must be >= 1e-150 s"),
    (dict(t_end=10**400), r"^t_end = 1.000e\+400 is out of range: must be finite and > 0 \(it overflows"),
])
def test_bad_input_is_a_value_error_naming_the_argument_its_value_and_the_range(kwargs, message):
    """The one rule, its range half: a value of the right type out of its range is a ValueError naming the argument,
    its value and the valid range."""
    args = dict(t_end=1.0, t_eval=[])
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        vd.simulate(**args)


@pytest.mark.parametrize("kwargs, message", [
    (dict(rtol="1e-8"), r"^rtol = '1e-8' has type str: must be a real number$"),
    (dict(rtol=1j), r"^rtol = 1j has type complex: must be a real number$"),
    (dict(t_end=None), r"^t_end = None has type NoneType: must be a real number$"),
    (dict(t_end=True), r"^t_end = True has type bool: must be a real number$"),
    (dict(energy=1), r"^energy = 1 has type int: must be True or False$"),
    (dict(energy="False"), r"^energy = 'False' has type str: must be True or False$"),
    (dict(detect_grazing=1), r"^detect_grazing = 1 has type int: must be True or False$"),
    (dict(max_steps=1.5), r"^max_steps = 1.5 has type float: must be an integer$"),
    (dict(max_events=2.7), r"^max_events = 2.7 has type float: must be an integer$"),
    (dict(max_samples=True), r"^max_samples = True has type bool: must be an integer$"),
    (dict(method=1), r"^method = 1 has type int: must be one of \["),
    (dict(y0=[True, 0, 0, 0]), r"^y0\[0\] = True has type bool: must be a real number$"),
    (dict(y0=[0.0, 0.0, np.bool_(False), 0.0]), r"^y0\[2\] = (np.)?(F|f)alse_?\)? has type bool_?: must be a real"),
    (dict(y0=[[1.0], 0, 0, 0]), r"^y0\[0\] = \[1.0\] has type list: must be a real number$"),
    (dict(y0="abcd"), r"^y0 = 'abcd' has type str: must be 4 real numbers"),
    (dict(y0=[0.0, None, 0.0, 0.0]), r"^y0\[1\] = None has type NoneType: must be a real number$"),
    (dict(t_eval=[0, True]), r"^t_eval\[1\] = True has type bool: must be a real number$"),
    (dict(t_eval="abc"), r"^t_eval = 'abc' has type str: must be a one-dimensional sequence of real"),
    (dict(t_eval=[0.0, 1j]), r"^t_eval\[1\] = 1j has type complex: must be a real number$"),
    (dict(t_eval=np.array([False, True])), r"(?s)^t_eval = array\(.* has type ndarray of bool: must be a one-dim"),
])
def test_a_value_of_the_wrong_type_is_a_type_error_naming_the_argument_its_value_and_its_type(kwargs, message):
    """The one rule, its type half: a str, None, a complex or a bool where a real is expected (a bool is not a
    number, also inside a list: y0 = [True, 0, 0, 0] ran with x1 = 1 m), a fraction where a count is, anything but a
    bool where a flag is, is a TypeError naming the argument (the element), its value, its type and what it must
    be; the CLI reports it in one line like a ValueError (ArgumentTypeError)."""
    args = dict(t_end=1.0, t_eval=[])
    args.update(kwargs)
    with pytest.raises(checks.ArgumentTypeError, match=message):
        vd.simulate(**args)


@pytest.mark.parametrize("call", [
    lambda: vd.lyapunov_exponents(vd.Params(), 1.0, y0=[True, 0, 0, 0]),
    lambda: vd.sweep(vd.Params(), grid={"m2": [100.0]}, t_end=1.0, y0=[True, 0, 0, 0]),
    lambda: vd.sweep(vd.Params(), grid={"m2": [100.0, True]}, t_end=1.0),
    lambda: largest_over(np.array([0.0, 1.0]), [[0.0] * 4, [0.0, 0.0, True, 0.0]], 0.0),
    lambda: largest_over([0, True], np.zeros((2, 4)), 0.0),
], ids=["lyapunov_exponents", "sweep_y0", "sweep_grid", "largest_over_trace", "largest_over_times"])
def test_a_bool_in_a_list_of_numbers_is_refused_everywhere_through_the_one_conversion(call):
    """The one rule in every entry point that takes a list of numbers: a bool among them is a TypeError naming
    its index, before anything runs (lyapunov_exponents and largest_over took [True, 0, 0, 0] as [1, 0, 0, 0])."""
    with pytest.raises(checks.ArgumentTypeError, match=r"\[\d\]\]? = True has type bool: must be a real number$"):
        call()


@pytest.mark.parametrize("name", ["y0", "t_eval"])
def test_a_masked_array_is_refused_by_name_and_a_float_array_is_not_copied(name):
    # np.asarray dropped the mask: y0 = masked_array([0, 1, 0, 0], mask=[0, 1, 0, 0]) ran with x2 = 1.0.
    masked = np.ma.masked_array([0.0, 1.0, 0.0, 0.0], mask=[0, 1, 0, 0])
    with pytest.raises(TypeError, match=rf"(?s)^{name} = masked_array\(.* has type MaskedArray: .*not a masked array"):
        vd.simulate(t_end=1.0, **{name: masked})
    plain = np.linspace(0.0, 1.0, 11)
    assert checks.to_reals(name, plain, "") is plain  # the zero-copy path for a contiguous float64 array


@pytest.mark.parametrize("value, error, message", [
    (10**400, ValueError, r"^m1 = 1.000e\+400 is out of range: must be finite and > 0 \(it overflows a double\)$"),
    (-(10**5000), ValueError, r"^m1 = -1.000e\+5000 is out of range"),
    (1e400, ValueError, r"^m1 = inf is out of range: must be finite and > 0$"),
    (np.float64("nan"), ValueError, r"^m1 = nan is out of range: must be finite and > 0$"),
    ("250", TypeError, r"^m1 = '250' has type str: must be a real number$"),
    (250 + 0j, TypeError, r"^m1 = \(250\+0j\) has type complex: must be a real number$"),
    (None, TypeError, r"^m1 = None has type NoneType: must be a real number$"),
    (True, TypeError, r"^m1 = True has type bool: must be a real number$"),
], ids=["10**400", "-10**5000", "1e400", "nan", "str", "complex", "None", "bool"])
def test_params_refuse_overflow_non_finite_and_non_real_values_naming_the_field(value, error, message):
    """The one rule on a parameter: out of range (too large for a double, not finite) is a ValueError; not a real
    number (a str, a complex, None, a bool) is a TypeError."""
    with pytest.raises(error, match=message):
        vd.Params(m1=value)


def test_a_tiny_t_end_is_a_value_error_or_a_trivial_run_never_a_solver_error():
    # Regression: t_end = 1e-300 reached SUNDIALS as "tstop is behind current t" (a SolverError).
    for t_end in (1e-150, 1e-100, 1e-20, 1e-12):
        for method in ("bdf", "adams", "dopri5", "verner"):
            r = vd.simulate(t_end=t_end, method=method, t_eval=[0.0, t_end])
            assert r.settings["t_end"] == t_end and np.all(np.isfinite(r.y_end))


def test_no_combination_of_valid_arguments_reaches_sundials_as_an_invalid_call():
    # Extreme but valid times and steps: every run either finishes or stops with a budget, never ILL_INPUT.
    for t_end in (1e-150, 1e-9, 1.0, 1e6):
        finest = 64 * 2.220446049250313e-16 * t_end
        for method, steps in (("bdf", dict(max_step=finest)), ("dopri5", dict(max_step=finest)),
                              ("dopri5", dict(fixed_step=t_end)), ("verner", dict(fixed_step=max(finest, t_end / 50))),
                              ("adams", {})):
            try:
                vd.simulate(t_end=t_end, t_eval=[0.0, t_end], method=method, max_steps=2000, **steps)
            except vd.BudgetError:
                pass
            except vd.SolverError as e:
                assert "ILL_INPUT" not in e.flag, (t_end, method, steps, str(e))


def test_functions_taking_params_refuse_other_types_with_a_type_error_naming_the_argument():
    for call in (lambda: vd.simulate("paper"), lambda: vd.simulate(vd.Params(), options={"rtol": 1e-9}),
                 lambda: choose_method(None), lambda: SolverOptions().resolve({"m1": 250.0})):
        with pytest.raises(TypeError, match=r"^(params|options) = .* must be a vibrodrill\.(Params|SolverOptions)"):
            call()


# --------------------------------------------------------------------------------------- pickling, read-only


def _summary(r: vd.Result) -> tuple:
    return (r.t.sum(), r.y.sum(), len(r.events), r.events.t.sum(), r.settings["method"], r.energy_end["residual"])


def _run_in_a_process(t_end: float) -> vd.Result:
    return vd.simulate(LAUNCHED, t_end=t_end, energy=True, **LAUNCH)


def test_results_come_back_from_a_process_pool_pickle_and_deep_copy():
    # Regression: "cannot pickle 'vibrodrill._core.Solution' object".
    with ProcessPoolExecutor(max_workers=1) as pool:
        r = pool.submit(_run_in_a_process, 1.0).result()
    here = _run_in_a_process(1.0)
    assert _summary(r) == _summary(here)
    np.testing.assert_array_equal(r.events.kind, here.events.kind)
    for other in (pickle.loads(pickle.dumps(here)), copy.deepcopy(here), r):
        np.testing.assert_array_equal(other.y, here.y)
        assert other.events.contact.dtype == bool and not other.y.flags.writeable
        assert not other.energy["stored"].flags.writeable and not other.events.t.flags.writeable
    ev = pickle.loads(pickle.dumps(here.events))
    np.testing.assert_array_equal(ev.state, here.events.state)
    with pytest.raises(vd.BudgetError) as e:
        vd.simulate(t_end=10.0, max_steps=500)
    back = pickle.loads(pickle.dumps(e.value))  # an early stop travels with its result
    assert back.t == e.value.t and back.result.settings["stopped"] == e.value.result.settings["stopped"]


def test_result_arrays_are_read_only_views_on_the_cores_buffer():
    # Regression: Result is frozen, but its arrays were writable views into the core's buffer.
    r = vd.simulate(t_end=0.5, energy=True)
    for a in (r.t, r.y, r.x1, r.v2, r.x_abs, r.friction, r.contact_force, r.mode, r.contact, r.y_end,
              r.energy["residual"], r.events.t, r.events.state, r.events.kind):
        assert not a.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            a[...] = 0
    assert r.y.base is not None and not r.y.flags.owndata  # still a view: no copy on the normal path
    mine = np.arange(3.0)  # a Result built by hand keeps the caller's array writable (it gets a view)
    ev = vd.Events(t=mine, kind=np.array(["stick"] * 3), state=np.zeros((3, 4)), mode=np.zeros(3, np.int8),
                   contact=np.zeros(3, bool), recovered=np.zeros(3, bool))
    assert mine.flags.writeable and not ev.t.flags.writeable


def test_the_default_sample_grid_never_passes_t_end():
    # Regression (adversary's N1): k * 1 ms rounds one ulp past t_end for 1,338 of the spans k/1000 s, k <= 10000
    # (1900 * 1e-3 = 1.9000000000000001), and simulate(t_end=1.9) refused its own default grid.
    from vibrodrill.core.simulation import _sample_times

    o = vd.SolverOptions(method="dopri5").to_core()
    for k in range(1, 10001):
        t_end = k / 1000
        t = _sample_times(None, t_end, o)
        assert t.size == k + 1 and t[-1] == t_end and np.all(np.diff(t) > 0), t_end
    for t_end in (0.7, 1.9, 2.3):
        r = vd.simulate(t_end=t_end)
        assert r.t[-1] == t_end and r.settings["t_end"] == t_end
