"""Generated tests: valid runs keep the model's invariants, and bad input is refused by the argument's name.

The generators live in strategies.py and are built from the core's field tables, so a new parameter or option
joins these tests by itself. A test marked ``xfail(strict=True)`` fails on this tree today (a known fault
awaiting its fix); it turns into a failure the moment its fix lands, and then the mark is removed.
"""

from __future__ import annotations

import inspect
import math
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import event, example, given
from hypothesis import strategies as st
from strategies import (
    EXPLICIT_METHODS,
    FEW_EXAMPLES,
    INPUTS,
    PARAM_FIELDS,
    RUNS,
    SOLVER_FIELDS,
    Invalid,
    Scene,
    expected_error,
    family_cases,
    invalid_span,
    invalid_t_eval,
    invalid_values,
    invalid_y0,
    literal_names,
    params,
    scenes,
    solver_options,
)

import vibrodrill as vd
from vibrodrill.core.options import NAMES
from vibrodrill.core.simulation import ENERGY_COLUMNS, SLIP_BACKWARD, SLIP_FORWARD, STICK

# ---------------------------------------------------------------------------------------------------------------
# Valid runs

def _runs_today(o: vd.SolverOptions) -> bool:
    """False for the combinations that fail today: Verner with the variational equations
    (test_verner_with_the_variational_equations_finishes), and the high-order pairs with step-end event location,
    whose long steps notice each contact only deep inside it, so that late blows inject energy until the state
    overflows (README, "Reproducing the paper": the artefact of the paper's per-step test; Verner fails its error
    test on a generated scene, Fehlberg 7(8) reaches x1'' = inf at t = 1.15 s on a regularised scene with k0 = 1e7
    N/m where Dormand-Prince and BDF finish)."""
    if o.event_location == "step_end" and o.method in ("verner", "fehlberg8"):
        return False
    return not (o.method == "verner" and o.variational)


ANY_OPTIONS = solver_options().filter(_runs_today)
#: Switched friction with located events. Grazing detection stays on (the default): without it a crossing that
#: starts and ends inside one step is missed by design (the option exists to measure its cost), and the
#: thorough profile finds such misses (a forward-slip sample at u = -2e-3 m/s with Adams at rtol 1e-6).
SWITCHED = solver_options(friction="switched", event_location="roots", detect_grazing=True).filter(_runs_today)
#: The methods whose energy residual the energy property bounds: every one.
ENERGY_METHODS = ("auto", "bdf", "adams", "dopri5", "verner", "fehlberg8")


def _label_coverage(r: vd.Result) -> None:
    """Label the example by what happened in it (``pytest --hypothesis-show-statistics`` shows the shares)."""
    kinds = set(r.events.kind)
    event("stick-slip" if "stick" in kinds else "slip only")
    event("impacts" if "contact_on" in kinds else "no impact")


def _ulps(x: float, n: int = 4) -> float:
    return n * math.ulp(abs(x))


@RUNS
@given(scenes(options_strategy=ANY_OPTIONS), st.integers(2, 300))
def test_valid_runs_give_finite_results_on_the_requested_samples(scene: Scene, n: int):
    t_eval = np.linspace(0.0, scene.t_end, n)
    r = scene.run(t_eval=t_eval)
    np.testing.assert_array_equal(r.t, t_eval)
    for name in ("x1", "x2", "v1", "v2", "x_abs", "bit_velocity", "friction", "contact_force"):
        a = getattr(r, name)
        assert a.shape == (n,) and np.all(np.isfinite(a)), name
    assert r.mode.shape == r.contact.shape == (n,)
    assert set(np.unique(r.mode)) <= {STICK, SLIP_FORWARD, SLIP_BACKWARD}
    assert np.all(np.isfinite(r.y_end)) and r.y_end.shape == (4,)
    np.testing.assert_array_equal(r.y_end, r.y[-1])  # the last sample is t_end itself
    np.testing.assert_allclose(r.x_abs, r.x1 + scene.params.v * r.t, rtol=0, atol=1e-12 * (1 + scene.t_end))
    assert np.all(r.contact_force >= 0.0)  # eq 6 is never tensile, in any formulation
    assert r.settings["t_end"] == scene.t_end
    ev = r.events
    assert np.all(np.diff(ev.t) >= 0.0) and np.all((ev.t >= 0.0) & (ev.t <= scene.t_end))
    assert np.all(np.isfinite(ev.state))
    if scene.options.energy:
        assert r.energy is not None and r.energy_end is not None
        assert all(np.all(np.isfinite(r.energy[c])) and math.isfinite(r.energy_end[c]) for c in ENERGY_COLUMNS)
    if scene.options.variational:
        assert r.phi_end is not None and np.all(np.isfinite(r.phi_end))


@RUNS
@given(scenes(params_strategy=params(impact=st.sampled_from([True, True, True, False])), options_strategy=SWITCHED))
def test_switched_runs_keep_modes_and_states_consistent(scene: Scene):
    r = scene.run(t_eval=np.linspace(0.0, scene.t_end, 401))
    p = scene.params
    _label_coverage(r)
    u = r.y[:, 2] + p.v  # absolute bit velocity, from the state itself
    stick, fwd, bwd = r.mode == STICK, r.mode == SLIP_FORWARD, r.mode == SLIP_BACKWARD
    # In stick the bit velocity is exactly zero, in the state (x1' = -v) and in Result.bit_velocity.
    assert np.all(r.y[stick, 2] == -p.v) and np.all(r.bit_velocity[stick] == 0.0)
    # Forward slip moves forward, backward slip backward, to rounding.
    assert np.all(u[fwd] >= -_ulps(p.v)) and np.all(u[bwd] <= _ulps(p.v))
    # Touching samples are inside the gap or pressed; free samples carry no force and are not pressed.
    law = p.k0 * (r.x2 - p.gap) + p.c0 * r.v2  # the formula of eq 6
    assert np.all((r.x2[r.contact] >= p.gap) | (r.contact_force[r.contact] > 0.0))
    assert np.all(r.contact_force >= 0.0) and np.all(r.contact_force[~r.contact] == 0.0)
    if p.impact:  # without impact nothing touches, wherever the striker is
        pressed_free = ~r.contact & (r.x2 - p.gap > 1e-9) & (law > 0.0)  # 1 nm: far above the root location error
        assert not np.any(pressed_free), r.t[pressed_free][:5]
    # The event log: in time order inside the run, each kind with the state it promises.
    ev = r.events
    assert np.all(np.diff(ev.t) >= 0.0) and np.all((ev.t >= 0.0) & (ev.t <= scene.t_end))
    assert r.stats["events"] == len(ev)
    sticks = ev.kind == "stick"
    assert np.all(ev.state[sticks, 2] == -p.v)  # x1' = -v exactly after a stick
    assert np.all(ev.mode[sticks] == STICK)
    assert np.all(np.isin(ev.mode[ev.kind == "slip"], (SLIP_FORWARD, SLIP_BACKWARD)))
    assert np.all(ev.contact[ev.kind == "contact_on"]) and not np.any(ev.contact[ev.kind == "contact_off"])
    # The time in the modes adds up to the run.
    modes = r.stats["time_stick"] + r.stats["time_slip_forward"] + r.stats["time_slip_backward"]
    assert modes == pytest.approx(scene.t_end, rel=1e-12)


#: The honest bound on the energy residual: ``max |residual(t)| <= C rtol^p max(drive_work, stored)`` over the run,
#: with ``atol = rtol / 100``, the constants ``(C, p)`` per method. Measured over about 13,000 generated runs of
#: 1-4 s (c0 of 0 or 0.1 N s/m, switched and regularised friction, adaptive steps, rtol 1e-6, 1e-8 and 1e-10), the
#: largest ``C`` seen with ``p = 1``: 38 (Dormand-Prince), 284 (Adams), 1,245 (BDF, at rtol 1e-10; BDF's constant
#: grows as the tolerance tightens: medians 5, 40, 80 at rtol 1e-6, 1e-8, 1e-10). Verner 6(5), which "auto" picks
#: below rtol 1e-8: 13.6 over 600 runs of the thorough profile, 2.8 over 600 others. Fehlberg 7(8) does not follow
#: rtol: its error estimate, 41/840 h (k1 + k11 - k12 - k13), vanishes for a quadrature (y' = f(t)), so the
#: energy columns (integrals of powers along the motion) are held only through the state, and its residual over
#: 600 runs fell like rtol^(1/3): at most 0.07, 0.08, 0.10 rtol^(1/3) at rtol 1e-6, 1e-8, 1e-10 (worst on smooth
#: regularised scenes without events, long steps). Each bound leaves a factor 2.5 or more.
ENERGY_BOUND: dict[str, tuple[float, float]] = {
    "dopri5": (100.0, 1.0), "adams": (1000.0, 1.0), "bdf": (3000.0, 1.0), "verner": (50.0, 1.0),
    "fehlberg8": (0.3, 1.0 / 3.0),
}


def energy_bound(method: str, rtol: float) -> float:
    """The bound on ``max |residual| / max(drive_work, stored)`` of a run of ``method`` at ``rtol``
    (``ENERGY_BOUND``)."""
    c, p = ENERGY_BOUND[method]
    return c * rtol**p


@RUNS
@given(
    scenes(
        params_strategy=params(c0=st.sampled_from([0.0, 0.1])),  # contact damping leaks energy today: see below
        options_strategy=solver_options(energy=True, event_location="roots", fixed_step=None, variational=False,
                                        friction=st.sampled_from(["switched", "regularised"]),
                                        method=st.sampled_from(ENERGY_METHODS)),
        t_end=st.floats(1.0, 4.0),
    ),
    st.sampled_from([1e-6, 1e-8, 1e-10]),
)
def test_the_energy_balance_closes_to_a_multiple_of_the_tolerance(scene: Scene, rtol: float):
    r = scene.run(rtol=rtol, atol=rtol / 100)
    _label_coverage(r)
    e = r.energy
    assert e is not None
    # Against the drive work, or the energy stored at launch where that is larger: a launch with stretched
    # springs brings in energy the drive never did, and the integration error follows the energy in motion.
    scale = max(float(np.max(e["drive_work"])), float(np.max(e["stored"])))
    bound = energy_bound(r.settings["method"], rtol) * scale
    assert np.max(np.abs(e["residual"])) <= bound
    for loss in ("friction_dissipation", "damper_dissipation", "contact_dissipation"):
        assert e[loss][-1] >= -bound, loss  # dissipations are integrals of powers >= 0


@FEW_EXAMPLES
@given(
    scenes(
        params_strategy=params(c0=st.floats(0.0, 6.0).map(lambda e: 10.0**e), k0=st.floats(3.0, 12.0).map(
            lambda e: 10.0**e), impact=True),
        options_strategy=solver_options(energy=True, method="dopri5", event_location="roots", fixed_step=None,
                                        variational=False, friction="switched"),
        t_end=st.floats(1.0, 2.0),
    ),
)
def test_the_energy_balance_closes_with_contact_damping(scene: Scene):
    # Issue 10's target: 1e-8 of the drive work at rtol 1e-10, c0 from 0 to 1e6 N s/m, k0 from 1e3 to 1e12 N/m.
    r = scene.run(rtol=1e-10, atol=1e-12)
    assert r.energy is not None
    assert np.max(np.abs(r.energy["residual"])) <= 1e-8 * np.max(r.energy["drive_work"])


@FEW_EXAMPLES
@given(st.one_of(st.integers(1, 5000).map(lambda k: k / 1000), st.floats(1e-3, 5.0)))
@example(1.9)
def test_the_default_sample_grid_fits_every_span(t_end: float):
    r = vd.simulate(vd.Params(impact=False), t_end=t_end)
    assert r.t[0] == 0.0 and np.all(np.diff(r.t) > 0.0)
    assert r.t[-1] <= t_end and t_end - r.t[-1] < 1e-3 * (1 + 1e-9)


@FEW_EXAMPLES
@given(st.floats(min_value=5e-324, max_value=1e-12))
def test_a_tiny_span_is_refused_by_name_or_runs_trivially(t_end: float):
    try:
        r = vd.simulate(t_end=t_end, t_eval=[])
    except ValueError as e:
        assert re.match(r"^t_end\b", str(e)), str(e)
    else:
        assert np.all(np.isfinite(r.y_end))


def _fixed_step_errors(method: str, steps: tuple[float, ...] = (4e-3, 2e-3, 1e-3)) -> list[float]:
    """End-state errors [m, m/s] of fixed steps [s] (4, 2, 1 ms unless given) on the smooth no-impact slide (no
    event in 2 s), against Dormand-Prince at 10 us."""
    p = vd.Params(impact=False)
    ref = vd.simulate(p, t_end=2.0, t_eval=[], method="dopri5", fixed_step=1e-5).y_end
    return [float(np.max(np.abs(vd.simulate(p, t_end=2.0, t_eval=[], method=method, fixed_step=h).y_end - ref)))
            for h in steps]


def test_dormand_prince_converges_at_its_order():
    e = _fixed_step_errors("dopri5")
    assert math.log2(e[0] / e[1]) > 4.5 and math.log2(e[1] / e[2]) > 4.5


def test_verner_converges_at_its_order():
    # 16, 8, 4 ms: at 2 and 1 ms a 6th-order pair's error (1e-12, 3e-13) is the reference's own and rounding.
    e = _fixed_step_errors("verner", (16e-3, 8e-3, 4e-3))
    assert math.log2(e[0] / e[1]) > 4.5 and math.log2(e[1] / e[2]) > 4.5


def test_step_end_with_an_explicit_pair_finishes():
    p = vd.Params(m1=125.0, m2=42.34, k1=78125.0, k2=24047.0, c2=14.14, v=0.559, mu=0.2723, v_cr=1.0, gap=0.000886,
                  k0=8.12e7, c0=1.0)
    r = vd.simulate(p, t_end=3.0, y0=[0.0, -0.04457, -0.34, 0.0], t_eval=[], method="dopri5",
                    event_location="step_end", rtol=4.5e-8, atol=5.7e-10)
    assert np.all(np.isfinite(r.y_end))


def test_verner_with_the_variational_equations_finishes():
    p = vd.Params(gap=0.0, added_friction="literal")
    r = vd.simulate(p, t_end=10.0, y0=[0.0, 0.0, -1.5, 0.0], t_eval=[], method="verner", rtol=1e-9, atol=1e-12,
                    variational=True)
    assert r.phi_end is not None and np.all(np.isfinite(r.phi_end))


def test_a_launch_a_hair_below_the_gap_touches_at_once():
    p = vd.Params(m1=169.05, m2=100.0, k1=233490.0, k2=69689.0, c2=0.0, v=1.0, mu=0.4533, v_cr=1.0, gap=0.0,
                  k0=3.0127e6, c0=0.1, added_friction="literal")
    r = vd.simulate(p, t_end=1.0, y0=[-0.02694, -1e-300, -0.18187, 0.10045], method="dopri5", rtol=1e-8,
                    atol=1e-10, energy=True)
    assert r.contact[1] or (r.events.kind[0] == "contact_on" and r.events.t[0] < 1e-9)
    assert r.energy is not None
    assert np.max(np.abs(r.energy["residual"])) <= energy_bound("dopri5", 1e-8) * np.max(r.energy["drive_work"])


def test_a_launch_on_the_gap_pushed_inward_touches_at_once():
    p = vd.Params(m1=316.0, k1=1e5, k2=31623.0, c2=0.0, v=1.0, mu=0.316, v_cr=1.0, gap=0.0, k0=1e6, c0=0.0)
    r = vd.simulate(p, t_end=0.5, y0=[0.0, 0.0, 0.5, 0.0], t_eval=np.linspace(0.0, 0.5, 5001))
    assert np.all(r.x2[~r.contact] - p.gap <= 1e-9)  # free means not inside the bit


# ---------------------------------------------------------------------------------------------------------------
# Bad input: each refused with the expected type and a message that starts with the argument's name


def _refused(call: Callable[[], Any], name: str, error: type[Exception] | tuple[type[Exception], ...] = ValueError):
    with pytest.raises(error, match=rf"^{re.escape(name)}\b"):
        call()


def _cases(fields: dict, known: dict[tuple[str, str], str]) -> list[Any]:
    """The (family, kind) matrix of a table, with the pairs that fail today marked xfail(strict) and why."""
    out = []
    for family, kind in family_cases(fields):
        marks = [pytest.mark.xfail(strict=True, reason=known[family, kind])] if (family, kind) in known else []
        out.append(pytest.param(family, kind, marks=marks, id=f"{family}-{kind}"))
    return out


@pytest.mark.parametrize(("family", "kind"), _cases(PARAM_FIELDS, {}))
@INPUTS
@given(data=st.data())
def test_bad_parameters_are_refused_by_name(family: str, kind: str, data: st.DataObject):
    bad: Invalid = data.draw(invalid_values(PARAM_FIELDS, family, kind))
    _refused(lambda: vd.Params(**{bad.name: bad.value}), bad.name, expected_error(family, bad.value, kind))


@pytest.mark.parametrize(("family", "kind"), _cases(SOLVER_FIELDS, {}))
@INPUTS
@given(data=st.data())
def test_bad_solver_options_are_refused_by_name(family: str, kind: str, data: st.DataObject):
    bad: Invalid = data.draw(invalid_values(SOLVER_FIELDS, family, kind))
    error = expected_error(family, bad.value, kind)
    _refused(lambda: vd.simulate(t_end=0.01, t_eval=[], **{bad.name: bad.value}), bad.name, error)
    _refused(lambda: vd.SolverOptions(**{"method": "bdf", bad.name: bad.value}).to_core(), bad.name, error)


@pytest.mark.parametrize("family", [
    "below_bound", "non_finite", "overflow", "wrong_type"])
@INPUTS
@given(data=st.data())
def test_a_bad_span_is_refused_by_name(family: str, data: st.DataObject):
    t_end = data.draw(invalid_span(family))
    _refused(lambda: vd.simulate(t_end=t_end, t_eval=[]), "t_end", expected_error(family, t_end))


@FEW_EXAMPLES
@given(st.floats(1e12, 1e300))
def test_a_span_too_long_to_sample_is_refused_by_name(t_end: float):
    # From 1e12 s up the 1-ms grid cannot be allocated at all, so nothing is written if the check is missing.
    with pytest.raises(ValueError, match=r"\bt_end\b"):
        vd.simulate(t_end=t_end)


@pytest.mark.parametrize("family", [
    "length", "non_finite", "shape", "overflow", "wrong_type"])
@INPUTS
@given(data=st.data())
def test_a_bad_initial_state_is_refused_by_name(family: str, data: st.DataObject):
    y0 = data.draw(invalid_y0(family))
    _refused(lambda: vd.simulate(t_end=0.01, t_eval=[], y0=y0), "y0", expected_error(family, y0))


@pytest.mark.parametrize("family", [
    "unsorted", "outside", "non_finite", "shape", "wrong_type"])
@INPUTS
@given(data=st.data())
def test_bad_sample_times_are_refused_by_name(family: str, data: st.DataObject):
    t_end = data.draw(st.sampled_from([0.01, 0.5, 3.0]))
    t_eval = data.draw(invalid_t_eval(family, t_end))
    _refused(lambda: vd.simulate(t_end=t_end, t_eval=t_eval), "t_eval", expected_error(family, t_eval))


@INPUTS
@given(st.from_regex(r"[a-z_][a-z0-9_]{0,12}", fullmatch=True).filter(
    lambda s: s not in NAMES and s not in inspect.signature(vd.simulate).parameters))  # y0, cancel, ... are known
def test_an_unknown_solver_option_is_a_type_error_naming_it(name: str):
    with pytest.raises(TypeError, match=re.escape(repr(name))):
        vd.simulate(t_end=0.01, t_eval=[], **{name: 1.0})


@FEW_EXAMPLES
@given(st.floats(1.0, 1e300))
def test_a_relative_tolerance_of_one_or_more_is_refused_by_name(rtol: float):
    _refused(lambda: vd.simulate(t_end=0.5, t_eval=[], rtol=rtol), "rtol")


@FEW_EXAMPLES
@given(st.floats(10.0, 1e300))
def test_an_absolute_tolerance_larger_than_the_state_is_refused_by_name(atol: float):
    _refused(lambda: vd.simulate(t_end=0.5, t_eval=[], atol=atol), "atol")


@FEW_EXAMPLES
@given(st.floats(0.01, 1.0), st.floats(1.0001, 1e3), st.sampled_from(EXPLICIT_METHODS))
def test_a_fixed_step_longer_than_the_run_is_refused_by_name(t_end: float, factor: float, method: str):
    _refused(lambda: vd.simulate(t_end=t_end, t_eval=[], method=method, fixed_step=t_end * factor), "fixed_step")


_NOT_A_PARAMS = st.one_of(st.text(max_size=4), st.integers(), st.dictionaries(st.sampled_from(["m1", "v"]),
                                                                              st.floats(1, 2)),
                          st.just(vd._core.Params()), st.just([250.0, 100.0]))


@pytest.mark.parametrize(("call", "name"), [
    pytest.param(lambda x: vd.simulate(x, t_end=0.01, t_eval=[]), "params", id="simulate"),
    pytest.param(vd.natural_frequencies, "params", id="natural_frequencies"),
    pytest.param(vd.summarize, "result", id="summarize"),
    pytest.param(vd.impacts, "result", id="impacts"),
])
@FEW_EXAMPLES
@given(data=st.data())
def test_a_params_or_result_argument_of_another_type_is_a_type_error_naming_it(call, name, data):
    others = st.one_of(st.text(max_size=4), st.integers(), st.just({"m1": 250.0}), st.just(vd._core.Params()),
                       st.just([250.0, 100.0]))  # None is the default of a params argument, so it stays out
    value = data.draw(others if name == "params" else st.one_of(st.none(), others, st.just(vd.Params())))
    _refused(lambda: call(value), name, TypeError)


def test_the_generators_cover_every_field_of_the_core_tables():
    # Fact: every field of Params and SolverOptions is drawn valid and broken in each way its kind allows, so a new
    # field cannot slip past these tests (a kind the generators do not know fails here first).
    kinds = {"real", "count", "flag", "choice"}
    for fields in (PARAM_FIELDS, SOLVER_FIELDS):
        assert {f.kind for f in fields.values()} <= kinds
        covered = {name for fam, kind in family_cases(fields) for name, f in fields.items() if f.kind == kind}
        assert covered == set(fields)
    for name, f in {**PARAM_FIELDS, **SOLVER_FIELDS}.items():
        if f.kind == "choice":
            cls = vd.Params if name in PARAM_FIELDS else vd.SolverOptions
            assert literal_names(cls, name), name
