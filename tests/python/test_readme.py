"""The README's Python examples run as printed, in order, and their commented results are what they give."""

import contextlib
import io
import os
import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


@pytest.fixture(scope="module")
def namespace(tmp_path_factory: pytest.TempPathFactory) -> dict:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 4, "README lost its examples"
    ns: dict = {}
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("readme"))  # the examples write files (vd.save) where they run
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            for code in blocks:
                exec(compile(code, str(README), "exec"), ns)
    finally:
        os.chdir(here)
    return ns


def test_every_example_imports_what_it_uses():
    """Each block runs alone in a fresh namespace as far as its names go: it imports np and vd itself."""
    for code in re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S):
        for name, module in (("np.", "numpy"), ("vd.", "vibrodrill")):
            if name in code:
                assert f"import {module}" in code or f", {module}" in code, code[:80]


def test_notebook_example_shows_a_short_repr_and_saves_and_loads_the_run(namespace):
    r, same = namespace["r"], namespace["same"]
    assert repr(r).startswith("Result(samples=5001 at t = 0 to 5 s") and "method='verner'" in repr(r)
    assert np.array_equal(same.y, r.y) and same.settings == r.settings and same.params == r.params


def test_first_example_runs_with_the_documented_method_and_frequencies(namespace):
    r, vd = namespace["r"], namespace["vd"]
    assert r.settings["method"] == "verner" and r.settings["method_choice"]  # "# verner, and why"
    np.testing.assert_allclose(vd.natural_frequencies(vd.Params()).undamped, (29.37, 15.96), atol=0.005)
    assert namespace["q"].t.size == 0 and namespace["e"]["drive_work"] > 0


def test_sweep_example_has_one_row_per_point(namespace):
    res = namespace["res"]
    assert len(res) == 25 * 3 and res.ok.all()


def test_lyapunov_example_gives_the_floquet_rates_of_the_orbit(namespace):
    # "0.02, -8.56, -8.67, -inf 1/s: 0 along the flow, ln|mu|/T = -8.64 twice, and the stick's direction"
    orb, spec = namespace["orb"], namespace["spec"]
    rate = float(np.log(np.max(np.abs(orb.multipliers))) / orb.period)
    assert rate == pytest.approx(-8.64, abs=0.01)
    assert abs(spec.exponents[0]) < 0.05 and spec.exponents[3] == -np.inf
    np.testing.assert_allclose(spec.exponents[1:3], rate, atol=0.1)


def test_limit_cycle_example_gives_the_documented_orbit(namespace):
    orb = namespace["orb"]
    assert orb.period == pytest.approx(0.199, abs=5e-4) and orb.stable  # "# 0.199 s; |multipliers| 0.18, 0.18, ~0"
    m = np.sort(np.abs(orb.multipliers))
    assert m[0] < 1e-6 and m[1:] == pytest.approx([0.18, 0.18], abs=0.005)


def test_design_example_gives_the_documented_optimum(namespace):
    d = namespace["d"]
    # "# {'gap': 0.005, 'beta': 0.704} (k2 kept), 601 W, True" and "# |0.63|, |0.63|, ~0"
    assert d.values["gap"] == pytest.approx(0.005) and d.values["beta"] == pytest.approx(0.704, abs=5e-4)
    assert d.objective == pytest.approx(601.0, abs=1.0) and d.stable
    m = np.sort(np.abs(d.orbit.multipliers))
    assert m[0] < 1e-6 and m[1:] == pytest.approx([0.63, 0.63], abs=0.005)


def test_atlas_example_gives_the_documented_answer(namespace):
    a = namespace["atlas"]
    # "# 4 cells hold a stable orbit, 0 % of the box", "# 0: from rest, none ..." and the regime counts from rest
    assert a.numbers["stable_cells"] == 4 and a.numbers["box_share_stable"] == 0 and a.lyapunov is not None
    assert a.numbers["reached_stable_cells"] == 0 and a.numbers["sweep_stable_cells"] == 0
    assert a.summary()["regime_counts"] == {"chaotic": 1, "quasi_periodic": 5, "slip_only": 6, "stick_slip": 28}
    # the census of the box's corner at gap 20 mm: its stable period-1 orbit, not reached from rest
    (o,) = [o for o in namespace["c"].orbits if o.vibro_impact]
    assert o.stable and o.impacts == 1 and o.sticks == 1 and not o.reached_from_rest
    assert o.impact_velocity[0] == pytest.approx(2.15, abs=0.005)
    assert float(np.max(np.abs(o.multipliers))) == pytest.approx(0.622, abs=0.001)
