"""The methods and formulations of vd.simulate against closed-form problems (speed against accuracy)."""

import math
import warnings

import numpy as np
import pytest

import vibrodrill as vd

# 1-DOF Coulomb block (tests/reference/problems.hpp, coulomb_block()): striker decoupled, constant friction.
M1, K1, MU, G = 1.0, 100.0, 0.5, 9.81
FS = MU * M1 * G
W = math.sqrt(K1 / M1)
V = 0.5 * FS * W / K1
T_STOP = math.asin(V * K1 / (FS * W)) / W
T_STICK = (FS / K1) * math.cos(W * T_STOP) / V
BLOCK = vd.Params(m1=M1, k1=K1, k2=1e-9, m2=1.0, c2=0.0, mu=MU, g=G, v_cr=1e9, v=V, impact=False)

# Striker in free flight to the gap (free_flight(c0 = 0.1)): contact at (gap - x20)/V, Kelvin-Voigt release.
FLIGHT = vd.Params(k2=1e-9, c2=0.0, m2=100.0, k0=9e6, c0=0.1, gap=0.02)
FLIGHT_Y0 = [0.0, -0.01, 0.0, 1.0]
T_ON = 0.03
_A = 0.1 / 200.0
_WD = math.sqrt(9e6 / 100.0 - _A * _A)
T_OFF = T_ON + (math.pi - math.atan(0.1 * _WD / (9e6 - 0.1 * _A))) / _WD

ADAPTIVE = ["bdf", "adams", "dopri5", "verner", "fehlberg8"]


@pytest.mark.parametrize("method", ADAPTIVE)
def test_each_method_reproduces_coulomb_stick_and_slip_times(method):
    r = vd.simulate(BLOCK, t_end=1.0, t_eval=[], method=method, rtol=1e-10, atol=1e-12)
    stick, slip = r.events.of_kind("stick"), r.events.of_kind("slip")
    assert stick[0] == pytest.approx(T_STOP, abs=5e-9)
    assert slip[0] - stick[0] == pytest.approx(T_STICK, abs=5e-9)
    assert r.settings["method"] == method


@pytest.mark.parametrize("method", ADAPTIVE)
def test_each_method_reproduces_free_flight_contact_times(method):
    r = vd.simulate(FLIGHT, t_end=0.1, y0=FLIGHT_Y0, t_eval=[], method=method, rtol=1e-10, atol=1e-12)
    assert list(r.events.kind) == ["contact_on", "contact_off"]
    assert r.events.t[0] == pytest.approx(T_ON, abs=1e-9)
    assert r.events.t[1] == pytest.approx(T_OFF, abs=1e-8)


@pytest.mark.parametrize("method", ["bdf", "dopri5"])
def test_regularised_friction_converges_to_switched_as_epsilon_shrinks(method):
    t_end = T_STOP + T_STICK + 0.05
    exact = vd.simulate(BLOCK, t_end=t_end, t_eval=[], rtol=1e-11, atol=1e-13).y_end
    errors = []
    for eps in (1e-2, 1e-3, 1e-4):
        r = vd.simulate(BLOCK, t_end=t_end, t_eval=[], method=method, friction="regularised", epsilon=eps,
                        rtol=1e-10, atol=1e-12)
        assert len(r.events) == 0  # no bit modes
        assert r.settings["smoothing"] == "tanh(x'/epsilon)" and r.settings["epsilon"] == eps
        errors.append(np.max(np.abs(r.y_end - exact)))
    assert errors[1] < 0.3 * errors[0] and errors[2] < 0.3 * errors[1], errors


def test_step_end_event_time_error_scales_with_the_step():
    errors = []
    for h in (1e-3, 1e-4, 1e-5):
        r = vd.simulate(BLOCK, t_end=1.0, t_eval=[], method="dopri5", event_location="step_end", fixed_step=h)
        e = r.events.of_kind("stick")[0] - T_STOP
        assert 0.0 <= e <= h * (1 + 1e-9)  # switched at the first step end past the crossing
        errors.append(e)
        assert r.settings["event_location"] == "step_end" and r.settings["fixed_step"] == h
        assert r.settings["detect_grazing"] is False
    assert errors[2] < errors[0]


def test_sign_friction_fixed_step_holds_the_block_near_rest():
    h = 1e-5
    t = np.arange(0.0, 1.0, 1e-4)
    r = vd.simulate(BLOCK, t_end=1.0, t_eval=t, method="dopri5", friction="sign", fixed_step=h)
    assert len(r.events) == 0
    u = r.y[:, 2] + V
    in_stick = (t > T_STOP + 0.01) & (t < T_STOP + T_STICK - 0.01)
    assert np.max(np.abs(u[in_stick])) < 10 * h * FS / M1  # chatter of a few h Fs/m1
    assert r.settings["friction"] == "sign" and r.settings["event_location"] is None


def test_defaults_are_auto_with_exact_switching():
    # The default method is "auto" (Verner 6(5) on this non-stiff scene at rtol 1e-8, the choice recorded); everything
    # else is the exact formulation: switched friction, located events, extremum companions.
    r = vd.simulate(BLOCK, t_end=0.5, t_eval=[])
    s = r.settings
    assert (s["method"], s["friction"], s["event_location"], s["fixed_step"], s["epsilon"], s["smoothing"]) == (
        "verner", "switched", "roots", None, None, None)
    assert "non-stiff" in s["method_choice"]
    assert s["detect_grazing"] is True


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(method="rk4"), "method"),
        (dict(friction="smooth"), "friction"),
        (dict(event_location="never"), "event_location"),
        (dict(friction="regularised"), "epsilon"),
        (dict(friction="regularised", epsilon=0.0), "epsilon"),
        (dict(friction="regularised", epsilon=-1e-3), "epsilon"),
        (dict(epsilon=1e-3), "epsilon"),
        (dict(method="bdf", fixed_step=1e-4), "fixed_step"),
        (dict(method="adams", fixed_step=1e-4), "fixed_step"),
        (dict(method="dopri5", fixed_step=0.0), "fixed_step"),
        (dict(method="dopri5", fixed_step=float("nan")), "fixed_step"),
        (dict(method="dopri5", friction="sign"), "fixed_step"),
        (dict(method="bdf", friction="sign"), "fixed_step"),
        (dict(method="dopri5", friction="sign", fixed_step=1e-4, event_location="step_end"), "event_location"),
    ],
)
def test_bad_option_combinations_raise_value_error_naming_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} = .* is out of range"):
        vd.simulate(BLOCK, t_end=0.1, t_eval=[], **kwargs)


def test_auto_picks_the_cheapest_method_for_the_scene_and_records_why():
    r = vd.simulate(vd.Params(), t_end=0.5, t_eval=[], method="auto")
    assert r.settings["method"] == "verner" and "non-stiff" in r.settings["method_choice"]
    r = vd.simulate(vd.Params(), t_end=0.5, t_eval=[], method="auto", rtol=1e-5)  # at loose tolerances
    assert r.settings["method"] == "dopri5" and "non-stiff" in r.settings["method_choice"]
    r = vd.simulate(vd.Params(impact=False), t_end=0.5, t_eval=[], method="auto", friction="regularised",
                    epsilon=1e-6)
    assert r.settings["method"] == "bdf" and "epsilon" in r.settings["method_choice"]
    # Stiffness from the eigenvalues: a feather-weight striker on the paper's dashpot relaxes at c2/m2 = 2.5e8 1/s,
    # far beyond Dormand-Prince's stability; an overdamped contact (20x critical) is not stiff for it, since a
    # blow of eq 6 lets go within a few of its own fast time constants (measured: 0.6x BDF's steps).
    assert vd.simulate(vd.Params(m2=1e-6), t_end=0.2, t_eval=[], method="auto").settings["method"] == "bdf"
    overdamped_contact = vd.Params(c0=20 * 2 * (9e6 * 100.0) ** 0.5)
    assert vd.simulate(overdamped_contact, t_end=0.2, t_eval=[], method="auto").settings["method"] == "verner"
    assert vd.simulate(vd.Params(), t_end=0.2, t_eval=[], method="bdf").settings["method_choice"] is None  # pinned
    r = vd.simulate(BLOCK, t_end=0.2, t_eval=[], fixed_step=1e-4)  # a fixed step needs an explicit pair
    assert r.settings["method"] == "dopri5" and "fixed step" in r.settings["method_choice"]


def test_auto_agrees_with_bdf_at_tight_tolerance():
    # Fact: a different method, the same hybrid solution (event sequence and state, 2 s with impacts).
    p, y0 = vd.Params(gap=0.025), [0.0, -0.06, 0.0, 0.0]
    a = vd.simulate(p, t_end=2.0, y0=y0, t_eval=[], method="auto", rtol=1e-11, atol=1e-13)
    b = vd.simulate(p, t_end=2.0, y0=y0, t_eval=[], method="bdf", rtol=1e-11, atol=1e-13)
    assert list(a.events.kind) == list(b.events.kind) and len(a.events) >= 2
    np.testing.assert_allclose(a.events.t, b.events.t, atol=1e-8)
    np.testing.assert_allclose(a.y_end, b.y_end, atol=1e-6)


def test_narrow_regularisation_with_bdf_warns_unless_rtol_is_tight():
    # Measured failure (docs/performance.md, section 6): at epsilon = 1e-7 m/s BDF's answer at rtol 1e-8 is far
    # from the switched solution, at rtol 1e-10 it is within the O(epsilon) bias. The loose run must warn.
    p = vd.Params(impact=False)
    y0 = vd.simulate(p, t_end=40.0, t_eval=[]).y_end
    switched = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], rtol=1e-12, atol=1e-14)
    with pytest.warns(RuntimeWarning, match="rtol <= 1e-10"):
        loose = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method="auto", friction="regularised", epsilon=1e-7)
    assert loose.settings["method"] == "bdf"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tight = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method="bdf", friction="regularised", epsilon=1e-7,
                            rtol=1e-10, atol=1e-12)
    assert np.abs(tight.y_end - switched.y_end).max() < 1e-6



@pytest.mark.parametrize(("method", "order", "steps"), [("dopri5", 5, (4e-3, 2e-3, 1e-3)),
                                                        ("verner", 6, (1e-2, 5e-3, 2.5e-3)),
                                                        ("fehlberg8", 8, (2e-2, 1e-2, 5e-3))])
def test_each_explicit_pair_converges_at_its_order(method, order, steps):
    # Frictionless and without impact: a smooth scene with no event in 1 s, so a fixed step's end-state error is
    # the pair's alone; the steps [s] keep it above the reference's (Fehlberg 7(8) at 0.5 ms) and rounding.
    p, y0 = vd.Params(impact=False, mu=1e-12), [0.01, -0.01, 0.0, 0.0]
    ref = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method="fehlberg8", fixed_step=5e-4).y_end
    runs = [vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method=method, fixed_step=h) for h in steps]
    assert all(len(r.events) == 0 for r in runs)
    e = [np.max(np.abs(r.y_end - ref)) for r in runs]
    observed = [math.log2(e[0] / e[1]), math.log2(e[1] / e[2])]
    assert all(abs(q - order) < 0.6 for q in observed), (e, observed)
