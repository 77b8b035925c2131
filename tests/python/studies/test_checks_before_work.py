"""Every argument of every entry point is checked before its first simulation, including the options meant for a
later stage, and a work size over the stated bound is refused with its count and memory before anything is
allocated (``_support.checks.check_work``)."""

from __future__ import annotations

import tracemalloc
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill import _core
from vibrodrill.studies.orbits import BifurcationPoint

STICK = vd.Params(gap=0.0235, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
PLANE_BOX = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
BIG = np.linspace(0.5, 1.0, 10**4)


@pytest.fixture(scope="module")
def start() -> BifurcationPoint:
    """A located point to start a boundary from (its kind only names the test function; nothing is followed)."""
    orbit = vd.find_periodic_orbit(STICK)
    return BifurcationPoint("period_doubling", "gap", STICK.gap, orbit, 0.0, "", "", "k2")


CASES: list[tuple[str, Callable[[BifurcationPoint], Any], str]] = [
    ("atlas boundary option for the later stage", lambda s: vd.atlas(STICK, PLANE_BOX, 2, boundary_options={
        "resolution": 1}), r"boundary_options\['resolution'\] = 1 is out of range .*must be an integer >= 2"),
    ("atlas verify for the later stage", lambda s: vd.atlas(STICK, PLANE_BOX, 2, boundary_options={"verify": -1}),
     r"boundary_options\['verify'\] = -1 is out of range"),
    ("atlas boundary options without boundaries", lambda s: vd.atlas(
        STICK, PLANE_BOX, 2, boundaries=False, boundary_options={"resolution": 3}),
     r"boundary_options = \{'resolution': 3\} is out of range: only with boundaries=True"),
    ("atlas box the boundaries cannot use", lambda s: vd.atlas(STICK, {"gap": (-0.01, 0.03), "beta": (0.5, 0.7)}, 2),
     r"axes = .* is out of range: at its corner gap = -0.01"),
    ("atlas work size", lambda s: vd.atlas(STICK, PLANE_BOX, (10**4, 10**4)),
     r"resolution = \(10000, 10000\) is out of range: it asks for 100000000 cells, about 400 GB"),
    ("boundaries box against the parameters' ranges", lambda s: vd.boundaries(
        STICK, {"gap": (-0.01, 0.03), "beta": (0.5, 0.7)}),
     r"axes = .* is out of range: at its corner gap = -0.01, beta = 0.5: gap = -0.01 is out of range"),
    ("boundaries progress", lambda s: vd.boundaries(STICK, PLANE_BOX, progress="yes"), r"progress = 'yes'"),
    ("boundaries seeding size", lambda s: vd.boundaries(STICK, PLANE_BOX, resolution=2000),
     r"resolution = 2000 is out of range: it asks for 4000000 seeding orbits, about 16 GB"),
    ("continue_boundary box against the parameters' ranges", lambda s: vd.continue_boundary(
        s, axes=("gap", "beta"), box={"gap": (-0.01, 0.03), "beta": (0.5, 0.7)}),
     r"box = .* is out of range: at its corner gap = -0.01"),
    ("continue_boundary progress", lambda s: vd.continue_boundary(s, progress="yes"), r"progress = 'yes'"),
    ("continue_boundary max_points", lambda s: vd.continue_boundary(s, max_points=10**7),
     r"max_points = 10000000 is out of range: it asks for 10000000 branch points"),
    ("continue_orbit values against the parameters' ranges", lambda s: vd.continue_orbit(
        STICK, "gap", [0.02, -0.01]), r"values = \{'gap': \(-0.01, 0.02\)\} is out of range: at its corner gap"),
    ("continue_orbit arclength progress", lambda s: vd.continue_orbit(
        STICK, "gap", [0.0225, 0.0245], method="arclength", progress="yes"), r"progress = 'yes'"),
    ("sweep work size", lambda s: vd.sweep(STICK, grid={"m2": BIG, "v_cr": BIG}),
     r"grid = \{'m2': <10000 values>, 'v_cr': <10000 values>\} is out of range: it asks for 100000000 points"),
    ("basins work size", lambda s: vd.basins(STICK, {"x1": (0.0, 0.01), "x2": (0.0, 0.01)}, resolution=5000),
     r"resolution = 5000 is out of range: it asks for 25000000 cells"),
    ("design work size", lambda s: vd.design(STICK, {"m2": (80.0, 120.0), "v_cr": (0.5, 1.0), "c2": (0.1, 1.0)},
                                             resolution=200),
     r"resolution = 200 is out of range: it asks for 8000000 points"),
    ("lyapunov run's options, before the transient run", lambda s: vd.lyapunov_exponents(
        STICK, 100.0, t_transient=50.0, friction="regularised", epsilon=1e-3),
        r"friction = 'regularised'.* is out of range: lyapunov_exponents needs friction='switched'"),
    ("lyapunov run's interval against its budget, before the transient run", lambda s: vd.lyapunov_exponents(
        STICK, 100.0, t_transient=50.0, interval=1e-9), r"interval = 1e-09 is out of range \(as the Lyapunov"),
]


@pytest.mark.parametrize("what, call, message", CASES, ids=[c[0] for c in CASES])
def test_a_bad_argument_is_refused_before_the_first_simulation(monkeypatch, start, what, call, message):
    # Behaviour: the ValueError names the argument as the caller wrote it, and no run has started: the core's
    # simulate is replaced by one that counts the runs.
    runs = []

    def counted(*args: Any, **kwargs: Any) -> Any:
        runs.append(1)
        raise AssertionError(f"{what}: a simulation ran before the argument was checked")

    monkeypatch.setattr(_core, "simulate", counted)
    with pytest.raises(ValueError, match=message):
        call(start)
    assert runs == []


def test_a_sweep_grid_over_the_bound_is_refused_before_anything_is_allocated():
    # Fact: 10^4 x 10^4 grid values make 10^8 points; refused from the axis lengths alone, the call allocates
    # nothing of them (before: 2.1 GB in 8 s before any point ran).
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match=r"100000000 points, about 400 GB .* the bound is 1048576 points"):
            vd.sweep(STICK, grid={"m2": BIG, "v_cr": BIG})
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 10e6
