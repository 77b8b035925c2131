"""The orbit census: it finds a stable orbit that the launch from rest misses (and says so, for a launch perturbed
by 1e-12 too), its multipliers agree with finite differences, a monostable scene is one orbit reached from rest, one
orbit found from several starts is reported once at its least period, bad input is refused before any work, and
Ctrl-C keeps what was found."""

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.studies.census import CensusOptions, launch_states, state_bounds, with_seeds
from vibrodrill.studies.orbits import finite_difference_jacobian, first_touches

#: The issue's scene: gap 20 mm, v_cr 3 m/s, at the corner (beta 0.25, omega2/omega1 0.78) of the paper's box. From
#: rest the motion stays irregular (300-s runs); a stable period-1 orbit with one blow and one stick exists there.
CORNER = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.25, frequency_ratio=0.78)
#: A cell of the atlas's stable strip (beta 0.3, ratio 0.6), whose orbit attracts the launch from rest.
STRIP = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.3, frequency_ratio=0.6)
#: The README's gap and v_cr, which the grids below vary beta and the ratio of.
BASE = vd.Params(gap=0.02, v_cr=3.0)


def _scale(p):
    return np.array([p.v / p.omega1, p.v, p.v])


@pytest.fixture(scope="module", params=[0.0, 1e-12], ids=["rest", "rest+1e-12"])
def corner(request):
    opts = CensusOptions(rest=(request.param, 0.0, 0.0, 0.0))
    return vd.orbit_census(CORNER, max_period=1, launches=16, options=opts, workers=2)


def test_the_corner_of_the_paper_box_holds_a_stable_period_1_orbit_that_rest_does_not_reach(corner):
    """The issue's fact: existence of the stable period-1 vibro-impact orbit (one blow of about 2 m/s, one stick per
    period, |multipliers| about 0.6), not reached from rest, whether the launch is perturbed by 1e-12 or not."""
    stable = [o for o in corner.orbits if o.vibro_impact]
    assert stable, corner.orbits
    o = stable[0]
    assert o.impacts == 1 and o.sticks == 1 and o.n_impacts == 1
    assert 1.5 < o.impact_velocity[0] < 2.5
    mu = np.sort(np.abs(o.multipliers))[::-1]
    assert 0.5 < mu[0] < 0.7 and mu[0] < 1.0
    assert not o.reached_from_rest and not corner.reached_from_rest
    assert corner.stable_vibro_impact and corner.coexisting
    assert corner.rest_regime not in ("periodic_vibro_impact", "weak_impact_extra_oscillation")


def test_the_corner_orbit_multipliers_agree_with_finite_differences_and_a_nearby_launch_returns(corner):
    """Cross-checks of stability independent of the variational equations: the eigenvalues of the map's Jacobian by
    central differences lie inside the unit circle, and a run started 1e-3 m/s off the orbit ends on it."""
    o = next(o for o in corner.orbits if o.vibro_impact)
    fd = np.abs(np.linalg.eigvals(finite_difference_jacobian(CORNER, o.section[0])))
    assert np.max(fd) < 1.0
    assert np.max(fd) == pytest.approx(np.max(np.abs(o.multipliers)), rel=1e-3)
    y = o.state + np.array([0.0, 0.0, 0.0, 1e-3])
    r = vd.simulate(CORNER, t_end=30.0, y0=y, t_eval=[])
    last = r.events.state[first_touches(r, CORNER)[-1]][[0, 2, 3]]
    assert np.all(np.abs(last - o.section[0]) < 1e-6 * _scale(CORNER))


def test_a_scene_of_the_stable_strip_is_one_stable_orbit_reached_from_rest():
    """Cross-check with plain shooting: the census's orbit is the fixed point Newton finds from the run from rest,
    the run from rest ends on it, and most launches do too."""
    c = vd.orbit_census(STRIP, max_period=2, launches=8, workers=2)
    o = c.orbits[0]
    assert o.vibro_impact and o.reached_from_rest and c.reached_from_rest
    assert c.cost["shooting_cpu"] > 0 and c.cost["starts"] >= 1
    assert o.basin_share > 0.5
    ref = vd.find_periodic_orbit(STRIP)
    assert np.all(np.abs(o.section[0] - ref.z) <= 1e-6 * _scale(STRIP))
    assert np.sum(c.launch_orbit == 0) == round(o.basin_share * len(c.launches))
    table = c.table()
    assert table["stable"][0] and table["n_impacts"][0] == 1
    # one orbit, whatever the starts: its own point shot for period 1 and 2 (a fixed point of P is one of P^2),
    # and the PeriodicOrbit itself, add nothing
    again = with_seeds(c, [o.section[0], ref])
    assert len(again.orbits) == len(c.orbits)
    assert sum(x.vibro_impact for x in again.orbits) == 1


def test_launch_states_fill_the_physical_box_and_are_the_same_every_time():
    """The launch box comes from the scene (v / omega1, the gap, v, 2 v) and the Halton set fills it."""
    b = state_bounds(CORNER)
    assert b["x2"] == (-CORNER.gap, CORNER.gap) and b["x1'"] == (-CORNER.v, CORNER.v)
    y = launch_states(CORNER, 64)
    lo = np.array([b[c][0] for c in ("x1", "x2", "x1'", "x2'")])
    hi = np.array([b[c][1] for c in ("x1", "x2", "x1'", "x2'")])
    assert np.all((y >= lo) & (y <= hi))
    # space-filling: each quarter of each component's range holds some of the 64 points
    quarters = np.floor(4 * (y - lo) / (hi - lo)).astype(int)
    assert all(set(quarters[:, d]) == {0, 1, 2, 3} for d in range(4))
    assert np.array_equal(y, launch_states(CORNER, 64))
    assert not np.array_equal(y, launch_states(CORNER, 64, seed=3))


@pytest.mark.parametrize("kwargs, exc, word", [
    ({"max_period": 0}, ValueError, "max_period"),
    ({"launches": -1}, ValueError, "launches"),
    ({"options": CensusOptions(t_rest=-1.0)}, ValueError, "options.t_rest"),
    ({"options": CensusOptions(rest=(0.0, 0.0))}, ValueError, "options.rest"),
    ({"options": CensusOptions(bounds={"x3": (0, 1)})}, ValueError, "options.bounds"),
    ({"options": {"t_rest": 1.0}}, TypeError, "options"),
    ({"seeds": [(1.0, 2.0)]}, ValueError, "seeds[0]"),
    ({"seeds": "abc"}, ValueError, "seeds"),
    ({"workers": 0}, ValueError, "workers"),
])
def test_bad_arguments_are_refused_by_name_before_any_run(kwargs, exc, word):
    with pytest.raises(exc, match=word.replace("[", r"\[")):
        vd.orbit_census(CORNER, **kwargs)


def test_a_census_without_impacts_or_of_no_params_is_refused():
    with pytest.raises(ValueError, match="impact"):
        vd.orbit_census(CORNER.replace(impact=False))
    with pytest.raises(TypeError, match="params"):
        vd.orbit_census({"gap": 0.02})


def test_ctrl_c_keeps_the_runs_finished_and_says_so():
    def stop_after_two(done, total):
        if done == 2:
            raise KeyboardInterrupt

    with pytest.warns(RuntimeWarning, match="census interrupted"):
        c = vd.orbit_census(STRIP, launches=8, workers=1, progress=stop_after_two)
    assert c.interrupted
    assert sum(r is not None for r in c.readings) == 2
    assert c.orbits == ()


def test_continuation_across_a_grid_carries_a_stable_branch_into_cells_whose_own_starts_miss_it():
    """Without launches, only the cell (beta 0.15, ratio 0.74) finds the stable orbit from its own run from rest; walked
    across the grid both ways along each axis, the branch reaches the other cells, the box's corner among them, and
    each orbit found there is a converged stable orbit of that cell's parameters (its residual within Newton's
    tolerance, checked again by one application of the map)."""
    from vibrodrill.studies.census import census_map
    from vibrodrill.studies.orbits import poincare_map

    grid = {"beta": [0.15, 0.2], "frequency_ratio": [0.74, 0.78]}
    alone = census_map(BASE, grid, launches=0, rounds=0, workers=2, progress=False)
    walked = census_map(BASE, grid, launches=0, rounds=2, workers=2, progress=False)
    assert alone.grid("stable_vibro_impact").sum() < walked.grid("stable_vibro_impact").sum()
    assert walked.grid("stable_vibro_impact").all() and walked.gained[0] > 0
    for c in walked.cells.ravel():
        o = next(o for o in c.orbits if o.vibro_impact)
        z, _, _, _ = poincare_map(c.params, o.section[0], 1, variational=False)
        assert np.all(np.abs(z - o.section[0]) < 1e-8 * _scale(c.params))
