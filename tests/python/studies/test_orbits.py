"""Variational equations with saltation matrices, periodic orbits by shooting, Floquet multipliers."""

import numpy as np
import pytest
from scipy.linalg import expm

import vibrodrill as vd
from vibrodrill.studies.orbits import (
    continue_orbit,
    find_periodic_orbit,
    finite_difference_jacobian,
    poincare_map,
)

# A period-1 vibro-impact cycle with an inelastic contact (c0 read as damping ratio ~0.5): slip only.
SLIP_CYCLE = vd.Params(gap=0.01, c0=60000.0)
# A period-1 cycle with stick, slip, contact on and off in every period.
STICK_CYCLE = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)


def _relative_gap(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_state_transition_matrix_of_the_linear_system_is_expm():
    # Fact: without friction (mu -> 0) and impact, eq 5 is linear: Phi(t) = expm(S t).
    p = vd.Params(impact=False, mu=1e-12)
    r = vd.simulate(p, t_end=1.0, y0=[0.01, -0.01, 0.0, 0.0], t_eval=[], variational=True, rtol=1e-12, atol=1e-14)
    S = np.zeros((4, 4))
    S[0, 2] = S[1, 3] = 1
    S[2, :2] = [-(p.k1 + p.k2) / p.m1, p.k2 / p.m1]
    S[3, [0, 1, 3]] = [p.k2 / p.m2, -p.k2 / p.m2, -p.c2 / p.m2]
    np.testing.assert_allclose(r.phi_end, expm(S), atol=1e-8)
    assert r.settings["variational"] and r.events.phi.shape == (0, 4, 4)


def test_saltation_matches_finite_differences_across_impacts():
    # Fact: with contact on/off in between, Phi(t_end) (variational equations + saltation at each switch) is the
    # derivative of the end state with respect to the start, as central differences measure it.
    p = vd.Params(gap=0.01, c0=60000.0)
    y0 = np.array([0.0, -0.03, 0.0, 0.0])
    kw = dict(t_end=1.0, t_eval=[], rtol=1e-12, atol=1e-14)
    r = vd.simulate(p, y0=y0, variational=True, **kw)
    assert list(r.events.kind).count("contact_on") >= 2
    J = np.empty((4, 4))
    for j in range(4):
        d = np.zeros(4)
        d[j] = 1e-6
        J[:, j] = (vd.simulate(p, y0=y0 + d, **kw).y_end - vd.simulate(p, y0=y0 - d, **kw).y_end) / 2e-6
    assert _relative_gap(r.phi_end, J) < 1e-6


@pytest.mark.parametrize("p,kinds", [(SLIP_CYCLE, {"contact_on", "contact_off"}),
                                     (STICK_CYCLE, {"contact_on", "contact_off", "stick", "slip"})],
                         ids=["slip_cycle", "stick_cycle"])
def test_periodic_orbit_and_floquet_multipliers_match_finite_differences(p, kinds):
    orb = find_periodic_orbit(p, t_approach=80.0)
    assert orb.residual < 1e-9 and set(orb.events) == kinds
    z1, T, _, _ = poincare_map(p, orb.z)
    np.testing.assert_allclose(z1, orb.z, atol=1e-8)  # it is periodic
    assert pytest.approx(orb.period) == T
    fd = finite_difference_jacobian(p, orb.z)
    assert _relative_gap(orb.jacobian, fd) < 1e-6  # the check: agreement to 1e-6 or better
    ev_fd = np.sort_complex(np.linalg.eigvals(fd))
    np.testing.assert_allclose(np.sort_complex(orb.multipliers), ev_fd, atol=1e-5)
    assert orb.stable == bool(np.all(np.abs(orb.multipliers) < 1))
    if "stick" in kinds:
        # sticking fixes x1' = -v: one direction is forgotten, a multiplier ~ 0
        assert np.min(np.abs(orb.multipliers)) < 1e-5


def test_continuation_follows_the_branch_and_reports_stability():
    b = continue_orbit(SLIP_CYCLE, "gap", [0.01, 0.011, 0.012])
    assert all(o is not None for o in b.orbits)
    assert np.all(np.isfinite(b.max_multiplier))
    gaps = [o.params.gap for o in b.orbits]
    assert gaps == [0.01, 0.011, 0.012]
    # the orbit moves continuously with the gap
    assert np.max(np.abs(b.orbits[1].z - b.orbits[0].z)) < 0.05
    for kind in (k for _, k in b.bifurcations):
        assert kind in ("fold", "period_doubling", "neimark_sacker")


def test_bad_inputs():
    with pytest.raises(ValueError, match="impact"):
        poincare_map(vd.Params(impact=False), [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="x2'"):
        poincare_map(SLIP_CYCLE, [0.0, 0.0, -1.0])
    with pytest.raises(ValueError, match="variational"):
        vd.simulate(vd.Params(), t_end=1.0, variational=True, friction="regularised", epsilon=1e-3)
    with pytest.raises(ValueError, match="values"):
        continue_orbit(SLIP_CYCLE, "gap", [])


def test_period_doubling_predicted_by_floquet_is_seen_by_simulation():
    # Continuation flags a multiplier leaving the unit circle through -1 between gap = 22.5 and 24.2 mm. Below it
    # the simulated motion settles on the period-1 orbit; above it simulation leaves the (still existing, now
    # unstable) orbit, which only shooting can find.
    b = continue_orbit(STICK_CYCLE, "gap", np.linspace(0.0225, 0.0242, 6))
    (where, kind), = [bf for bf in b.bifurcations if bf[1] != "grazing"]
    assert kind == "period_doubling" and 0.0225 < where < 0.0242
    assert b.orbits[0].stable and not b.orbits[-1].stable
    lead = b.orbits[-1].multipliers[0]
    assert lead.real < -1 and abs(lead.imag) < 1e-9
    r = vd.sweep(STICK_CYCLE, grid={"gap": [0.0225, 0.0242]}, t_end=80.0, progress=False)
    before, after = r.sections["impact_velocity"]
    assert np.ptp(before) < 1e-3  # one value per impact: period 1, on the orbit
    assert before[-1] == pytest.approx(b.orbits[0].z[1] + STICK_CYCLE.v, abs=1e-3)
    assert np.ptp(after) > 0.1  # the simulated motion is no longer period 1


def test_continue_cli_writes_table_and_figure(tmp_path):
    from vibrodrill.cli import main

    png, csv = tmp_path / "branch.png", tmp_path / "branch.csv"
    args = ["continue", "gap", "0.022", "0.024", "--n", "5", "--set", "v_cr=3", "--set", "m2=150",
            "--set", "k2=52734.375", "--plot", str(png), "--csv", str(csv), "--no-progress"]
    assert main(args) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    rows = csv.read_text().splitlines()
    assert rows[0].startswith("gap,period,stable") and len(rows) == 6


@pytest.mark.parametrize("call, message", [
    (lambda: continue_orbit(SLIP_CYCLE, "gap", ["0.01", "0.02"]), r"values\[0\] = '0.01' has type str"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [[0.01], [0.02]]), r"values = \[\[0.01\], \[0.02\]\] is out of range"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01, np.nan]), r"values\[1\] = nan is out of range"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01], n_impacts=1.5), r"n_impacts = 1.5 has type float"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01], hold="m2"), r"hold = 'm2' is out of range"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01], z0=[0.0, 0.1]), r"z0 = \[0.0, 0.1\] is out of range"),
    (lambda: find_periodic_orbit(SLIP_CYCLE, n_impacts=0), r"n_impacts = 0 is out of range: must be an integer >= 1"),
    (lambda: find_periodic_orbit(SLIP_CYCLE, max_iter=2.5), r"max_iter = 2.5 has type float"),
    (lambda: find_periodic_orbit(SLIP_CYCLE, tol=-1.0), r"tol = -1.0 is out of range"),
    (lambda: find_periodic_orbit(SLIP_CYCLE, z0=["0", 0.0, 1.0]), r"z0\[0\] = '0' has type str"),
    (lambda: poincare_map(SLIP_CYCLE, [0.0, 0.0, 1.0], n_impacts=True), r"n_impacts = True has type bool"),
    # a bad shooting option raises once, instead of making every value of the branch fail quietly
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01], tol="1e-9"), r"tol = '1e-9' has type str"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01], max_iter=0), r"max_iter = 0 is out of range"),
    (lambda: continue_orbit(SLIP_CYCLE, "gap", [0.01], rtol=-1.0), r"rtol = -1.0 is out of range"),
])
def test_shooting_and_continuation_arguments_are_converted_strictly(call, message):
    """The one rule: of the right type out of range a ValueError, of the wrong type a TypeError, naming them."""
    with pytest.raises(TypeError if "has type" in message else ValueError, match=message):
        call()


def test_an_unknown_shooting_option_of_a_continuation_is_a_type_error():
    with pytest.raises(TypeError, match="toll"):
        continue_orbit(SLIP_CYCLE, "gap", [0.01], toll=1e-9)


def test_ctrl_c_during_a_continuation_keeps_the_orbits_found(monkeypatch):
    import vibrodrill.studies.orbits as lc

    real = lc.find_periodic_orbit
    calls = []

    def interrupted_at_the_third(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt  # Ctrl-C inside the third solve
        return real(*args, **kwargs)

    monkeypatch.setattr(lc, "find_periodic_orbit", interrupted_at_the_third)
    with pytest.warns(RuntimeWarning, match="continuation interrupted: 2 of 4 values done"):
        b = continue_orbit(SLIP_CYCLE, "gap", [0.01, 0.011, 0.012, 0.013])
    assert b.interrupted and len(b.orbits) == 4 and b.values.size == 4
    assert b.orbits[0] is not None and b.orbits[1] is not None and b.orbits[2] is None and b.orbits[3] is None
    assert np.isfinite(b.max_multiplier[:2]).all() and np.isnan(b.max_multiplier[2:]).all()
    assert not continue_orbit(SLIP_CYCLE, "gap", [0.01]).interrupted
