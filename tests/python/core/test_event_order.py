"""The explicit pairs keep their order through events: event states from a real step of the method, the
event sequence kept over the whole tolerance ladder, and ``method="auto"`` choosing the pair by tolerance.

The two predictable scenes of the work-precision study (docs/performance.md, section 2): the stick-slip cycle
without impact, 10 s, and the first second with impact, both from a state on the attractor. (Over 10 s with impact
the motion is irregular and no final state is predictable.)
"""

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.core.options import HIGH_ORDER_RTOL

PAIRS = ("dopri5", "verner", "fehlberg8")
LADDER = (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)
SCENES = {"no_impact": (False, 10.0), "impact_1s": (True, 1.0)}


@pytest.fixture(scope="module", params=sorted(SCENES))
def scene(request):
    """(name, params, y0, t_end, reference run, amplitude per component)."""
    impact, t_end = SCENES[request.param]
    p = vd.Params(impact=impact)
    y0 = vd.simulate(p, t_end=40.0, t_eval=[], method="bdf").y_end  # on the attractor
    # Fehlberg 7(8) and Verner 6(5) at rtol 1e-14 agree to 8e-12 of the amplitude here (bench/work_precision.py)
    ref = vd.simulate(p, t_end=t_end, y0=y0, t_eval=np.linspace(0.0, t_end, 2001), method="fehlberg8",
                      rtol=1e-14, atol=1e-16)
    return request.param, p, y0, t_end, ref, np.abs(ref.y).max(axis=0)


def final_error(r, ref, amplitude):
    return float(np.max(np.abs(r.y_end - ref.y_end) / amplitude))


@pytest.mark.parametrize("method", PAIRS)
def test_each_pairs_final_state_falls_with_the_tolerance_through_the_events(scene, method):
    # Fact (cross-check against a tight reference): with event states from the dense output every pair's final
    # state stalled near 1e-7 on the stick-slip cycle (Fehlberg 7(8) at 1e-5); re-integrated, it falls with the
    # tolerance to within 1e-10 of the amplitude at rtol 1e-12 (measured 4e-14 to 3e-11), at least 100x below its
    # error at rtol 1e-8, on both scenes.
    _, p, y0, t_end, ref, amplitude = scene
    e = {rtol: final_error(vd.simulate(p, t_end=t_end, y0=y0, t_eval=[], method=method, rtol=rtol,
                                       atol=1e-2 * rtol), ref, amplitude) for rtol in (1e-8, 1e-12)}
    assert e[1e-12] < 1e-10, e
    assert e[1e-8] > 100 * e[1e-12], e


def test_fehlberg_from_the_dense_output_stalls_where_the_reintegrated_run_converges(scene):
    # Fact (what the re-integration buys): at rtol 1e-12 Fehlberg 7(8) restarted from ARKODE's degree-5 dense output
    # at each event ends more than 1e-9 of the amplitude off (measured 1.5e-8 and 2.3e-8), 100x worse than with the
    # event states re-integrated.
    _, p, y0, t_end, ref, amplitude = scene
    run = {flag: vd.simulate(p, t_end=t_end, y0=y0, t_eval=[], method="fehlberg8", rtol=1e-12, atol=1e-14,
                             reintegrate_events=flag) for flag in (True, False)}
    assert run[True].settings["reintegrate_events"] and not run[False].settings["reintegrate_events"]
    dense, real = final_error(run[False], ref, amplitude), final_error(run[True], ref, amplitude)
    assert dense > 1e-9 and dense > 100 * real, (dense, real)


@pytest.mark.parametrize("method", ["auto", *PAIRS, "adams", "bdf"])
def test_no_event_is_missed_and_the_sequence_holds_over_the_tolerance_ladder(scene, method):
    # Issue 11's target: no event missed and no change of the event sequence at any tolerance from 1e-4 to 1e-12
    # on the scenes whose motion is not chaotic; the event times within 100 rtol s of the reference's (BDF's within
    # 1000 rtol: at the tight end it is off by up to 130 rtol, less accurate than its tolerance there,
    # docs/performance.md).
    name, p, y0, t_end, ref, _ = scene
    slack = 1e3 if method == "bdf" else 100.0
    for rtol in LADDER:
        r = vd.simulate(p, t_end=t_end, y0=y0, t_eval=[], method=method, rtol=rtol, atol=1e-2 * rtol)
        assert list(r.events.kind) == list(ref.events.kind), (name, method, rtol, len(r.events), len(ref.events))
        assert np.max(np.abs(r.events.t - ref.events.t)) < slack * rtol, (name, method, rtol)


def test_auto_picks_the_pair_by_tolerance_and_records_why():
    # Fact (docs/performance.md, section 13e): on a non-stiff scene Dormand-Prince at rtol >= 1e-5 and Verner 6(5)
    # below (the default 1e-8 included), where it is cheaper and more accurate at the same rtol; a stiff scene stays
    # BDF at any tolerance, and a pinned method is kept.
    p = vd.Params()
    for rtol, method in ((1e-4, "dopri5"), (HIGH_ORDER_RTOL, "dopri5"), (1e-6, "verner"), (1e-8, "verner"),
                         (1e-12, "verner")):
        s = vd.simulate(p, t_end=0.1, t_eval=[], rtol=rtol, atol=1e-2 * rtol).settings
        assert s["method"] == method, (rtol, s["method_choice"])
        assert s["method_choice"].startswith("non-stiff scene") and f"rtol = {rtol:g}" in s["method_choice"]
    stiff = vd.simulate(vd.Params(impact=False), t_end=0.1, t_eval=[], friction="regularised", epsilon=1e-6,
                        rtol=1e-11, atol=1e-13).settings
    assert stiff["method"] == "bdf" and stiff["method_choice"].startswith("stiff scene")
    pinned = vd.simulate(p, t_end=0.1, t_eval=[], method="dopri5", rtol=1e-12, atol=1e-14).settings
    assert pinned["method"] == "dopri5" and pinned["method_choice"] is None
