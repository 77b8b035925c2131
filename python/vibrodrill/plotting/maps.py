"""The regime map: one coloured cell per parameter point, one colour per regime (``analysis.REGIMES``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .._support.checks import require
from ..analysis.grid import cell_edges
from ..analysis.measures import REGIMES
from ..studies.sweep import SweepResult
from ._mpl import pyplot
from .sweep import AXIS_LABELS

#: Colour of each regime ("failed": a run that raised, or a sweep point with ok = False; "unsettled": a point
#: whose sections had not settled by the cap, pale so that it does not read as a regime).
REGIME_COLORS: dict[str, str] = {
    "slip_only": "#9ecae1",
    "stick_slip": "#3182bd",
    "periodic_vibro_impact": "#31a354",
    "multi_cycle": "#756bb1",
    "quasi_periodic": "#fdd0a2",
    "chaotic": "#d94801",
    "irregular": "#fd8d3c",
    "unsettled": "#fee391",
    "failed": "#bdbdbd",
}


def _band(ax: Any, axis: str, lo: float, hi: float) -> None:
    """Dashed lines at ``lo`` and ``hi`` across the map (vertical on ``"x"``), labelled, if they fall inside it."""
    vertical = axis == "x"
    limits = ax.get_xlim() if vertical else ax.get_ylim()
    if not (min(limits) < hi and max(limits) > lo):
        return
    for level in (lo, hi):
        (ax.axvline if vertical else ax.axhline)(level, ls="--", lw=1.0, color="k")
    box = {"facecolor": "white", "alpha": 0.8, "lw": 0, "pad": 1.5}
    text = f"paper: {lo:g}-{hi:g}"
    if vertical:
        ax.text(hi, 0.99, text, transform=ax.get_xaxis_transform(), ha="left", va="top", fontsize=8, bbox=box)
        ax.set_xlim(*limits)
    else:
        ax.text(0.99, hi, text, transform=ax.get_yaxis_transform(), ha="right", va="bottom", fontsize=8, bbox=box)
        ax.set_ylim(*limits)


def regime_map(
    x: Sequence[float] | np.ndarray,
    y: Sequence[float] | np.ndarray,
    regimes: Sequence[str] | np.ndarray,
    x_axis: str,
    y_axis: str,
    ax: Any = None,
    bands: Mapping[str, tuple[float, float]] | None = None,
) -> Any:
    """Draw the regime of each point ``(x[k], y[k])`` as a coloured cell, with a legend counting each regime.

    Parameters
    ----------
    x, y : array_like
        The points' coordinates on two axes [SI], one cell per distinct pair (a grid, or points on one).
    regimes : sequence of str
        Each point's regime, one of ``analysis.REGIMES``.
    x_axis, y_axis : str
        The axes' names (``params.AXES``), for the labels and units.
    ax : matplotlib Axes, optional
        Where to draw (a new figure otherwise).
    bands : dict of str to (float, float), optional
        Axis name -> ``(low, high)`` [SI] to mark with dashed lines (the paper's design rules, say).

    Returns
    -------
    matplotlib Axes
    """
    x_label, x_scale = AXIS_LABELS[x_axis]
    y_label, y_scale = AXIS_LABELS[y_axis]
    xs = x_scale * np.asarray(x, dtype=float)
    ys = y_scale * np.asarray(y, dtype=float)
    labels = [str(r) for r in regimes]
    if not (xs.size == ys.size == len(labels)):
        raise ValueError(
            f"x, y, regimes have {xs.size}, {ys.size}, {len(labels)} entries which is out of range: "
            "one each per point"
        )
    for lab in labels:
        if lab not in REGIMES:
            raise ValueError(f"regime {lab!r} is out of range: must be one of {list(REGIMES)}")
    ux, ix = np.unique(xs, return_inverse=True)
    uy, iy = np.unique(ys, return_inverse=True)
    code = np.full((uy.size, ux.size), np.nan)
    seen = np.zeros((uy.size, ux.size), dtype=bool)
    for k, lab in enumerate(labels):
        if seen[iy[k], ix[k]]:
            raise ValueError(
                f"x, y are out of range: two points share the cell {x_axis} = {x[k]:g}, {y_axis} = {y[k]:g}"
            )
        seen[iy[k], ix[k]] = True
        code[iy[k], ix[k]] = REGIMES.index(lab)
    plt = pyplot()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 5.5), constrained_layout=True)
    cmap = ListedColormap([REGIME_COLORS[c] for c in REGIMES]).with_extremes(bad="white")  # white: no point
    norm = BoundaryNorm(np.arange(len(REGIMES) + 1) - 0.5, len(REGIMES))
    ax.pcolormesh(
        cell_edges(ux),
        cell_edges(uy),
        np.ma.masked_invalid(code),
        cmap=cmap,
        norm=norm,
        edgecolors="white",
        linewidth=0.3,
    )
    handles = [
        Patch(facecolor=REGIME_COLORS[c], edgecolor="0.4", lw=0.5, label=f"{c.replace('_', ' ')} ({labels.count(c)})")
        for c in REGIMES
        if c in labels
    ]
    ax.legend(
        handles=handles,
        loc="lower left",
        bbox_to_anchor=(0.0, 1.0),
        fontsize=8,
        ncol=min(len(handles), 3),
        frameon=False,
        borderaxespad=0.2,
        handlelength=1.2,
        columnspacing=1.0,
    )
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    for name, (lo, hi) in (bands or {}).items():
        if name == x_axis:
            _band(ax, "x", x_scale * lo, x_scale * hi)
        elif name == y_axis:
            _band(ax, "y", y_scale * lo, y_scale * hi)
    return ax


def plot_regime_map(
    sweep_result: SweepResult,
    x_axis: str,
    y_axis: str,
    ax: Any = None,
    bands: Mapping[str, tuple[float, float]] | None = None,
) -> Any:
    """Two-parameter map of a sweep's regimes (:func:`regime_map`; points with ``ok = False`` as ``"failed"``).

    Parameters
    ----------
    sweep_result : SweepResult
        A sweep over exactly ``x_axis`` and ``y_axis`` (a grid, or points on one).
    x_axis, y_axis : str
        The swept parameters on the horizontal and vertical axes.
    ax : matplotlib Axes, optional
        Where to draw (a new figure otherwise).
    bands : dict of str to (float, float), optional
        Ranges to mark with dashed lines, as in :func:`regime_map`.

    Returns
    -------
    matplotlib Axes
    """
    require("sweep_result", sweep_result, SweepResult)
    if x_axis == y_axis:
        raise ValueError(f"y_axis = {y_axis!r} is out of range: must differ from x_axis")
    for arg, name in (("x_axis", x_axis), ("y_axis", y_axis)):
        if name not in sweep_result.axes:
            raise ValueError(
                f"{arg} = {name!r} is out of range: must be a swept axis, one of {list(sweep_result.axes)}"
            )
    others = [a for a in sweep_result.axes if a not in (x_axis, y_axis)]
    if others:
        raise ValueError(
            f"sweep_result axes {list(sweep_result.axes)} are out of range: a regime map needs a "
            f"sweep over {x_axis!r} and {y_axis!r} only (also swept: {others})"
        )
    labels = [r if ok else "failed" for r, ok in zip(sweep_result.column("regime"), sweep_result.ok)]
    return regime_map(sweep_result.column(x_axis), sweep_result.column(y_axis), labels, x_axis, y_axis, ax, bands)
