"""Cross-check against an independent, plain scipy implementation (tests/reference/scipy_model.py)."""

import numpy as np
import pytest
from reference.scipy_model import simulate_scipy

import vibrodrill as vd

CASES = {
    # no impact, from a compressed main spring: reversals, then stick and slip
    "no_impact": (vd.Params(impact=False), [0.1, 0.0, 0.0, 0.0]),
    # the striker launched towards the gap: impacts from the first cycle, normal-force reading
    "impact": (vd.Params(gap=0.025), [0.0, -0.06, 0.0, 0.0]),
    # the same under the literal reading of eq 4
    "impact_literal": (vd.Params(gap=0.025, added_friction="literal"), [0.0, -0.06, 0.0, 0.0]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_agrees_with_independent_scipy_model(case):
    p, y0 = CASES[case]
    t = np.linspace(0.0, 2.0, 401)
    ours = vd.simulate(p, t_end=2.0, y0=y0, t_eval=t, rtol=1e-11, atol=1e-13)
    ref = simulate_scipy(p, 2.0, y0=y0, t_eval=t, method="DOP853", rtol=1e-12, atol=1e-14)
    ref_kinds = [k for _, k, _ in ref["events"]]
    ref_times = np.array([tt for tt, _, _ in ref["events"]])
    assert len(ref_kinds) >= 2, "the scene must have events"
    assert list(ours.events.kind) == ref_kinds
    np.testing.assert_allclose(ours.events.t, ref_times, atol=1e-8)
    np.testing.assert_allclose(ours.y, ref["y"], atol=1e-6)
