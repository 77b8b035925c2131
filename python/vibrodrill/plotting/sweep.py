"""Figures of sweeps and continuations: bifurcation diagrams and continued branches."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._support.checks import require
from ..studies.orbits import Branch
from ..studies.sweep import DIRECTIONS_DIFFER, DOWN_SUFFIX, SECTION_AT_SLIP, SECTIONS, SweepResult
from ._mpl import no_data, pyplot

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
        of ``x1'`` where the bit never sticks) [mm]. For a warm sweep with ``direction="both"`` the two walks
        are drawn in two colours and the points where they differ are marked at the top.
    ax : matplotlib Axes, optional
        Where to draw (a new figure otherwise).

    Returns
    -------
    matplotlib Axes
    """
    require("sweep_result", sweep_result, SweepResult)
    if section not in SECTIONS:
        raise ValueError(f"section = {section!r} is out of range: must be one of {list(SECTIONS)}")
    x, xlabel = _axis(sweep_result, axis, "axis")
    ylabel, yscale = SECTION_LABELS[section]
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    samples = sweep_result.section(section)
    ok = sweep_result.ok
    down = sweep_result.sections.get(section + DOWN_SUFFIX)
    everywhere = np.ones(len(samples), dtype=bool)
    groups: list[tuple[np.ndarray, tuple[np.ndarray, ...], str, str]]
    if down is not None:  # a warm sweep both ways: one colour per walk, the section definition aside
        groups = [
            (everywhere, samples, "k", f"walking up in {axis}"),
            (everywhere, down, "tab:orange", f"walking down in {axis}"),
        ]
    elif section == "stick_x1":
        at_slip = np.asarray(sweep_result.column(SECTION_AT_SLIP), dtype=bool)
        groups = [
            (at_slip, samples, "k", "at stick end (slip event)"),
            (~at_slip, samples, "tab:blue", "at upward $\\dot x_1 = 0$ (no stick)"),
        ]
    else:
        groups = [(everywhere, samples, "k", "at each impact (contact on)")]
    drawn = _draw_groups(ax, x, groups, yscale)
    empty = np.array([s.size == 0 for s in samples], dtype=bool)
    _mark(ax, x, ok & empty, 0.03, "|", "tab:gray", 5,
          "no impact" if section == "impact_velocity" else "no cycle (steady sliding)")
    if not drawn:
        what = "no impact" if section == "impact_velocity" else "no stick-slip cycle (steady sliding)"
        why = f"{what} at any of the {int(np.sum(ok))} settled points" if np.any(ok) else "no point ran"
        no_data(ax, f"{why}: this section is empty")
    _mark(ax, x, ~ok, 0.02, "x", "tab:red", 4, "failed run")
    if DIRECTIONS_DIFFER in sweep_result.table:
        _mark(ax, x, np.asarray(sweep_result.column(DIRECTIONS_DIFFER), dtype=bool), 0.97, "v", "tab:purple", 4,
              "up and down walks differ")
    _label_section_axes(ax, x, xlabel, ylabel, sweep_result.settings)
    return ax


def _draw_groups(ax: Any, x: np.ndarray, groups: list[tuple[np.ndarray, Any, str, str]], yscale: float) -> int:
    """Each group's section values as dots over its points' ``x`` (one legend entry a group); the points drawn."""
    drawn = 0
    for mask, group, color, label in groups:
        chosen = [(xi, s) for xi, s, m in zip(x, group, mask) if m and s.size]
        if not chosen:
            continue
        drawn += len(chosen)
        xs = np.concatenate([np.full(s.size, xi) for xi, s in chosen])
        ys = yscale * np.concatenate([s for _, s in chosen])
        ax.plot(xs, ys, ls="none", marker=".", markersize=1.5, markeredgewidth=0, color=color, alpha=0.8,
                rasterized=True)
        ax.plot([], [], ls="none", marker=".", markersize=6, color=color, label=label)  # legend entry
    return drawn


def _label_section_axes(ax: Any, x: np.ndarray, xlabel: str, ylabel: str, settings: Any) -> None:
    """Axis labels, the parameter range with a 1 % margin, the window read as the title, the legend above."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if x.size > 1 and np.ptp(x) > 0:
        pad = 0.01 * float(np.ptp(x))
        ax.set_xlim(float(np.min(x)) - pad, float(np.max(x)) + pad)
    t = settings
    title = f"section, t = {t['t_settle']:g}-{t['t_end']:g} s" if t.get("warm_start") else (
        f"Poincare section, t = {t['t_settle']:g}-{t['t_end']:g} s")
    if t.get("warm_start"):
        title += f"; warm: {t['warm_tail']:g} s after <= {t['t_warm']:g} s"
    ax.set_title(title, loc="right", fontsize=9)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), fontsize=8, ncol=3, frameon=False, borderaxespad=0.2,
              handletextpad=0.3)


def plot_branch(branch: Branch, ax: Any = None, sweep_result: SweepResult | None = None) -> Any:
    """A continued periodic-orbit branch on a bifurcation diagram: the bit velocity at first touch against the
    parameter, solid where the orbit is stable, dashed where unstable, with the detected bifurcations marked; a
    brute-force ``sweep_result`` over the same axis is drawn underneath as dots (its impact section).
    """
    require("branch", branch, Branch)
    if sweep_result is not None:
        require("sweep_result", sweep_result, SweepResult)
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    label, scale = AXIS_LABELS[branch.axis]
    if sweep_result is not None:
        xs: list[float] = []
        vs: list[float] = []
        for x, sec in zip(sweep_result.column(branch.axis), sweep_result.sections["impact_velocity"]):
            xs += [scale * x] * len(sec)
            vs += list(sec)
        ax.plot(xs, vs, ",", color="0.55", label="simulated (sweep): bit velocity at each impact")
    x = scale * branch.values
    y = np.array([o.z[1] + o.params.v if o is not None else np.nan for o in branch.orbits])
    stable = np.array([bool(o.stable) if o is not None else False for o in branch.orbits])
    ys = np.where(stable, y, np.nan)
    yu = np.where(~stable & np.isfinite(y), y, np.nan)
    ax.plot(x, ys, "-", color="tab:blue", lw=1.8, label="periodic orbit, stable")
    ax.plot(x, yu, "--", color="tab:red", lw=1.4, label="periodic orbit, unstable")
    marks = {"period_doubling": "v", "fold": "s", "neimark_sacker": "D", "grazing": "x"}
    # an arclength branch can fold back (values not monotonic): mark its located points at their own orbits
    located = [(pt.value, pt.kind, pt.orbit.z[1] + pt.orbit.params.v) for pt in branch.points]
    for v, kind, yv in located or [(v, k, np.interp(v, branch.values, np.nan_to_num(y, nan=np.nanmean(y))))
                                   for v, k in branch.bifurcations]:
        ax.plot(scale * v, yv, marks[kind], color="k", ms=7, label=kind.replace("_", " "))
    ax.set_xlabel(label)
    ax.set_ylabel("bit velocity $\\dot x$ at first touch [m/s]")
    if not np.any(np.isfinite(y)) and not (sweep_result is not None and vs):
        reasons = sorted({f.split(":", 1)[-1].strip() for f in branch.failures if f})
        no_data(ax, f"no periodic orbit found at any of the {branch.values.size} values"
                + (f":\n{reasons[0]}" if len(reasons) == 1 else " (Branch.failures says why at each)"))
        if branch.values.size:
            ax.set_xlim(scale * float(np.min(branch.values)), scale * float(np.max(branch.values)) or 1.0)
        return ax
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8, loc="best")
    return ax


def bifurcation_figure(sweep_result: SweepResult, axis: str, section: str = "both") -> Any:
    """A figure of one or both Poincare sections (``"impact_velocity"``, ``"stick_x1"`` or ``"both"``) of a
    sweep over ``axis``, stacked with a shared horizontal axis."""
    require("sweep_result", sweep_result, SweepResult)
    if section not in (*SECTIONS, "both"):
        raise ValueError(f"section = {section!r} is out of range: must be one of {[*SECTIONS, 'both']}")
    _axis(sweep_result, axis, "axis")  # before a figure is opened
    plt = pyplot()
    chosen = SECTIONS if section == "both" else (section,)
    fig, axs = plt.subplots(
        len(chosen),
        1,
        figsize=(9, 3.6 * len(chosen) + 0.4),
        sharex=True,
        constrained_layout=True,
        squeeze=False,
    )
    for ax, name in zip(axs[:, 0], chosen):
        plot_bifurcation(sweep_result, axis, name, ax=ax)
    if len(chosen) > 1:
        for ax in axs[:-1, 0]:
            ax.set_xlabel("")
    return fig


def _mark(ax: Any, x: np.ndarray, where: np.ndarray, height: float, marker: str, color: str, size: float,
          label: str) -> None:
    """Markers at the points ``x[where]``, at ``height`` of the axes (0 bottom, 1 top), when there are any."""
    if np.any(where):
        ax.plot(x[where], np.full(int(np.sum(where)), height), ls="none", marker=marker, color=color,
                markersize=size, transform=ax.get_xaxis_transform(), label=label)
