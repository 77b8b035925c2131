"""Figures of a parameter sweep: bifurcation diagrams and regime maps (matplotlib imported lazily)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .plotting import _plt
from .sweeps import REGIMES, SECTION_AT_SLIP, SECTIONS, SweepResult

#: Axis label and display scale of every sweepable parameter (value shown = scale * SI value).
AXIS_LABELS: dict[str, tuple[str, float]] = {
    "m1": ("bit mass $m_1$ [kg]", 1.0),
    "m2": ("striker mass $m_2$ [kg]", 1.0),
    "k1": ("main spring stiffness $k_1$ [N/m]", 1.0),
    "k2": ("striker spring stiffness $k_2$ [N/m]", 1.0),
    "c2": ("dashpot coefficient $c_2$ [N s/m]", 1.0),
    "v": ("drive speed $v$ [m/s]", 1.0),
    "mu": ("friction coefficient $\\mu$ [-]", 1.0),
    "g": ("gravity acceleration $g$ [m/s$^2$]", 1.0),
    "v_cr": ("critical velocity $v_{cr}$ [m/s]", 1.0),
    "gap": ("gap $\\Delta$ [mm]", 1e3),
    "k0": ("contact stiffness $k_0$ [N/m]", 1.0),
    "c0": ("contact damping $c_0$ [N s/m]", 1.0),
    "beta": ("mass ratio $\\beta = m_2/m_1$ [-]", 1.0),
    "frequency_ratio": ("frequency ratio $\\omega_2/\\omega_1$ [-]", 1.0),
}
#: Label and display scale of each Poincare section.
SECTION_LABELS: dict[str, tuple[str, float]] = {
    "impact_velocity": ("bit velocity $\\dot x$ at impact [m/s]", 1.0),
    "stick_x1": ("bit displacement $x_1$ [mm]", 1e3),
}
#: Colour of each regime in a regime map ("failed": a point with ok = False).
REGIME_COLORS: dict[str, str] = {
    "slip_only": "#9ecae1",
    "stick_slip": "#3182bd",
    "periodic_vibro_impact": "#31a354",
    "weak_impact_extra_oscillation": "#a1d99b",
    "multi_cycle": "#756bb1",
    "irregular": "#fd8d3c",
    "failed": "#bdbdbd",
}


def _axis(sweep_result: SweepResult, name: str, arg: str) -> tuple[np.ndarray, str]:
    if name not in sweep_result.axes:
        raise ValueError(
            f"{arg} = {name!r} is out of range: must be a swept axis, one of {list(sweep_result.axes)}"
        )
    label, scale = AXIS_LABELS[name]
    return scale * np.asarray(sweep_result.column(name)), label


def plot_bifurcation(
    sweep_result: SweepResult, axis: str, section: str = "impact_velocity", ax: Any = None
) -> Any:
    """Bifurcation diagram: every Poincare-section sample of every point against the swept parameter.

    Parameters
    ----------
    sweep_result : SweepResult
        A sweep over ``axis`` (other axes, if any, are drawn on top of each other).
    axis : str
        The swept parameter on the horizontal axis.
    section : {"impact_velocity", "stick_x1"}
        Bit velocity at each impact [m/s], or bit displacement at each stick end (or upward zero crossing
        of ``x1'`` where the bit never sticks) [mm].
    ax : matplotlib Axes, optional
        Where to draw (a new figure otherwise).

    Returns
    -------
    matplotlib Axes
    """
    if section not in SECTIONS:
        raise ValueError(f"section = {section!r} is out of range: must be one of {list(SECTIONS)}")
    x, xlabel = _axis(sweep_result, axis, "axis")
    ylabel, yscale = SECTION_LABELS[section]
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    samples = sweep_result.section(section)
    ok = sweep_result.ok
    if section == "stick_x1":
        at_slip = np.asarray(sweep_result.column(SECTION_AT_SLIP), dtype=bool)
        groups = [
            (at_slip, "k", "at stick end (slip event)"),
            (~at_slip, "tab:blue", "at upward $\\dot x_1 = 0$ (no stick)"),
        ]
    else:
        groups = [(np.ones(len(samples), dtype=bool), "k", "at each impact (contact on)")]
    for mask, color, label in groups:
        chosen = [(xi, s) for xi, s, m in zip(x, samples, mask) if m and s.size]
        if not chosen:
            continue
        xs = np.concatenate([np.full(s.size, xi) for xi, s in chosen])
        ys = yscale * np.concatenate([s for _, s in chosen])
        ax.plot(
            xs,
            ys,
            ls="none",
            marker=".",
            markersize=1.5,
            markeredgewidth=0,
            color=color,
            alpha=0.8,
            rasterized=True,
        )
        ax.plot([], [], ls="none", marker=".", markersize=6, color=color, label=label)  # legend entry
    empty = np.array([s.size == 0 for s in samples], dtype=bool)
    if np.any(ok & empty):
        ax.plot(
            x[ok & empty],
            np.full(int(np.sum(ok & empty)), 0.03),
            ls="none",
            marker="|",
            color="tab:gray",
            markersize=5,
            transform=ax.get_xaxis_transform(),
            label="no impact" if section == "impact_velocity" else "no cycle (steady sliding)",
        )
    if np.any(~ok):
        ax.plot(
            x[~ok],
            np.full(int(np.sum(~ok)), 0.02),
            ls="none",
            marker="x",
            color="tab:red",
            markersize=4,
            transform=ax.get_xaxis_transform(),
            label="failed run",
        )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if x.size > 1 and np.ptp(x) > 0:
        pad = 0.01 * float(np.ptp(x))
        ax.set_xlim(float(np.min(x)) - pad, float(np.max(x)) + pad)
    t = sweep_result.settings
    ax.set_title(f"Poincare section, t = {t['t_settle']:g}-{t['t_end']:g} s", loc="right", fontsize=9)
    ax.legend(
        loc="lower left",
        bbox_to_anchor=(0.0, 1.0),
        fontsize=8,
        ncol=3,
        frameon=False,
        borderaxespad=0.2,
        handletextpad=0.3,
    )
    return ax


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges half-way between sorted distinct values (one cell per value)."""
    if values.size == 1:
        h = 0.5 * abs(values[0]) if values[0] != 0 else 0.5
        return np.array([values[0] - h, values[0] + h])
    mid = 0.5 * (values[1:] + values[:-1])
    return np.concatenate(([2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]))


def plot_regime_map(sweep_result: SweepResult, x_axis: str, y_axis: str, ax: Any = None) -> Any:
    """Two-parameter map of the regime label, one coloured cell per point, with a legend.

    Parameters
    ----------
    sweep_result : SweepResult
        A sweep over exactly ``x_axis`` and ``y_axis`` (a grid, or points on one).
    x_axis, y_axis : str
        The swept parameters on the horizontal and vertical axes.
    ax : matplotlib Axes, optional
        Where to draw (a new figure otherwise).

    Returns
    -------
    matplotlib Axes
    """
    if x_axis == y_axis:
        raise ValueError(f"y_axis = {y_axis!r} is out of range: must differ from x_axis")
    x, xlabel = _axis(sweep_result, x_axis, "x_axis")
    y, ylabel = _axis(sweep_result, y_axis, "y_axis")
    others = [a for a in sweep_result.axes if a not in (x_axis, y_axis)]
    if others:
        raise ValueError(
            f"sweep_result axes {list(sweep_result.axes)} are out of range: a regime map needs a "
            f"sweep over {x_axis!r} and {y_axis!r} only (also swept: {others})"
        )
    ux, ix = np.unique(x, return_inverse=True)
    uy, iy = np.unique(y, return_inverse=True)
    categories = (*REGIMES, "failed")
    labels = [r if ok else "failed" for r, ok in zip(sweep_result.column("regime"), sweep_result.ok)]
    code = np.full((uy.size, ux.size), np.nan)
    seen = np.zeros((uy.size, ux.size), dtype=bool)
    for k, lab in enumerate(labels):
        if seen[iy[k], ix[k]]:
            raise ValueError(
                f"sweep_result is out of range: two points share the cell "
                f"{x_axis} = {x[k]:g}, {y_axis} = {y[k]:g}"
            )
        seen[iy[k], ix[k]] = True
        code[iy[k], ix[k]] = categories.index(lab)
    plt = _plt()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 5.5), constrained_layout=True)
    cmap = ListedColormap([REGIME_COLORS[c] for c in categories])
    cmap = cmap.with_extremes(bad="white")  # grid cells with no point
    norm = BoundaryNorm(np.arange(len(categories) + 1) - 0.5, len(categories))
    ax.pcolormesh(
        _edges(ux),
        _edges(uy),
        np.ma.masked_invalid(code),
        cmap=cmap,
        norm=norm,
        edgecolors="white",
        linewidth=0.3,
    )
    present = [c for c in categories if c in labels]
    handles = [
        Patch(
            facecolor=REGIME_COLORS[c],
            edgecolor="0.4",
            lw=0.5,
            label=f"{c.replace('_', ' ')} ({labels.count(c)})",
        )
        for c in present
    ]
    ax.legend(
        handles=handles,
        loc="lower left",
        bbox_to_anchor=(0.0, 1.0),
        fontsize=8,
        ncol=len(handles),
        frameon=False,
        borderaxespad=0.2,
        handlelength=1.2,
        columnspacing=1.0,
    )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return ax


def plot_branch(branch: Any, ax: Any = None, sweep_result: SweepResult | None = None) -> Any:
    """A continued periodic-orbit branch on a bifurcation diagram: the bit velocity at first touch against the
    parameter, solid where the orbit is stable, dashed where unstable, with the detected bifurcations marked; a
    brute-force ``sweep_result`` over the same axis is drawn underneath as dots (its impact section).
    """
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    label, scale = AXIS_LABELS[branch.axis]
    if sweep_result is not None:
        xs, ys = [], []
        for x, sec in zip(sweep_result.column(branch.axis), sweep_result.sections["impact_velocity"]):
            xs += [scale * x] * len(sec)
            ys += list(sec)
        ax.plot(xs, ys, ",", color="0.55", label="simulated (sweep): bit velocity at each impact")
    x = scale * branch.values
    y = np.array([o.z[1] + o.params.v if o is not None else np.nan for o in branch.orbits])
    stable = np.array([bool(o.stable) if o is not None else False for o in branch.orbits])
    ys = np.where(stable, y, np.nan)
    yu = np.where(~stable & np.isfinite(y), y, np.nan)
    ax.plot(x, ys, "-", color="tab:blue", lw=1.8, label="periodic orbit, stable")
    ax.plot(x, yu, "--", color="tab:red", lw=1.4, label="periodic orbit, unstable")
    marks = {"period_doubling": "v", "fold": "s", "neimark_sacker": "D", "grazing": "x"}
    for v, kind in branch.bifurcations:
        ax.plot(scale * v, np.interp(v, branch.values, np.nan_to_num(y, nan=np.nanmean(y))), marks[kind], color="k",
                ms=7, label=kind.replace("_", " "))
    ax.set_xlabel(label)
    ax.set_ylabel("bit velocity $\\dot x$ at first touch [m/s]")
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8, loc="best")
    return ax
