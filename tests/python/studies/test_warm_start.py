"""Warm-started sweeps: each line of the grid's last axis walked in order, every point after the
first starting from its neighbour's final state over a shorter settling run; up, down or both walks."""

from __future__ import annotations

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.studies.sweep import DIRECTIONS_DIFFER, DOWN_SUFFIX, SweepResult, sweep

KICK = [0.0, -0.06, 0.0, 0.0]  # striker pulled back: oscillation and impacts within a second or two
#: At these mass ratios the paper's case settles to a periodic stick-slip (period 1) within 30 s from rest; the
#: transient after a step of 0.05 in beta decays slowly (a multiplier near -0.8), within the default settling.
PERIODIC_BETA = [0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90]


def assert_same(a: SweepResult, b: SweepResult) -> None:
    assert list(a.table) == list(b.table)
    for name in a.table:
        np.testing.assert_array_equal(a.table[name], b.table[name], err_msg=name)  # NaN == NaN here
    assert list(a.sections) == list(b.sections)
    for name in a.sections:
        for x, y in zip(a.sections[name], b.sections[name]):
            np.testing.assert_array_equal(x, y, err_msg=name)
    assert a.params == b.params


def _warm(**kw) -> SweepResult:
    args = dict(grid={"beta": PERIODIC_BETA}, t_end=60.0, progress=False, warm_start=True)
    args.update(kw)
    return sweep(vd.Params(), **args)


def test_warm_points_agree_with_cold_on_a_periodic_regime():
    cold = sweep(vd.Params(), grid={"beta": PERIODIC_BETA}, t_end=60.0, progress=False, workers=2)
    warm = _warm(workers=2)
    assert cold.ok.all() and warm.ok.all()
    assert set(cold.column("regime")) == {"stick_slip"}
    np.testing.assert_array_equal(warm.column("regime"), cold.column("regime"))
    np.testing.assert_array_equal(warm.column("section_period"), cold.column("section_period"))
    # The same attractor, measured over a shorter tail: the frequency to 1e-4, the stick-end section to 1e-4 of
    # its scale v / omega1 (no impacts at these mass ratios).
    np.testing.assert_allclose(warm.column("frequency"), cold.column("frequency"), rtol=1e-4)
    p = vd.Params()
    for w, c in zip(warm.section("stick_x1"), cold.section("stick_x1")):
        assert w.size >= 16 and c.size >= 16 and warm.column("impacts_per_cycle").max() == 0
        np.testing.assert_allclose(w[-1], c[-1], atol=1e-4 * p.v / p.omega1)
    # The first point of the line is the cold one, bit for bit; the others settled at most t_end / 10 and were
    # measured over a sixth of the cold tail.
    assert warm.column("frequency")[0] == cold.column("frequency")[0]
    assert warm.settings["t_warm"] == 6.0 and warm.settings["warm_tail"] == 5.0


def test_workers_1_and_2_give_the_same_table_bitwise():
    grid = {"gap": [0.01, 0.02], "beta": PERIODIC_BETA[:3]}
    serial = _warm(grid=grid, t_end=20.0, workers=1, direction="both")
    threaded = _warm(grid=grid, t_end=20.0, workers=2, direction="both")
    assert serial.settings["executor"] == "serial" and threaded.settings["executor"] == "ThreadPoolExecutor"
    assert_same(serial, threaded)


def test_a_process_pool_gives_the_same_table_bitwise():
    grid = {"gap": [0.01, 0.02], "beta": PERIODIC_BETA[:3]}
    threaded = _warm(grid=grid, t_end=20.0, workers=2)
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as ex:
        in_processes = _warm(grid=grid, t_end=20.0, executor=ex)
    assert in_processes.settings["executor"] == "ProcessPoolExecutor"
    assert_same(threaded, in_processes)


def test_down_walks_each_line_from_its_last_value():
    up = _warm(t_end=20.0, workers=2)
    down = _warm(t_end=20.0, workers=2, direction="down")
    cold = sweep(vd.Params(), grid={"beta": PERIODIC_BETA}, t_end=20.0, progress=False, workers=2)
    # The cold point is the first of its walk: index 0 going up, the last index going down.
    assert up.column("frequency")[0] == cold.column("frequency")[0]
    assert down.column("frequency")[-1] == cold.column("frequency")[-1]
    assert down.column("frequency")[0] != cold.column("frequency")[0]


def test_both_keeps_both_walks_and_flags_none_where_the_motion_is_periodic_everywhere():
    r = _warm(workers=2, direction="both")
    for name in ("regime", "ok", "frequency", "section_period"):
        assert name + DOWN_SUFFIX in r.table
    assert "stick_x1" + DOWN_SUFFIX in r.sections
    assert r.ok.all() and r.column("ok" + DOWN_SUFFIX).all()
    np.testing.assert_array_equal(r.column("regime"), r.column("regime" + DOWN_SUFFIX))
    assert not r.column(DIRECTIONS_DIFFER).any()
    assert r.metric_names == _warm(t_end=20.0).metric_names  # the "up" metrics, as a one-way sweep has them


def test_both_flags_the_points_where_the_walks_differ():
    r = _warm(workers=2, direction="both")
    expected = r.ok & r.column("ok" + DOWN_SUFFIX) & (r.column("regime") != r.column("regime" + DOWN_SUFFIX))
    np.testing.assert_array_equal(r.column(DIRECTIONS_DIFFER), expected)


class _InterruptAt:
    """A metric that raises KeyboardInterrupt (as Ctrl-C would) at one mass ratio."""

    def __init__(self, beta: float) -> None:
        self.beta = beta

    def __call__(self, r: vd.Result) -> float:
        if r.params.beta == pytest.approx(self.beta, rel=1e-12):
            raise KeyboardInterrupt
        return r.params.beta


def test_an_interrupted_line_keeps_its_finished_points():
    betas = [0.60, 0.65, 0.70, 0.75, 0.80]
    with pytest.warns(RuntimeWarning, match="sweep interrupted: 2 of 10 points done"):
        r = sweep(vd.Params(), grid={"gap": [0.01, 0.02], "beta": betas}, t_end=4.0, y0=KICK, progress=False,
                  workers=1, warm_start=True, metrics={"beta_seen": _InterruptAt(0.70)})
    assert r.interrupted and len(r) == 10
    np.testing.assert_array_equal(r.ok, [True, True] + [False] * 8)
    assert set(r.column("error")[~r.ok]) == {"interrupted"}
    np.testing.assert_allclose(r.column("beta_seen")[:2], betas[:2])


def test_a_warm_result_pickles_with_read_only_arrays():
    r = _warm(t_end=20.0, workers=2, direction="both")
    back = pickle.loads(pickle.dumps(r))
    assert_same(r, back)
    for col in back.table.values():
        assert not col.flags.writeable
    for arrays in back.sections.values():
        assert all(not a.flags.writeable for a in arrays)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(points=[{"beta": 0.3}], warm_start=True), "warm_start = True is out of range with points"),
        (dict(grid={"beta": [0.3]}, t_warm=5.0), "out of range without warm_start"),
        (dict(grid={"beta": [0.3]}, direction="both"), "out of range without warm_start"),
        (dict(grid={"beta": [0.3]}, warm_start=True, direction="sideways"), "direction = 'sideways' is out of range"),
        (dict(grid={"beta": [0.3]}, warm_start=True, t_warm=-1.0), r"t_warm = -1.0 is out of range: must lie in \[0"),
        (dict(grid={"beta": [0.3]}, warm_start=True, t_warm=100.0), r"t_warm = 100.0 is out of range"),
        (dict(grid={"beta": [0.3]}, warm_start=True, warm_tail=0.003), "warm_tail = 0.003 is out of range"),
        (dict(grid={"beta": [0.3]}, warm_start=True, warm_tail=6.0), r"at most a cold tail"),
        (dict(grid={"beta": [0.3]}, warm_tail=1.0), "out of range without warm_start"),
        (dict(grid={"beta": [0.3]}, warm_start=1), "warm_start = 1 has type int"),
        (dict(grid={"beta": [0.3]}, warm_start=True, confirm_irregular=None), "confirm_irregular = None has type"),
    ],
)
def test_bad_warm_start_arguments_are_refused(kwargs, message):
    """The one rule: of the right type out of range a ValueError, of the wrong type a TypeError, naming them."""
    with pytest.raises(TypeError if "has type" in message else ValueError, match=message):
        sweep(vd.Params(), t_end=10.0, progress=False, **kwargs)


def test_warm_and_cold_agree_on_a_small_grid_where_one_attractor_is_reached():
    """Readings only once settled: on 18 points of the paper's case (beta 0.1, 0.45 and 1.5 x gap 5-35 mm, 60 s)
    warm and cold read the same regime at 95 % of the points or more, though the warm tails are a sixth as long
    and the unsettled ones are extended."""
    grid = {"beta": [0.1, 0.45, 1.5], "gap": list(np.linspace(0.005, 0.035, 6))}
    cold = sweep(vd.Params(), grid=grid, t_end=60.0, progress=False, workers=2)
    warm = sweep(vd.Params(), grid=grid, t_end=60.0, progress=False, workers=2, warm_start=True)
    assert cold.ok.all() and warm.ok.all()
    assert np.mean(cold.column("regime") == warm.column("regime")) >= 0.95
    assert len(set(cold.column("regime"))) >= 3  # slip-only, stick-slip and irregular points among them


def test_where_warm_and_cold_differ_two_attractors_coexist():
    """At beta 1.15, gap 11 mm the run from rest settles on stick-slip without impact, while the warm walk from the
    gap-5-mm point carries an impacting orbit there. Shooting from the warm walk's ending (find_periodic_orbit)
    finds that orbit stable (period 1, one blow per period): two attractors coexist, and each sweep reads its
    own correctly."""
    from vibrodrill.studies.orbits import first_touches

    grid = {"beta": [1.15], "gap": [0.005, 0.011]}
    cold = sweep(vd.Params(), grid=grid, t_end=60.0, progress=False, workers=1)
    warm = sweep(vd.Params(), grid=grid, t_end=60.0, progress=False, workers=1, warm_start=True)
    assert cold.column("regime")[1] == "stick_slip" and cold.column("impacts_per_cycle")[1] == 0
    assert warm.column("regime")[1] == "periodic_vibro_impact"
    p0, p = cold.params[0], cold.params[1]
    assert p0 is not None and p is not None
    start = vd.simulate(p0, t_end=60.0, t_eval=[]).y_end
    walked = vd.simulate(p, t_end=60.0, y0=start, t_eval=[])
    z = walked.events.state[first_touches(walked, p)[-1]][[0, 2, 3]]
    orbit = vd.find_periodic_orbit(p, z0=z, n_impacts=1)
    assert orbit.stable and orbit.events.count("contact_on") == 1
