"""simulate(): the result's invariants, sampling, the event log, energy, and typed errors."""

import threading

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.core.simulation import EVENT_KINDS, SLIP_BACKWARD, SLIP_FORWARD, STICK


@pytest.fixture(scope="module")
def paper_run():
    """30 s of the paper's case: self-excitation builds up and the striker starts hitting the bit."""
    return vd.simulate(vd.Params(), t_end=30.0, energy=True)


def test_result_arrays_are_consistent(paper_run):
    r = paper_run
    n = r.t.size
    assert n == 30001 and r.t[0] == 0.0 and r.t[-1] == 30.0  # default 1 ms sampling
    for a in (r.x1, r.x2, r.v1, r.v2, r.x_abs, r.friction, r.contact_force, r.mode, r.contact):
        assert a.shape == (n,)
        assert np.all(np.isfinite(a))
    np.testing.assert_allclose(r.x_abs, r.x1 + r.params.v * r.t, rtol=0, atol=1e-12)
    assert np.all(r.contact_force >= 0.0)  # eq 6 is never tensile
    assert np.all(r.contact_force[~r.contact] == 0.0)
    assert np.all(r.bit_velocity[r.mode == STICK] == 0.0)
    np.testing.assert_array_equal(r.y_end, r.y[-1])


def test_friction_obeys_eq_3(paper_run):
    r, p = paper_run, paper_run.params
    normal = p.m1 * p.g + r.contact_force  # normal-force reading of eq 4
    slip = r.mode == SLIP_FORWARD
    u = r.bit_velocity[slip]
    shape = 1 - u / p.v_cr + u**3 / (3 * p.v_cr**3)
    np.testing.assert_allclose(r.friction[slip], p.mu * normal[slip] * shape, rtol=1e-12)
    stick = r.mode == STICK
    assert np.all(np.abs(r.friction[stick]) <= p.mu * normal[stick] * (1 + 1e-9))


def test_event_log_is_columnar_and_ordered(paper_run):
    ev = paper_run.events
    assert len(ev) > 10
    assert set(ev.kind) <= set(EVENT_KINDS)
    assert ev.state.shape == (len(ev), 4)
    assert np.all(np.diff(ev.t) >= 0)
    on, off = ev.of_kind("contact_on"), ev.of_kind("contact_off")
    assert on.size > 5 and abs(on.size - off.size) <= 1
    assert np.all(off[: on.size] >= on[: off.size])  # contacts alternate on, off
    assert paper_run.stats["events"] == len(ev)


def test_energy_balance_closes(paper_run):
    e = paper_run.energy_end
    assert e["drive_work"] > 0 and e["friction_dissipation"] > 0 and e["damper_dissipation"] > 0
    assert abs(e["residual"]) < 1e-6 * e["drive_work"]
    assert paper_run.energy["residual"].shape == paper_run.t.shape


def test_settings_record_every_approximation(paper_run):
    s = paper_run.settings
    assert s["method"] == "verner" and s["rtol"] == 1e-8 and s["atol"] == 1e-10  # method="auto" by default
    assert s["detect_grazing"] and s["contact_guards"] and s["smoothing"] is None


def test_events_only_run_matches_sampled_run(paper_run):
    r = vd.simulate(vd.Params(), t_end=30.0, t_eval=[], energy=True)
    assert r.t.size == 0
    np.testing.assert_array_equal(r.events.t, paper_run.events.t)  # sampling never changes the trajectory
    np.testing.assert_array_equal(r.y_end, paper_run.y_end)


def test_no_impact_has_no_contact_events():
    r = vd.simulate(vd.Params(impact=False), t_end=30.0, t_eval=[])
    assert "contact_on" not in set(r.events.kind)
    assert r.stats["time_touching"] == 0.0
    assert not r.settings["contact_guards"]


def test_adams_agrees_with_bdf_on_a_short_run():
    p = vd.Params(gap=0.025)
    y0 = [0.0, -0.06, 0.0, 0.0]  # a launched striker reaches the gap in the first cycle
    a = vd.simulate(p, t_end=2.0, y0=y0, t_eval=np.linspace(0, 2, 201), rtol=1e-10, atol=1e-12)
    b = vd.simulate(p, t_end=2.0, y0=y0, t_eval=np.linspace(0, 2, 201), rtol=1e-10, atol=1e-12, method="adams")
    np.testing.assert_array_equal(a.events.kind, b.events.kind)
    np.testing.assert_allclose(a.y, b.y, atol=1e-6)


@pytest.mark.parametrize(
    "kwargs,fragment",
    [
        (dict(t_end=0.0), "t_end"),
        (dict(t_end=-1.0), "t_end"),
        (dict(t_end=float("nan")), "t_end"),
        (dict(rtol=0.0), "rtol"),
        (dict(atol=-1e-9), "atol"),
        (dict(method="rk45"), "method"),
        (dict(t_eval=[0.0, 0.5, 0.2]), "t_eval"),
        (dict(t_eval=[0.0, 2.0]), "t_eval"),
        (dict(t_eval=[-0.1, 0.5]), "t_eval"),
        (dict(y0=[0.0, 0.0, 0.0]), "y0"),
        (dict(y0=[0.0, np.nan, 0.0, 0.0]), "y0"),
        (dict(max_step=-1.0), "max_step"),
    ],
)
def test_bad_arguments_raise_value_error(kwargs, fragment):
    args = dict(t_end=1.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=fragment):
        vd.simulate(**args)


def test_budget_error_is_typed_with_time_and_mode():
    with pytest.raises(vd.BudgetError) as e:
        vd.simulate(vd.Params(), t_end=10.0, max_steps=50)
    assert e.value.t > 0 and "/" in e.value.mode
    assert isinstance(e.value, vd.IntegrationError) and isinstance(e.value, RuntimeError)


@pytest.mark.parametrize("method, call, flag", [("bdf", "CVode", "CV_FIRST_RHSFUNC_ERR"),
                                                ("auto", "ERKStepEvolve", "ARK_RHSFUNC_FAIL")])
def test_solver_failure_is_a_typed_solver_error(method, call, flag):
    # A state so large that the spring force overflows: the right-hand side refuses it, the solver gives up.
    with pytest.raises(vd.SolverError) as e:
        vd.simulate(vd.Params(), t_end=1.0, y0=[1e306, 0.0, 0.0, 0.0], method=method)
    assert e.value.call == call and e.value.flag == flag
    assert e.value.mode == "slip_forward/free" and e.value.t == 0.0
    assert "t = 0" in str(e.value)


@pytest.mark.parametrize("method", ["bdf", "auto"])
def test_stiff_contact_tends_to_the_rigid_elastic_impact_at_flat_cost(method):
    # Fact: as k0 grows with c0 fixed, the contact's damping ratio c0 / (2 sqrt(k0 m2)) -> 0, so a blow tends
    # to an elastic impact: the striker leaves with its arrival speed reversed. The blow lasts pi sqrt(m2/k0)
    # (3e-8 s at 1e18 N/m) and the error control resolves it in a few steps, so the cost stays flat in k0.
    runs = {k0: vd.simulate(vd.Params(k0=k0, gap=0.025), t_end=1.0, y0=[0.0, -0.06, 0.0, 0.0], t_eval=[],
                            method=method, rtol=1e-10, atol=1e-12) for k0 in (1e12, 1e18)}
    for k0, r in runs.items():
        ev = r.events
        assert list(ev.kind[:2]) == ["contact_on", "contact_off"]
        v_in, v_out = ev.state[0, 3], ev.state[1, 3]
        assert v_in > 0 and abs(v_out / v_in + 1.0) < 1e-4, (k0, v_in, v_out)
    assert runs[1e18].stats["steps"] < 1.5 * runs[1e12].stats["steps"]


def test_contact_too_stiff_for_double_precision_time_is_rejected_naming_k0():
    # pi sqrt(m2/k0) = 3e-14 s at k0 = 1e30: below what double-precision time resolves over the run (an
    # explicit pair would return rebounds with restitution above 1); the valid bound scales with t_end.
    with pytest.raises(ValueError, match=r"^k0 = 1e\+30 is out of range: .* must be <= "):
        vd.simulate(vd.Params(k0=1e30), t_end=1.0)
    vd.simulate(vd.Params(k0=1e18), t_end=0.01, t_eval=[])  # 3e-8 s blows over 0.01 s: fine


def test_stable_sliding_converges_to_its_equilibrium_without_solver_error():
    # beta = 0.1 with k2 kept: the friction slope cannot destabilise steady sliding, so the motion decays to
    # the equilibrium x1 = x2 = -F_r(v)/k1 (eq 5 at rest relative to the drive). Near it the guard extremum
    # functions are differences of nearly equal forces and hit exactly zero; the run must still go through.
    p = vd.Params(gap=0.01).with_ratios(beta=0.1)
    assert vd.natural_frequencies(p).sliding_growth_rate[0] < 0
    r = vd.simulate(p, t_end=80.0, t_eval=[])
    u = p.v / p.v_cr
    x_eq = -p.static_friction * (1 - u + u**3 / 3) / p.k1
    np.testing.assert_allclose(r.y_end[:2], [x_eq, x_eq], rtol=1e-6)
    assert abs(r.y_end[2]) < 1e-9 and len(r.events) == 0


SCENES = [
    ("paper", vd.Params()),
    ("beta0.6_ratio0.75", vd.Params().with_ratios(beta=0.6, frequency_ratio=0.75)),  # a picosecond reversal
    ("beta1.3_ratio0.75", vd.Params().with_ratios(beta=1.3, frequency_ratio=0.75)),
    ("beta0.1_k2", vd.Params().with_ratios(beta=0.1)),
    ("literal", vd.Params(added_friction="literal", gap=0.01)),
    ("vcr3_no_impact", vd.Params(impact=False, v_cr=3.0)),  # backward slides every cycle
]


@pytest.mark.parametrize("name,p", SCENES, ids=[n for n, _ in SCENES])
def test_modes_are_consistent_with_the_state(name, p):
    # Invariant of the hybrid state: forward slip has x' >= 0, backward slip x' <= 0, stick x' == 0 with the
    # applied force within the static threshold; contact carries a compressive force only.
    r = vd.simulate(p, t_end=40.0)
    u = r.v1 + p.v
    tol = 1e-8
    assert np.all(u[r.mode == SLIP_FORWARD] >= -tol)
    assert np.all(u[r.mode == SLIP_BACKWARD] <= tol)
    stick = r.mode == STICK
    assert np.all(r.v1[stick] == -p.v)
    normal = p.m1 * p.g + (r.contact_force if p.added_friction == "normal_force" else 0.0 * r.t)
    assert np.all(np.abs(r.friction[stick]) <= p.mu * normal[stick] * (1 + 1e-9) + 1e-6)
    kinds = list(r.events.kind)
    assert len(kinds) == r.stats["events"]


@pytest.mark.parametrize("m2, gap", [(142.30769230769232, 0.01625), (144.23076923076923, 0.0175)])
def test_tangent_stops_found_by_a_sweep_do_not_loop_at_constant_time(m2, gap):
    # Two points of a 1000-point sweep where Dormand-Prince (then the default) spent its 5-million-step budget at a
    # constant t: (1) a slide starting at u = 0 read one ulp of interpolation below zero as a stop; (2) a stop
    # whose force would exceed the threshold within the look-ahead window restarted a slide that was still
    # decelerating. Fact: the runs of both explicit pairs (Verner: the default now) finish in a normal number of
    # steps and agree with BDF on the cycle frequency.
    p = vd.Params(m2=m2, gap=gap)
    t_eval = 30.0 + 0.002 * np.arange(15001)
    rb = vd.simulate(p, t_end=60.0, t_eval=t_eval, method="bdf")
    for method in ("dopri5", "verner"):
        r = vd.simulate(p, t_end=60.0, t_eval=t_eval, max_steps=200_000, method=method)
        assert r.stats["steps"] < 100_000
        assert vd.summarize(r).frequency == pytest.approx(vd.summarize(rb).frequency, rel=1e-3)


@pytest.mark.parametrize("method", ["bdf", "adams", "dopri5", "verner", "fehlberg8"])
def test_settings_carry_the_event_reintegration_the_core_decided(method):
    # Fact: only the explicit pairs re-step to their events (CVODE's BDF and Adams keep their own interpolant, of
    # the method's order), and only when reintegrate_events asks; settings read the core's decision.
    for asked in (True, False):
        r = vd.simulate(vd.Params(), t_end=0.05, t_eval=[], method=method, reintegrate_events=asked)
        assert r.settings["reintegrate_events"] is (asked and method in ("dopri5", "verner", "fehlberg8"))
        assert r._core_solution.reintegrate_events is r.settings["reintegrate_events"]


@pytest.mark.parametrize("params, kwargs, tracked", [
    (vd.Params(), {}, True),
    (vd.Params(), dict(detect_grazing=False), False),
    (vd.Params(), dict(event_location="step_end", method="dopri5"), False),  # no root search: nothing to track
    (vd.Params(), dict(friction="regularised", epsilon=1e-3), True),  # the contact guards remain
    (vd.Params(impact=False), dict(friction="regularised", epsilon=1e-3), False),  # no guard at all
    (vd.Params(), dict(friction="sign", method="dopri5", fixed_step=1e-4), False),
])
def test_settings_carry_the_grazing_detection_the_core_decided(params, kwargs, tracked):
    # Fact: the extremum companions exist only where guards are located by the root search.
    r = vd.simulate(params, t_end=0.05, t_eval=[], **kwargs)
    assert r.settings["detect_grazing"] is tracked


def test_settings_name_why_the_run_ended():
    # Fact: a finished run reached t_end; each early stop's result names the stop that ended it.
    assert vd.simulate(vd.Params(), t_end=0.05, t_eval=[]).settings["stop_reason"] == "reached_t_end"
    cancelled = threading.Event()
    cancelled.set()
    with pytest.raises(vd.Interrupted) as stop:
        vd.simulate(vd.Params(), t_end=10.0, t_eval=[], cancel=cancelled)
    assert stop.value.result.settings["stop_reason"] == "interrupted"
    with pytest.raises(vd.BudgetError) as budget:
        vd.simulate(vd.Params(), t_end=10.0, t_eval=[], max_steps=50)
    assert budget.value.result.settings["stop_reason"] == "budget"
    with pytest.raises(vd.SolverError) as failure:
        vd.simulate(vd.Params(), t_end=1.0, y0=[1e306, 0.0, 0.0, 0.0], method="dopri5")
    assert failure.value.result.settings["stop_reason"] == "solver_failure"
    assert failure.value.result.settings["stopped"].startswith("SolverError: ")
