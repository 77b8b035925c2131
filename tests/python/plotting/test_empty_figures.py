"""A figure with no data says so on the canvas: an impact section without impacts, a branch without orbits."""

from __future__ import annotations

import numpy as np
import pytest

import vibrodrill as vd

pytest.importorskip("matplotlib")

from vibrodrill.plotting import bifurcation_figure, plot_branch


def _texts(ax) -> str:
    return " ".join(t.get_text() for t in ax.texts)


def test_an_impact_section_without_impacts_says_so_and_drops_its_ticks():
    """impact = False: no contact can happen (eq 6 switched off), so the impact panel is empty by construction."""
    sw = vd.sweep(vd.Params(impact=False), grid={"m2": [90.0, 110.0]}, t_end=4.0, progress=False)
    fig = bifurcation_figure(sw, "m2")
    top, bottom = fig.axes
    assert "no impact at any of the 2 settled points" in _texts(top) and len(top.get_yticks()) == 0
    assert _texts(bottom) == "" and len(bottom.get_yticks()) > 0  # the stick section has data: no note


def test_a_branch_without_orbits_says_why_on_the_canvas():
    b = vd.continue_orbit(vd.Params(v_cr=3, m2=150), "gap", np.linspace(0.02, 0.025, 3), progress=False)
    assert all(o is None for o in b.orbits) and all("no impact" in f for f in b.failures)
    ax = plot_branch(b)
    assert "no periodic orbit found at any of the 3 values" in _texts(ax) and "no impact" in _texts(ax)


def test_a_long_time_history_draws_each_cycles_range_not_a_solid_block():
    """60 s of the paper's case is about 280 cycles: the overview draws bands of each quantity's range per bin
    (no curve through every sample), the last-second panel the curves themselves."""
    from matplotlib.collections import PolyCollection

    from vibrodrill.plotting import plot_run

    r = vd.simulate(vd.Params(), t_end=60.0)
    fig = plot_run(r)
    overview, overview_velocity, tail = fig.axes[0], fig.axes[1], fig.axes[2]  # each time panel has a twin axis
    assert sum(isinstance(c, PolyCollection) for c in overview.collections) == 2  # the bit's band, the striker's
    drawn = [len(line.get_xdata()) for ax in (overview, overview_velocity) for line in ax.get_lines()]
    assert max(drawn) < 1000  # bins, not the 60001 samples
    assert any(len(line.get_xdata()) > 900 for line in tail.get_lines())  # 1 s of 1-ms samples, drawn
