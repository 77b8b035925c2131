"""The design atlas: without the census its stable region is the sweep's, with it the cells where a stable orbit
exists (a stable orbit the launch from rest misses counts, with coexistence marked; a weak-impact cell counts when its
orbit is stable); its box numbers follow from the table, the figure and the CLI write what they say, bad axes are
refused by name, Ctrl-C keeps the finished cells."""

import dataclasses
import json
import math
import warnings
from types import SimpleNamespace

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.analysis.grid import PAPER_BOX, box_numbers, cell_edges
from vibrodrill.cli import main
from vibrodrill.paper.scenes import PAPER
from vibrodrill.studies.atlas import STABLE_REGIME

#: The README's scene of a stable period-1 vibro-impact orbit (beta 0.6, ratio 0.75), and a small plane around it
#: that holds stable cells and others (checked below, so the tests cannot pass on a plane of one kind).
SCENE = vd.Params(gap=0.02, v_cr=3.0)
AXES = {"beta": (0.4, 0.6), "frequency_ratio": (0.65, 0.75)}


@pytest.fixture(scope="module")
def small_atlas():
    return vd.atlas(SCENE, axes=AXES, resolution=(3, 3), t_end=40.0, progress=False, workers=2, boundaries=False,
                    census=False)


@pytest.fixture(scope="module")
def census_atlas():
    return vd.atlas(SCENE, axes=AXES, resolution=(3, 3), t_end=40.0, progress=False, workers=2, boundaries=False,
                    lyapunov=False)


def test_without_the_census_the_stable_region_is_the_cells_the_table_calls_stable(small_atlas):
    a = small_atlas
    table = a.sweep.table
    expected = (table["ok"] & (table["regime"] == STABLE_REGIME)).reshape(3, 3)
    assert np.array_equal(a.stable, expected)
    assert 0 < int(a.stable.sum()) < a.stable.size  # both kinds present: the check can fail
    assert a.stable[2, 2]  # the README's orbit (beta 0.6, ratio 0.75) is stable periodic impact
    assert np.array_equal(a.regimes, table["regime"].reshape(3, 3))
    assert not a.stable.flags.writeable and not a.regimes.flags.writeable
    # the second panel's exponent is the sweep's column, cell by cell; on the stable periodic cells it is ~0 (along
    # the flow), never clearly positive
    assert np.array_equal(a.lyapunov, a.sweep.as_grid("lyapunov"), equal_nan=True)
    assert np.all(a.lyapunov[a.stable] < 0.1)
    assert a.settings["stable_by"] == "from_rest" and a.census is None


def test_with_the_census_every_cell_that_settles_on_a_periodic_cycle_from_rest_has_that_stable_orbit(census_atlas):
    """Cross-check of the census against the sweep: where the launch from rest settles on a period-1 vibro-impact
    cycle, shooting confirms a stable orbit there and finds the launch on it; stable by existence contains reached."""
    a = census_atlas
    by_sweep = (a.sweep.ok & (a.sweep.column("regime") == STABLE_REGIME)).reshape(3, 3)
    assert by_sweep.any()
    assert np.all(a.stable[by_sweep]) and np.all(a.reached_from_rest[by_sweep])
    assert np.all(a.stable[a.reached_from_rest])
    assert a.stable[2, 2] and a.reached_from_rest[2, 2]  # the README's orbit
    assert a.settings["stable_by"] == "existence"
    t = a.table()
    assert np.array_equal(t["stable_orbit"].reshape(3, 3), a.stable)
    assert np.all(t["orbit_max_multiplier"][t["stable_orbit"]] < 1.0)
    own = box_numbers(*a.values, a.stable, (a.box["beta"], a.box["frequency_ratio"]))
    assert {k: a.numbers[k] for k in own} == pytest.approx(own, nan_ok=True)


def test_the_atlas_counts_the_stable_orbit_at_the_box_corner_that_rest_misses():
    """The issue's cell (gap 20 mm, v_cr 3, beta 0.25, ratio 0.78): stable by existence, not reached from rest, several
    attractors coexisting; the box's share by existence is above its share reached from rest."""
    a = vd.atlas(SCENE, axes={"beta": (0.2, 0.25), "frequency_ratio": (0.76, 0.78)}, resolution=2, progress=False,
                 workers=2, boundaries=False, lyapunov=False)
    assert a.stable[1, 1] and not a.reached_from_rest[1, 1] and a.coexisting[1, 1]
    assert a.sweep.as_grid("regime")[1, 1] != STABLE_REGIME
    assert a.numbers["box_share_stable"] > 0 and a.numbers["reached_box_share_stable"] == 0
    assert a.numbers["box_cells_coexisting"] >= 1


def test_a_cell_with_the_extra_oscillation_whose_orbit_is_stable_counts_as_stable_vibro_impact():
    """At the paper's scene (gap 30 mm, v_cr 2) the striker's velocity at the cell beta 0.1, ratio 0.675 has two
    maxima a cycle (the paper's extra oscillation of its beta = 0.1 case), and its motion is a stable period-1 orbit
    with one blow and one stick per period: by the orbit it is stable vibro-impact, reached from rest, whatever label
    the curve's shape would give it."""
    a = vd.atlas(vd.Params(), axes={"beta": (0.1, 0.15), "frequency_ratio": (0.65, 0.675)}, resolution=2,
                 progress=False, workers=2, boundaries=False, lyapunov=False)
    # the striker's extra oscillation, from a run of the cell (a label of its own, or a descriptor beside the class)
    run = vd.simulate(vd.Params().with_ratios(beta=0.1, frequency_ratio=0.675), t_end=60.0)
    assert vd.summarize(run).striker_extra_oscillation
    assert a.sweep.as_grid("regime")[0, 1] in ("weak_impact_extra_oscillation", STABLE_REGIME)
    assert a.stable[0, 1] and a.reached_from_rest[0, 1]
    orbit = next(o for o in a.census.cells[0, 1].orbits if o.vibro_impact)
    assert orbit.impacts == 1 and orbit.sticks == 1 and orbit.reached_from_rest


def test_the_box_numbers_follow_from_the_table(small_atlas):
    a = small_atlas
    x, y = a.values
    st = a.stable
    ex, ey = cell_edges(x), cell_edges(y)
    # a box that is exactly one cell: its share is that cell's stability, and it holds that cell's centre only
    for i, j in [(0, 0), (2, 2)]:
        n = box_numbers(x, y, st, ((ex[i], ex[i + 1]), (ey[j], ey[j + 1])))
        assert n["box_share_stable"] == pytest.approx(float(st[i, j]))
        assert n["box_cells"] == 1 and n["box_cells_stable"] == float(st[i, j])
        assert (n["box_distance_to_stable"] == 0) == bool(st[i, j])
    # a box beyond the grid: its distance to the stable region is the distance to the nearest stable centre
    bx, by = (0.8, 0.9), (0.9, 1.0)
    n = box_numbers(x, y, st, (bx, by))
    assert math.isnan(n["box_share_stable"]) and n["box_covered"] == 0 and n["box_cells"] == 0
    X, Y = np.meshgrid(x, y, indexing="ij")
    d = np.hypot(np.maximum(bx[0] - X, 0), np.maximum(by[0] - Y, 0))
    assert n["box_distance_to_stable"] == pytest.approx(d[st].min())
    assert n["box_distance_to_unstable"] == pytest.approx(d[~st].min())
    # the atlas's own numbers: the paper's box on this plane (it overlaps the grid's top-left corner only)
    own = box_numbers(x, y, st, (a.box["beta"], a.box["frequency_ratio"]))
    assert {k: a.numbers[k] for k in own} == pytest.approx(own, nan_ok=True)
    assert a.numbers["sweep_stable_cells"] == own["stable_cells"]
    assert 0 < a.numbers["box_covered"] < 1


def test_the_paper_box_is_the_papers_claim():
    assert PAPER_BOX["frequency_ratio"] == PAPER["ratio_rule"] == (0.75, 0.8)  # section 3.2.4, eq 7
    assert PAPER_BOX["beta"] == (0.25, 0.4)  # the conclusions (section 5); section 4.2.3 says 0.25-0.5
    assert PAPER["beta_stable"][0] == PAPER_BOX["beta"][0] and PAPER["beta_stable"][1] > PAPER_BOX["beta"][1]


def test_the_figure_hatches_each_stable_cell_and_draws_the_box(small_atlas):
    from matplotlib.patches import Rectangle

    fig = vd.plotting.plot_atlas(small_atlas)
    ax = fig.axes[0]
    hatched = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_hatch()]
    assert len(hatched) == int(small_atlas.stable.sum())
    boxes = [p for p in ax.patches if isinstance(p, Rectangle) and not p.get_hatch() and p.get_linewidth() > 2]
    assert len(boxes) == 1
    (bx0, bx1), (by0, by1) = small_atlas.box["beta"], small_atlas.box["frequency_ratio"]
    assert boxes[0].get_x() == pytest.approx(bx0) and boxes[0].get_width() == pytest.approx(bx1 - bx0)
    assert boxes[0].get_height() == pytest.approx(by1 - by0)
    assert len(fig.axes) == 3  # the map, the exponent and its colour bar
    vd.plotting.pyplot().close(fig)


def test_the_figure_marks_reach_from_rest_and_coexistence_apart_from_existence(census_atlas):
    fig = vd.plotting.plot_atlas(census_atlas)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("orbit exists" in t for t in labels)
    assert any(t.startswith("stable orbit reached from rest") for t in labels)
    assert any(t.startswith("several attractors coexist") for t in labels)
    reached = [ln for ln in fig.axes[0].lines if ln.get_marker() == "o"]
    assert len(reached) == 1 and len(reached[0].get_xdata()) == int(census_atlas.reached_from_rest.sum())
    vd.plotting.pyplot().close(fig)


def test_the_cli_writes_its_files_and_exits_0(tmp_path, capsys):
    out = tmp_path / "atlas"
    code = main(["atlas", "--out", str(out), "--n", "3", "3", "--beta", "0.4", "0.6", "--ratio", "0.65", "0.75",
                 "--t-end", "40", "--workers", "2", "--no-progress", "--no-boundaries", "--set", "gap=0.02",
                 "--set", "v_cr=3"])
    assert code == 0
    assert "paper's box" in capsys.readouterr().out
    png = (out / "atlas.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000
    text = (out / "atlas.json").read_text()
    # Fact: strict, reproducible JSON: no NaN / Infinity constants, no repr of an object (a memory address)
    summary = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-standard JSON constant {c}"))
    assert " object at 0x" not in text and summary["base_params"]["gap"] == 0.02
    assert set(summary["base_params"]) == {f.name for f in dataclasses.fields(vd.Params)}
    rows = (out / "atlas.csv").read_text().splitlines()
    header = rows[0].split(",")
    cells = [dict(zip(header, r.split(","))) for r in rows[1:]]
    assert len(cells) == 9
    # the stable region by existence, from the census's column of the table
    stable = np.array([c["stable_orbit"] == "true" for c in cells]).reshape(3, 3)
    x, y = (np.array(summary["values"][k]) for k in ("beta", "frequency_ratio"))
    again = box_numbers(x, y, stable, (tuple(summary["box"]["beta"]), tuple(summary["box"]["frequency_ratio"])))
    assert summary["numbers"]["stable_cells"] == stable.sum()
    for key, value in again.items():
        assert summary["numbers"][key] == (None if math.isnan(value) else pytest.approx(value))


@pytest.mark.parametrize(
    ("axes", "resolution", "named"),
    [
        ({"betta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)}, 3, "'betta'"),
        ({"beta": (1.0, 0.1), "frequency_ratio": (0.6, 1.0)}, 3, "axes['beta']"),
        ({"beta": (0.1, 1.0)}, 3, "axes = "),
        ({"beta": (0.1, 1.0), "frequency_ratio": (0.6, float("nan"))}, 3, "axes['frequency_ratio'][1]"),
        ({"beta": (0.1, 1.0), "m2": (10.0, 50.0)}, 3, "'m2'"),
        ({"beta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)}, 1, "resolution = 1"),
        ({"beta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)}, (3, 3, 3), "resolution = (3, 3, 3)"),
    ],
)
def test_bad_axes_give_a_value_error_naming_them(axes, resolution, named):
    with pytest.raises(ValueError, match="out of range") as e:
        vd.atlas(SCENE, axes=axes, resolution=resolution, t_end=5.0, progress=False, boundaries=False)
    assert named in str(e.value)


@pytest.mark.parametrize("options", [{"nope": 1}, {"axes": {"beta": (0.1, 0.2)}}, {"base": None}])
def test_unknown_boundary_options_are_refused_before_the_sweep(options, monkeypatch):
    # Behaviour: a boundary option boundaries() does not take (or one the atlas sets itself) is a ValueError
    # naming it before any cell runs, so no work is lost.
    import vibrodrill.studies.atlas as da

    def no_sweep(*args, **kwargs):
        raise AssertionError("the sweep ran before the options were checked")

    monkeypatch.setattr(da, "sweep", no_sweep)
    key = next(iter(options))
    with pytest.raises(ValueError, match=rf"boundary_options\['{key}'\] is out of range"):
        vd.atlas(SCENE, axes=AXES, resolution=2, t_end=5.0, progress=False, boundary_options=options)


def test_a_box_off_the_axes_is_refused_by_name():
    with pytest.raises(ValueError, match=r"box = .*'gap'"):
        vd.atlas(SCENE, axes=AXES, resolution=2, t_end=5.0, box={"gap": (0.0, 0.1)}, progress=False,
                 boundaries=False)


def test_the_boundary_curves_of_the_plane_are_drawn_and_measured_against_the_box(monkeypatch):
    # vd.boundaries itself (continuation, and the simulations that confirm each curve) is tested in
    # test_boundaries.py and takes a minute; here a stand-in curve checks what the atlas does with what it returns
    asked = {}
    curve = SimpleNamespace(kind="period_doubling", points=np.array([[0.5, 0.7], [0.55, 0.72]]))

    def fake_boundaries(params, axes, **options):
        asked.update(params=params, axes=axes, **options)
        return (curve,)

    monkeypatch.setattr("vibrodrill.studies.atlas.boundary_curves", fake_boundaries)
    a = vd.atlas(SCENE, axes=AXES, resolution=2, t_end=10.0, progress=False, boundary_options={"resolution": 3},
                 census=False)
    assert asked == {"params": SCENE, "axes": AXES, "resolution": 3, "progress": False, "workers": None}
    assert a.curves == (curve,)
    # the shortest distance from the paper's box (beta 0.25-0.4, ratio 0.75-0.8) to the curve's points
    assert a.numbers["box_distance_to_period_doubling"] == pytest.approx(math.hypot(0.1, 0.05))
    fig = vd.plotting.plot_atlas(a)
    drawn = [line for line in fig.axes[0].lines if np.array_equal(line.get_xydata(), curve.points)]
    assert len(drawn) == 1 and drawn[0].get_linestyle() == "--"
    vd.plotting.pyplot().close(fig)


def test_ctrl_c_during_the_boundary_curves_keeps_the_map_and_the_curves_finished(monkeypatch):
    curve = SimpleNamespace(kind="fold", points=np.array([[0.45, 0.7]]))

    def interrupted_boundaries(base, axes, **options):  # what vd.boundaries does on Ctrl-C
        warnings.warn("boundaries interrupted during the one-parameter runs: returning the 1 curves finished",
                      RuntimeWarning, stacklevel=2)
        return (curve,)

    monkeypatch.setattr("vibrodrill.studies.atlas.boundary_curves", interrupted_boundaries)
    with pytest.warns(RuntimeWarning, match="atlas interrupted: 4 of 4 cells done, 1 boundary curves finished"):
        a = vd.atlas(SCENE, axes=AXES, resolution=2, t_end=10.0, progress=False, census=False)
    assert a.interrupted and a.curves == (curve,) and np.all(a.regimes != "")


def test_ctrl_c_keeps_the_finished_cells():
    def stop_after_three(done, total):
        if done >= 3:
            raise KeyboardInterrupt

    with pytest.warns(RuntimeWarning, match="atlas interrupted"):
        a = vd.atlas(SCENE, axes=AXES, resolution=(3, 3), t_end=20.0, progress=stop_after_three, workers=1)
    assert a.interrupted and a.curves == ()
    reached = a.regimes != ""
    assert 3 <= int(reached.sum()) < 9
    assert a.numbers["cells"] == reached.sum()
    assert not np.any(a.stable & ~reached)


def test_the_cli_on_ctrl_c_writes_the_finished_cells_and_exits_130(tmp_path, capsys, monkeypatch):
    import vibrodrill.cli.atlas as command

    real = command.atlas

    def stop_after_two(done, total):
        if done >= 2:
            raise KeyboardInterrupt

    monkeypatch.setattr(command, "atlas", lambda *a, **k: real(*a, **{**k, "progress": stop_after_two, "workers": 1}))
    out = tmp_path / "atlas"
    code = main(["atlas", "--out", str(out), "--n", "2", "2", "--t-end", "10", "--no-progress", "--set", "gap=0.02"])
    assert code == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "interrupted: 2 of 4 cells finished" in err[0] and "atlas.csv" in err[0]
    summary = json.loads((out / "atlas.json").read_text())
    assert summary["interrupted"] is True and summary["regime_counts"]["not_reached"] == 2
    rows = (out / "atlas.csv").read_text().splitlines()
    assert len(rows) == 5 and sum("interrupted" in r for r in rows[1:]) == 2
    assert (out / "atlas.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_cli_says_when_the_paper_box_lies_outside_the_plane(tmp_path, capsys):
    # Behaviour: a plane that does not reach the paper's box (beta 0.25-0.4) reports that, not "nan % stable"
    code = main(["atlas", "--out", str(tmp_path / "a"), "--n", "2", "2", "--beta", "1.0", "1.2", "--ratio", "0.6",
                 "0.7", "--t-end", "5", "--workers", "1", "--no-progress", "--no-boundaries"])
    out = capsys.readouterr().out
    assert code == 0 and "the box lies outside the plane" in out and "nan %" not in out


@pytest.mark.parametrize(("options", "named"), [({"nope": 1}, "census_options['nope']"),
                                                ({"launches": -1}, "census_options['launches']"),
                                                ({"options": {"t_launch": 1.0}}, "census_options['options']")])
def test_bad_census_options_are_refused_before_the_sweep(options, named, monkeypatch):
    import vibrodrill.studies.atlas as da

    def no_sweep(*args, **kwargs):
        raise AssertionError("the sweep ran before the options were checked")

    monkeypatch.setattr(da, "sweep", no_sweep)
    with pytest.raises((ValueError, TypeError)) as e:
        vd.atlas(SCENE, axes=AXES, resolution=2, t_end=5.0, progress=False, census_options=options)
    assert named in str(e.value)
