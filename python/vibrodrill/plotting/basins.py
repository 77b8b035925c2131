"""The basin map: each initial state coloured by the attractor it reaches (:func:`vibrodrill.basins`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._support.checks import require
from ..analysis.grid import cell_edges
from ..studies.basins import NO_LABEL, Basins
from ._mpl import pyplot
from .maps import REGIME_COLORS

#: Axis labels and display scales of the state components (value shown = scale * SI value).
STATE_LABELS: dict[str, tuple[str, float]] = {
    "x1": ("initial bit displacement $x_1$ [mm]", 1e3),
    "x2": ("initial striker displacement $x_2$ [mm]", 1e3),
    "x1'": ("initial bit velocity $\\dot x_1$ (relative) [m/s]", 1.0),
    "x2'": ("initial striker velocity $\\dot x_2$ (relative) [m/s]", 1.0),
}


def attractor_colors(basins_result: Basins) -> list[str]:
    """One colour per attractor: its regime's colour (``REGIME_COLORS``, the regime map's), darkened for the second
    and later attractors of one regime so that coexisting orbits of one kind stay apart."""
    from matplotlib.colors import to_hex, to_rgb

    out: list[str] = []
    seen: dict[str, int] = {}
    for a in basins_result.attractors:
        k = seen.get(a.regime, 0)
        seen[a.regime] = k + 1
        r, g, b = to_rgb(REGIME_COLORS.get(a.regime, "#bdbdbd"))
        dim = 0.55**k
        out.append(to_hex((r * dim, g * dim, b * dim)))
    return out


def plot_basins(basins_result: Basins, ax: Any = None) -> Any:
    """The basins of attraction: one cell per initial state, coloured by its attractor, with a legend naming each
    attractor (regime, period, basin share) and marking the failed cells.

    Parameters
    ----------
    basins_result : Basins
        From :func:`vibrodrill.basins`.
    ax : matplotlib Axes, optional
        Where to draw (a new figure otherwise).

    Returns
    -------
    matplotlib Axes
    """
    b = require("basins_result", basins_result, Basins)
    plt = pyplot()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 5.8), constrained_layout=True)
    (xl, sx), (yl, sy) = STATE_LABELS[b.axes[0]], STATE_LABELS[b.axes[1]]
    colors = attractor_colors(b)
    n = max(len(colors), 1)
    cmap = ListedColormap(colors or ["#ffffff"]).with_extremes(bad="white")
    norm = BoundaryNorm(np.arange(n + 1) - 0.5, n)
    labels = np.ma.masked_equal(b.labels, NO_LABEL)
    ex, ey = sx * cell_edges(b.values[0]), sy * cell_edges(b.values[1])
    ax.pcolormesh(ex, ey, labels.T, cmap=cmap, norm=norm, edgecolors="white", linewidth=0.2)
    handles = [Patch(facecolor=c, edgecolor="0.4", lw=0.5, label=f"A{a.label}: {a.description}")
               for a, c in zip(b.attractors, colors)]
    failed = int(np.sum((b.labels == NO_LABEL) & (b.errors != "interrupted")))
    if failed:
        handles.append(Patch(facecolor="white", edgecolor="0.4", lw=0.5, label=f"failed run ({failed})"))
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    s = b.settings
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), fontsize=8, ncol=2, frameon=False,
              title=f"attractor reached by t = {s['t_end']:g} s (read over {s['t_settle']:g}-{s['t_end']:g} s)",
              title_fontsize=8)
    return ax


__all__ = ["STATE_LABELS", "attractor_colors", "plot_basins"]
