"""The design helper: the best feasible point of the grids, inside the bounds, confirmed by shooting."""

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.studies.design import design, impact_power

BASE = vd.Params(v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
BOUNDS = {"gap": (0.005, 0.03), "beta": (0.4, 0.8)}


def test_design_maximises_impact_power_over_feasible_points():
    d = design(BASE, BOUNDS, resolution=4, refine=1, t_end=30.0, progress=False)
    assert d.feasible_points > 0
    for ax, (lo, hi) in BOUNDS.items():
        assert lo <= d.values[ax] <= hi
    # the winner is the best feasible point of every round
    for res in d.rounds:
        ok = res.ok & (res.column("regime") == "periodic_vibro_impact")
        if ok.any():
            assert d.objective >= np.max(impact_power(res.table)[ok]) - 1e-9
    assert d.params.gap == pytest.approx(d.values["gap"])
    assert d.orbit is not None and d.stable  # shooting confirms a stable periodic vibro-impact cycle
    assert d.objective > 0


def test_design_with_a_callable_objective_and_bad_input():
    d = design(BASE, BOUNDS, objective=lambda t: -t["gap"], resolution=4, refine=0, t_end=30.0, progress=False)
    res = d.rounds[0]
    ok = res.ok & (res.column("regime") == "periodic_vibro_impact")
    assert d.values["gap"] == pytest.approx(np.min(res.column("gap")[ok]))
    with pytest.raises(ValueError, match="bounds"):
        design(BASE, {"gap": (0.03, 0.01)}, progress=False)
    with pytest.raises(ValueError, match="objective"):
        design(BASE, BOUNDS, objective="speed", progress=False)


@pytest.mark.parametrize("kwargs, message", [
    (dict(resolution=2.7), r"^resolution = 2.7 has type float: must be an integer"),
    (dict(resolution=1), r"^resolution = 1 is out of range: must be an integer >= 2"),
    (dict(refine=0.5), r"refine = 0.5 has type float: must be an integer"),
    (dict(bounds={"gap": ("0.01", "0.02")}), r"bounds\['gap'\]\[0\] = '0.01' has type str"),
    (dict(bounds={"gap": (0.01, 0.02, 0.03)}), r"bounds\['gap'\] = \(0.01, 0.02, 0.03\) is out of range"),
    (dict(bounds=[("gap", 0.01, 0.02)]), r"bounds = .* is out of range"),
    (dict(objective=3.0), r"objective = 3.0 is out of range"),
])
def test_design_arguments_are_converted_strictly(kwargs, message):
    args = {"bounds": BOUNDS, "progress": False, **kwargs}
    with pytest.raises(TypeError if "has type" in message else ValueError, match=message):
        design(BASE, **args)


def test_ctrl_c_during_a_design_sweep_stops_the_search():
    # a sweep keeps what finished on Ctrl-C and returns; the search must not go on refining a partial grid
    def stop(done: int, total: int) -> None:
        if done == 2:
            raise KeyboardInterrupt

    with pytest.warns(RuntimeWarning, match="sweep interrupted"), pytest.raises(KeyboardInterrupt):
        design(BASE, BOUNDS, resolution=3, refine=1, t_end=4.0, progress=stop, workers=1)
