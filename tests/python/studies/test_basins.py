"""Basins of attraction: a monostable scene is one attractor, the shooting method's orbit; cells on different orbits
are told apart by their section; results are read-only; bad axes are refused by name; Ctrl-C keeps finished cells."""

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.studies.basins import MATCH_RTOL, NO_LABEL, STATE_COMPONENTS, _CellOutcome, _same
from vibrodrill.studies.orbits import first_touches

#: A stable period-1 vibro-impact orbit of the atlas's stable region (the README's gap and v_cr, beta 0.3, ratio 0.6;
#: multipliers |0.73|, |0.73|, ~0) that attracts every cell of the grid below within 40 s.
SCENE = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.3, frequency_ratio=0.6)
AXES = {"x2": (-0.05, 0.05), "x2'": (-2.0, 2.0)}


@pytest.fixture(scope="module")
def monostable():
    return vd.basins(SCENE, AXES, resolution=3, t_end=40.0, progress=False, workers=2)


def test_a_monostable_scene_yields_one_attractor_the_shooting_orbit(monostable):
    b = monostable
    assert b.labels.shape == (3, 3) and np.all(b.labels == 0)
    (a,) = b.attractors
    assert a.regime == "periodic_vibro_impact" and a.period == 1 and a.section_kind == "contact"
    assert a.share == 1.0 and a.cells == 9
    # cross-check: the cells' first-touch point is the fixed point of the Poincare map found by Newton shooting
    orbit = vd.find_periodic_orbit(SCENE, z0=a.section[0])
    scale = np.array([SCENE.v / SCENE.omega1, SCENE.v, SCENE.v])
    assert np.all(np.abs(a.section[0] - orbit.z) <= 1e-4 * scale)
    assert orbit.stable


def test_a_cell_re_simulated_for_longer_stays_on_its_attractor(monostable):
    b = monostable
    a = b.attractors[0]
    r = vd.simulate(SCENE, t_end=120.0, y0=a.y0, t_eval=[])
    last = r.events.state[first_touches(r, SCENE)[-1]][[0, 2, 3]]
    scale = np.array([SCENE.v / SCENE.omega1, SCENE.v, SCENE.v])
    assert np.all(np.abs(last - a.section[0]) <= MATCH_RTOL * scale)
    assert b.identify(b.initial_state(2, 1)) == 0


def test_cells_on_different_orbits_are_told_apart_by_their_section():
    # two outcomes of one regime and period whose section points differ by more than the tolerance are two
    # attractors; within it, one; a different period or regime is always another
    z = np.array([[-0.05, -0.4, 0.6]])
    scale = np.array([SCENE.v / SCENE.omega1, SCENE.v, SCENE.v])
    base = _CellOutcome(0, "periodic_vibro_impact", 1, "contact", z, "")
    near = _CellOutcome(1, "periodic_vibro_impact", 1, "contact", z + 0.5 * MATCH_RTOL * scale, "")
    far = _CellOutcome(2, "periodic_vibro_impact", 1, "contact", z + 2.0 * MATCH_RTOL * scale, "")
    period2 = _CellOutcome(3, "multi_cycle", 2, "contact", np.vstack([z, z]), "")
    assert _same(base, near, SCENE, MATCH_RTOL)
    assert not _same(base, far, SCENE, MATCH_RTOL)
    assert not _same(base, period2, SCENE, MATCH_RTOL)


def test_results_are_read_only_and_the_table_lists_the_attractors(monostable):
    b = monostable
    for arr in (b.labels, b.regimes, b.errors, b.values[0], b.attractors[0].section):
        assert not arr.flags.writeable
    t = b.table()
    assert list(t["label"]) == [0] and list(t["regime"]) == ["periodic_vibro_impact"] and t["share"][0] == 1.0
    y = b.initial_state(0, 2)
    assert y[STATE_COMPONENTS.index("x2")] == -0.05 and y[STATE_COMPONENTS.index("x2'")] == 2.0


def test_the_plot_colours_each_attractor(monostable):
    ax = vd.plotting.plot_basins(monostable)
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["A0: periodic vibro impact, period 1 (100 %)"]
    vd.plotting.pyplot().close(ax.figure)


@pytest.mark.parametrize(
    ("axes", "resolution", "named"),
    [
        ({"v1": (0.0, 1.0), "x2": (0.0, 1.0)}, 3, "'v1'"),
        ({"x1": (0.0, 1.0)}, 3, "axes = "),
        ({"x1": (1.0, 0.0), "x2": (0.0, 1.0)}, 3, "axes['x1']"),
        ({"x1": (0.0, 1.0), "x2": (0.0, float("inf"))}, 3, "axes['x2'][1]"),
        ({"x1": (0.0, 1.0), "x2": (0.0, 1.0)}, 1, "resolution = 1"),
    ],
)
def test_bad_axes_give_a_value_error_naming_them(axes, resolution, named):
    with pytest.raises(ValueError, match="out of range") as e:
        vd.basins(SCENE, axes, resolution=resolution, t_end=5.0, progress=False)
    assert named in str(e.value)


def test_ctrl_c_keeps_the_finished_cells():
    def stop_after_two(done, total):
        if done >= 2:
            raise KeyboardInterrupt

    with pytest.warns(RuntimeWarning, match="basins interrupted"):
        b = vd.basins(SCENE, AXES, resolution=3, t_end=10.0, progress=stop_after_two, workers=1)
    assert b.interrupted
    done = b.errors != "interrupted"
    assert 2 <= int(done.sum()) < 9
    assert np.all(b.labels[~done] == NO_LABEL) and np.all(b.labels[done] >= 0)


def test_the_contact_section_period_is_the_common_period_of_its_columns():
    # Fact: a section whose x1 repeats every 2 returns and whose velocities repeat every 3 repeats every 6
    # (the least common multiple), not every 3 (the largest): a 3-point window would split one attractor by phase.
    from vibrodrill.studies.basins import _joint_period

    p = vd.Params()
    k = np.arange(24)
    z = np.column_stack([1e-3 * (k % 2), 0.1 * (k % 3), 0.2 + 0.1 * (k % 3)])
    assert _joint_period(z, p) == 6
    assert _joint_period(z[:, [0, 0, 0]], p) == 2
    z[:, 1] = np.linspace(0.0, 1.0, k.size)  # one column that never repeats: no period
    assert _joint_period(z, p) == 0
