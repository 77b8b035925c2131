"""Two-parameter continuation of the regime boundaries (vd.continue_boundary, vd.boundaries)."""

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.limit_cycle import continue_orbit
from vibrodrill.regime_boundaries import _polyline_distance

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


def test_boundaries_of_a_small_box_find_the_period_doubling_curve(pd_curve):
    # Cross-check: vd.boundaries seeds from its own one-parameter runs across the box and finds the curve that
    # continue_boundary followed from the gap run's located point: the same curve from a different seed.
    base = STICK_CYCLE.replace(gap=pd_curve.start.orbit.params.gap)
    box = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
    curves = vd.boundaries(base, box, seeds=3, max_points=10, progress=False)
    pds = [c for c in curves if c.kind == "period_doubling"]
    assert pds
    lo, hi = np.array(list(box.values())).T
    for c in curves:
        assert np.all((c.points >= lo) & (c.points <= hi))
    # the two seeds agree: every point of the box's curve lies on the other one (within 1e-4 of the box's size)
    ref = (pd_curve.points - lo) / (hi - lo)
    for c in pds:
        for x in (c.points - lo) / (hi - lo):
            assert _polyline_distance(ref, x) < 1e-4


def test_bad_arguments(pd_start):
    with pytest.raises(ValueError, match="kind = 'cusp' is out of range"):
        vd.continue_boundary(pd_start, "cusp", axes=PLANE)
    with pytest.raises(ValueError, match="axes"):
        vd.continue_boundary(pd_start, axes=("beta", "beta"))
    with pytest.raises(ValueError, match="box"):
        vd.continue_boundary(pd_start, axes=PLANE, box={"beta": (0.7, 0.5), "frequency_ratio": (0.6, 0.9)})
    with pytest.raises(ValueError, match="axes"):
        vd.boundaries(STICK_CYCLE, {"beta": (0.5, 0.7)})
    with pytest.raises(ValueError, match="seeds = 1 is out of range"):
        vd.boundaries(STICK_CYCLE, {"beta": (0.5, 0.7), "frequency_ratio": (0.6, 0.9)}, seeds=1)
