"""Two-parameter continuation of the regime boundaries (vd.continue_boundary, vd.boundaries)."""

import dataclasses

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.analysis.grid import polyline_distance
from vibrodrill.studies.boundaries import check_sides
from vibrodrill.studies.orbits import continue_orbit

STICK_CYCLE = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
PLANE = ("beta", "frequency_ratio")


@pytest.fixture(scope="module")
def pd_start():
    b = continue_orbit(STICK_CYCLE, "gap", [0.0225, 0.0245], method="arclength")
    (pd,) = [pt for pt in b.points if pt.kind == "period_doubling"]
    return pd


@pytest.fixture(scope="module")
def pd_curve(pd_start):
    return vd.continue_boundary(pd_start, axes=PLANE, box={"beta": (0.5, 0.7), "frequency_ratio": (0.65, 0.85)},
                                max_points=15)


def test_period_doubling_curve_keeps_a_multiplier_at_minus_one(pd_curve, pd_start):
    # Invariant: along the curve every point is a period-1 orbit (|P(z) - z| < 1e-9) with a multiplier at -1, and
    # the curve runs through its start, in both directions from it.
    c = pd_curve
    assert c.kind == "period_doubling" and c.axes == PLANE and c.points.shape[1] == 2 and len(c.points) >= 5
    assert c.checks.max_residual < 1e-9 and c.checks.confirmed == 1.0
    assert np.all(np.min(np.abs(c.multipliers + 1), axis=1) < 1e-6)
    start = np.array([pd_start.orbit.params.beta, pd_start.orbit.params.frequency_ratio])
    assert np.min(np.linalg.norm(c.points - start, axis=1)) < 1e-9
    inner = np.nonzero(np.all(np.isclose(c.points, start, atol=1e-9), axis=1))[0]
    assert 0 < inner[0] < len(c.points) - 1
    assert c.points.flags.writeable is False


#: How far a corrected point of a curve may lie off the true curve in the unit box: the corrector stops at
#: |g| < 1e-9 and |P(z) - z| < 1e-10 with O(1) gradients, so 1e-8 holds it with room (the chord error is 1e-4).
_CORRECTED = 1e-8


def _chord_errors(pts: np.ndarray) -> np.ndarray:
    """The chord error (sagitta) of each segment of the polyline through ``pts``: an arc of curvature kappa
    leaves its chord of length h by at most (h/2)**2 kappa / (1 + sqrt(1 - (h kappa / 2)**2)), about
    h**2 kappa / 8. The curvature is that of the circle through three consecutive points, the largest of the
    estimates at the segment's ends and their neighbours (it varies along the curve). A point of the same curve
    found from another seed falls anywhere between two vertices, so its distance from the polyline is anything
    up to this: the test's bound is that of its own step, not a guess (on the period-doubling curve, steps up
    to 0.058 of the box and kappa 0.39, it is 1.5e-4)."""
    a, b, c = pts[:-2], pts[1:-1], pts[2:]
    cross = np.abs((b - a)[:, 0] * (c - b)[:, 1] - (b - a)[:, 1] * (c - b)[:, 0])
    sides = np.linalg.norm(b - a, axis=1) * np.linalg.norm(c - b, axis=1) * np.linalg.norm(c - a, axis=1)
    kappa = np.concatenate([[0.0], 2 * cross / sides, [0.0]])  # per vertex; none at the two ends
    near = np.array([kappa[max(i - 1, 0):i + 3].max() for i in range(len(pts) - 1)])
    half = np.linalg.norm(np.diff(pts, axis=0), axis=1) / 2
    return half**2 * near / (1 + np.sqrt(1 - (half * near) ** 2))


def _nearest_segment(pts: np.ndarray, x: np.ndarray) -> int:
    """The segment of the polyline through ``pts`` nearest to ``x``."""
    return int(np.argmin([polyline_distance(pts[i:i + 2], x) for i in range(len(pts) - 1)]))


def test_chord_error_of_a_polyline_on_a_circle_is_the_sagitta():
    # Geometry: vertices every 0.1 rad on a circle of radius 2 (kappa 0.5); each chord's midpoint lies
    # R (1 - cos(0.05)) = 2.5e-3 from the arc, the largest distance of the arc's points from the polyline.
    t = np.arange(0.0, 1.0, 0.1)
    pts = 2.0 * np.column_stack([np.cos(t), np.sin(t)])
    bound = _chord_errors(pts)
    sagitta = 2.0 * (1 - np.cos(0.05))
    assert np.allclose(bound, sagitta, rtol=1e-9)
    mid = 2.0 * np.array([np.cos(0.35), np.sin(0.35)])
    assert _nearest_segment(pts, mid) == 3 and abs(polyline_distance(pts, mid) - sagitta) < 1e-12


def test_boundaries_of_a_small_box_find_the_period_doubling_curve(pd_curve):
    # Cross-check: vd.boundaries seeds from its own one-parameter runs across the box and finds the curve that
    # continue_boundary followed from the gap run's located point: the same curve from a different seed.
    base = STICK_CYCLE.replace(gap=pd_curve.start.orbit.params.gap)
    box = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
    curves = vd.boundaries(base, box, resolution=3, max_points=10, progress=False)
    pds = [c for c in curves if c.kind == "period_doubling"]
    assert pds
    lo, hi = np.array(list(box.values())).T
    for c in curves:
        assert np.all((c.points >= lo) & (c.points <= hi))
    # the two seeds agree: every point of the box's curve lies on the other one, to within the chord error of that
    # curve's polyline where the point falls (in the box scaled to the unit square)
    ref = (pd_curve.points - lo) / (hi - lo)
    bound = _chord_errors(ref)
    for c in pds:
        for x in (c.points - lo) / (hi - lo):
            segment = _nearest_segment(ref, x)
            assert polyline_distance(ref, x) < bound[segment] + _CORRECTED


def test_either_side_of_the_period_doubling_curve_simulation_shows_period_one_and_period_two(pd_curve):
    # The curve's claim, checked by simulation at three points along it: a small step off the curve along its
    # normal, the period-1 orbit is stable on one side (a kicked run returns to it) and unstable on the other,
    # where the run leaves it for a motion that repeats every second impact (period 2).
    c = check_sides(pd_curve, 3)
    assert len(c.checks.sides) == 3 and c.checks.sides_agree == 1.0
    for side in c.checks.sides:
        assert side.stable[0] != side.stable[1]
        stable, unstable = (0, 1) if side.stable[0] else (1, 0)
        assert side.departure[stable] < 1 and side.departure[unstable] > 10
        assert side.alternation < 0.1
        assert side.max_multiplier[stable] < 1 < side.max_multiplier[unstable]


SLIP_CYCLE = vd.Params(gap=0.01, c0=60000.0)
NS_BOX = {"beta": (0.3, 0.5), "frequency_ratio": (0.65, 0.85)}


@pytest.fixture(scope="module")
def ns_base_and_start():
    # the slip cycle loses stability through a complex pair when its contact damping falls to c0 = 22.5 kN s/m
    b = continue_orbit(SLIP_CYCLE, "c0", [60000.0, 20000.0], method="arclength")
    (ns,) = [pt for pt in b.points if pt.kind == "neimark_sacker"]
    return ns.orbit.params, ns


@pytest.fixture(scope="module")
def ns_curve(ns_base_and_start):
    return vd.continue_boundary(ns_base_and_start[1], axes=PLANE, box=NS_BOX, max_points=12)


def test_neimark_sacker_curve_keeps_a_complex_pair_on_the_unit_circle(ns_curve):
    # Invariant: at every point a complex pair of multipliers has modulus 1 (to 1e-6), and the orbit is periodic.
    c = ns_curve
    assert c.kind == "neimark_sacker" and len(c.points) >= 10
    assert c.checks.max_residual < 1e-9 and c.checks.confirmed == 1.0
    for m in c.multipliers:
        pair = m[m.imag > 1e-9]
        assert pair.size == 1 and abs(abs(pair[0]) - 1) < 1e-6


def test_either_side_of_the_neimark_sacker_curve_simulation_returns_or_leaves(ns_curve):
    c = check_sides(ns_curve, 2)
    assert len(c.checks.sides) == 2 and c.checks.sides_agree == 1.0
    for side in c.checks.sides:
        stable, unstable = (0, 1) if side.stable[0] else (1, 0)
        assert side.departure[stable] < 1 and side.departure[unstable] > 10


def test_neimark_sacker_curve_from_a_second_seed_agrees(ns_curve, ns_base_and_start):
    # Cross-check: the curve followed from a point located on a frequency-ratio run at beta = 0.35 (a different
    # seed, away from the first start at beta = 0.4) lies on the first curve.
    base, _ = ns_base_and_start
    b = continue_orbit(base.with_ratios(beta=0.35), "frequency_ratio", [0.68, 0.76], method="arclength")
    (ns,) = [pt for pt in b.points if pt.kind == "neimark_sacker"]
    assert abs(ns.orbit.params.beta - 0.35) < 1e-12
    other = vd.continue_boundary(ns, axes=PLANE, box=NS_BOX, max_points=12)
    lo, hi = np.array(list(NS_BOX.values())).T
    ref = (ns_curve.points - lo) / (hi - lo)
    overlap = [x for x in (other.points - lo) / (hi - lo) if ref[:, 0].min() <= x[0] <= ref[:, 0].max()]
    assert len(overlap) >= 3
    for x in overlap:
        assert polyline_distance(ref, x) < 1e-3


def test_bad_arguments(pd_start):
    with pytest.raises(ValueError, match="kind = 'cusp' is out of range"):
        vd.continue_boundary(pd_start, "cusp", axes=PLANE)
    with pytest.raises(ValueError, match="axes"):
        vd.continue_boundary(pd_start, axes=("beta", "beta"))
    with pytest.raises(ValueError, match="box"):
        vd.continue_boundary(pd_start, axes=PLANE, box={"beta": (0.7, 0.5), "frequency_ratio": (0.6, 0.9)})
    with pytest.raises(ValueError, match="axes"):
        vd.boundaries(STICK_CYCLE, {"beta": (0.5, 0.7)})
    with pytest.raises(ValueError, match="resolution = 1 is out of range"):
        vd.boundaries(STICK_CYCLE, {"beta": (0.5, 0.7), "frequency_ratio": (0.6, 0.9)}, resolution=1)


def test_impact_grazing_curve_bounds_the_impacting_orbit():
    # The slip cycle's blow weakens as the dashpot c2 grows, until the impact velocity falls to zero (the
    # impacting orbit ends at a grazing of the impact, where arclength stops). Followed in (beta, frequency_ratio)
    # the grazing curve keeps the impact velocity at IMPACT_GRAZING_VELOCITY exactly (its row is exact), and a
    # small step off it the impacting orbit strikes on one side and is gone (or strikes slower) on the other.
    from vibrodrill.studies.orbits import IMPACT_GRAZING_VELOCITY

    b = continue_orbit(SLIP_CYCLE, "c2", [250.0, 750.0], method="arclength")
    assert b.stopped.startswith("step below min_step (the impact velocity falls to zero")
    (g,) = [pt for pt in b.points if pt.kind == "grazing" and pt.margin == "impact"]
    assert 250 < g.value < b.values.max() and abs(g.orbit.z[2] - IMPACT_GRAZING_VELOCITY) < 1e-9
    c = vd.continue_boundary(g, axes=PLANE, box=NS_BOX, max_points=12)
    assert c.kind == "grazing" and c.margin == "impact" and len(c.points) >= 10
    np.testing.assert_allclose(c.z[:, 2], IMPACT_GRAZING_VELOCITY, atol=1e-9)
    assert c.checks.max_residual < 1e-9
    c = check_sides(c, 2)
    assert len(c.checks.sides) == 2 and c.checks.sides_agree == 1.0


def test_fold_curve_and_either_side_of_it_the_pair_of_orbits_exists_on_one_side_only():
    # The slip cycle's fold in mu (test_arclength), followed in (beta, frequency_ratio): a multiplier stays at +1
    # along it, and a small step off it the stable/unstable pair it joins is found by shooting on one side only
    # (on the other, shooting fails or lands three times farther away, and a simulation drifts farther).
    b = continue_orbit(SLIP_CYCLE, "mu", [0.72, 0.8], method="arclength", max_step=0.3)
    (fold,) = [pt for pt in b.points if pt.kind == "fold"]
    c = vd.continue_boundary(fold, axes=PLANE, box=NS_BOX, max_points=10)
    assert c.kind == "fold" and len(c.points) >= 10 and c.checks.confirmed == 1.0
    assert np.all(np.min(np.abs(c.multipliers - 1), axis=1) < 1e-6)
    c = check_sides(c, 2)
    assert len(c.checks.sides) == 2 and c.checks.sides_agree == 1.0


def test_ctrl_c_while_following_the_curves_returns_those_finished(monkeypatch, pd_curve):
    # A Ctrl-C in the curves stage keeps the curves finished: the first start's curve is kept, the interrupt
    # on the next start ends the work with a warning that says where.
    import sys

    rb = sys.modules["vibrodrill.studies.boundaries"]
    calls = []

    def first_then_interrupt(start, *args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt  # Ctrl-C while the second curve is followed
        return dataclasses.replace(pd_curve, points=pd_curve.points[:1] + 5.0)  # far from every other start

    monkeypatch.setattr(rb, "continue_boundary", first_then_interrupt)
    base = STICK_CYCLE.replace(gap=pd_curve.start.orbit.params.gap)
    box = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
    with pytest.warns(RuntimeWarning, match="boundaries interrupted during the curves: returning the 1 curves"):
        curves = vd.boundaries(base, box, resolution=3, max_points=10, progress=False, verify=0)
    assert len(curves) == 1 and len(calls) == 2


def test_stick_grazing_curve_of_the_paper_drill_and_a_stick_on_one_side_only():
    # The paper's drill at beta = 0.4 stops slipping throughout where its lowest slip velocity reaches zero
    # (test_arclength). Followed in (beta, frequency_ratio), that margin stays zero along the curve, and one period
    # simulated from the curve's orbit a small step off it sticks on one side and not on the other.
    p = vd.Params().with_axes({"beta": 0.4, "frequency_ratio": 0.75})  # the period-0.213-s orbit (test_arclength)
    b = continue_orbit(p, "frequency_ratio", [0.75, 0.6], method="arclength")
    end = b.points[-1]
    assert end.margin == "stick"
    c = vd.continue_boundary(end, axes=PLANE, max_points=3)
    assert c.kind == "grazing" and c.margin == "stick" and len(c.points) >= 3
    assert np.all(np.abs(c.test) < 1e-9) and c.checks.max_residual < 1e-9
    c = check_sides(c, 1)
    (side,) = c.checks.sides
    assert side.agrees and [("stick" in e) for e in side.events].count(True) == 1


def _ctrl_c_in_follow(monkeypatch, after):
    """Ctrl-C (``_thread.interrupt_main``, the SIGINT path) at the ``after``-th corrector evaluation of
    continue_boundary's directions; returns the list of the directions followed."""
    import _thread
    import sys

    rb = sys.modules["vibrodrill.studies.boundaries"]
    real_follow, followed, n = rb.follow, [], [0]

    def follow(fn, *args, **kwargs):
        followed.append(1)

        def fn_with_ctrl_c(u):
            n[0] += 1
            if n[0] == after:
                _thread.interrupt_main()
            return fn(u)
        return real_follow(fn_with_ctrl_c, *args, **kwargs)

    monkeypatch.setattr(rb, "follow", follow)
    return followed


def test_ctrl_c_during_continue_boundary_returns_the_points_followed(monkeypatch, pd_start):
    # A Ctrl-C in the first direction ends the curve there: the backward direction is not followed, the points
    # found are kept (each still on the period-doubling curve) and both ends say "interrupted".
    followed = _ctrl_c_in_follow(monkeypatch, 10)
    with pytest.warns(RuntimeWarning, match=r"boundary continuation interrupted: \d+ points done"):
        c = vd.continue_boundary(pd_start, axes=PLANE, max_points=50)
    assert followed == [1] and c.checks.stopped == ("interrupted", "interrupted")
    assert len(c.points) >= 2 and c.checks.max_residual < 1e-9
    assert np.all(np.min(np.abs(c.multipliers + 1), axis=1) < 1e-6)
    start = np.array([pd_start.orbit.params.beta, pd_start.orbit.params.frequency_ratio])
    np.testing.assert_allclose(c.points[0], start, atol=1e-9)  # the curve starts at its start: one direction


def test_ctrl_c_during_a_curve_stops_boundaries_at_that_curve(monkeypatch, pd_curve):
    # A real Ctrl-C inside a curve's continuation ends the curves stage: no later seed starts a curve, and
    # boundaries returns the curves finished and the part followed of the one cut short, with the warning the
    # atlas reads.
    import sys

    rb = sys.modules["vibrodrill.studies.boundaries"]
    _ctrl_c_in_follow(monkeypatch, 30)
    real, stops = rb.continue_boundary, []

    def continue_boundary(*args, **kwargs):
        c = real(*args, **kwargs)
        stops.append(c.checks.stopped)
        return c

    monkeypatch.setattr(rb, "continue_boundary", continue_boundary)
    base = STICK_CYCLE.replace(gap=pd_curve.start.orbit.params.gap)
    box = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
    with pytest.warns(RuntimeWarning, match=r"boundaries interrupted during the curves: returning the \d+ curves "
                                            r"finished [(]the last one cut short"):
        curves = vd.boundaries(base, box, resolution=3, max_points=10, progress=False, verify=0)
    assert "interrupted" in stops[-1] and not any("interrupted" in st for st in stops[:-1])
    assert curves and sum("interrupted" in c.checks.stopped for c in curves) == 1


def test_ctrl_c_during_the_one_parameter_runs_stops_boundaries_there(monkeypatch, pd_curve):
    # With one worker the seeding lines run in the calling thread, where a Ctrl-C lands inside an arclength run
    # (which keeps its branch); that still ends boundaries in the lines stage: no curve is started after it.
    import _thread
    import sys

    lc, rb = sys.modules["vibrodrill.studies.orbits"], sys.modules["vibrodrill.studies.boundaries"]
    real_follow, n, starts = lc.follow, [0], []

    def follow(fn, *args, **kwargs):
        def fn_with_ctrl_c(u):
            n[0] += 1
            if n[0] == 5:
                _thread.interrupt_main()
            return fn(u)
        return real_follow(fn_with_ctrl_c, *args, **kwargs)

    monkeypatch.setattr(lc, "follow", follow)
    monkeypatch.setattr(rb, "continue_boundary", lambda *a, **k: starts.append(1))
    base = STICK_CYCLE.replace(gap=pd_curve.start.orbit.params.gap)
    box = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
    with pytest.warns(RuntimeWarning, match="boundaries interrupted during the one-parameter runs"):
        curves = vd.boundaries(base, box, resolution=3, max_points=10, progress=False, verify=0, workers=1)
    assert curves == () and starts == []


@pytest.mark.parametrize("box, message", [
    ({"beta": (0.5, 0.6, 0.7), "frequency_ratio": (0.6, 0.9)}, r"box\['beta'\] = \(0.5, 0.6, 0.7\) is out of range"),
    ({"beta": 0.5, "frequency_ratio": (0.6, 0.9)}, r"box\['beta'\] = 0.5 is out of range: must be a pair"),
    ({"beta": ("a", 0.7), "frequency_ratio": (0.6, 0.9)}, r"box\['beta'\]\[0\] = 'a' has type str"),
    ({"beta": (True, 0.7), "frequency_ratio": (0.6, 0.9)}, r"box\['beta'\]\[0\] = True has type bool"),
    ({"beta": (0.7, 0.5), "frequency_ratio": (0.6, 0.9)}, r"box\['beta'\] = \(0.7, 0.5\) is out of .* low < high"),
])
def test_a_bad_box_or_axes_range_names_the_argument_its_value_and_the_valid_range(pd_start, box, message):
    # Behaviour: the one strict range check (_fields.check_range) for continue_boundary's box and for the axes of
    # vd.boundaries, each error naming the argument it came from (the one rule: a TypeError for a wrong type).
    error = TypeError if "has type" in message else ValueError
    with pytest.raises(error, match=message):
        vd.continue_boundary(pd_start, axes=PLANE, box=box)
    with pytest.raises(error, match=message.replace("box", "axes", 1)):
        vd.boundaries(STICK_CYCLE, box)


def test_a_seeding_node_is_seeded_with_every_orbit_its_census_finds():
    """Cross-check: a node of the seeding grid gets the period-1 orbits of an orbit census there (the run from rest
    and SEED_LAUNCHES launches), stable or not, the one shot from the approach from rest among them, so that the
    curves found do not hang on where one run from rest ends."""
    from vibrodrill.studies.boundaries import SEED_LAUNCHES, _seed
    from vibrodrill.studies.census import orbit_census

    node = (0, 0, 0.6, 0.75)
    seeds = _seed(STICK_CYCLE, PLANE, "k2", 1, node)
    p = STICK_CYCLE.with_axes({"beta": 0.6, "frequency_ratio": 0.75}, "k2")
    census = orbit_census(p, max_period=1, launches=SEED_LAUNCHES, workers=1)
    assert len(seeds) == len([o for o in census.orbits if o.n_impacts == 1]) >= 1
    from_rest = vd.find_periodic_orbit(p)
    assert min(float(np.max(np.abs(s.z - from_rest.z))) for s in seeds) < 1e-6


def test_a_ctrl_c_inside_a_seeding_census_stops_the_seeding(monkeypatch):
    """Regression: the census turns a Ctrl-C into an interrupted result; the seeding must raise it again, else a
    serial boundaries (workers=1) went on to the next node and finished as if nothing had happened."""
    from vibrodrill.studies import boundaries as module

    class Interrupted:
        interrupted = True
        orbits = ()

    monkeypatch.setattr(module, "orbit_census", lambda *a, **k: Interrupted())
    with pytest.raises(KeyboardInterrupt):
        module._seed(STICK_CYCLE, PLANE, "k2", 1, (0, 0, 0.6, 0.75))
    with pytest.warns(RuntimeWarning, match="boundaries interrupted during seeding"):
        curves = vd.boundaries(STICK_CYCLE, {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}, resolution=2,
                               workers=1, progress=False)
    assert curves == ()
