"""The design atlas figure: the regime map from rest (:func:`.maps.regime_map`) with the stable region hatched (where
a stable orbit exists, with the census), the cells whose launch from rest reaches it and those where attractors
coexist marked, the boundary curves and the paper's box over it, and the largest Lyapunov exponent beside it."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._support.checks import require
from ..analysis.grid import cell_edges
from ..studies.atlas import Atlas
from ._mpl import pyplot
from .maps import regime_map
from .sweep import AXIS_LABELS

#: Line style of each kind of boundary curve (:func:`vibrodrill.boundaries`).
CURVE_STYLES: dict[str, dict[str, Any]] = {
    "fold": {"color": "tab:red", "ls": "-", "label": "fold (+1)"},
    "period_doubling": {"color": "tab:purple", "ls": "--", "label": "period doubling (-1)"},
    "neimark_sacker": {"color": "tab:brown", "ls": "-.", "label": "Neimark-Sacker"},
    "grazing": {"color": "k", "ls": ":", "label": "grazing"},
}
_STABLE_EDGE: dict[str, Any] = {"color": "#005a32", "lw": 2.2}
_BOX: dict[str, Any] = {"edgecolor": "#d7301f", "lw": 2.4, "facecolor": "none", "zorder": 6}


def _stable_outline(ax: Any, ex: np.ndarray, ey: np.ndarray, stable: np.ndarray) -> None:
    """The stable region's border: every cell edge between a stable cell and one that is not (or the grid's end),
    so the outline is exactly the cells, not an interpolation."""
    st = np.pad(np.asarray(stable, dtype=bool), 1)
    segments = []
    for i, j in np.argwhere(st[1:-1, 1:-1]):
        x0, x1, y0, y1 = ex[i], ex[i + 1], ey[j], ey[j + 1]
        if not st[i, j + 1]:
            segments.append([(x0, y0), (x0, y1)])
        if not st[i + 2, j + 1]:
            segments.append([(x1, y0), (x1, y1)])
        if not st[i + 1, j]:
            segments.append([(x0, y0), (x1, y0)])
        if not st[i + 1, j + 2]:
            segments.append([(x0, y1), (x1, y1)])
    if segments:
        from matplotlib.collections import LineCollection

        ax.add_collection(LineCollection(segments, zorder=5, capstyle="round", **_STABLE_EDGE))


def _hatch(ax: Any, ex: np.ndarray, ey: np.ndarray, stable: np.ndarray) -> None:
    from matplotlib.patches import Rectangle

    for i, j in np.argwhere(stable):
        ax.add_patch(Rectangle((ex[i], ey[j]), ex[i + 1] - ex[i], ey[j + 1] - ey[j], facecolor="none",
                               edgecolor=_STABLE_EDGE["color"], hatch="///", lw=0, zorder=4))


def _overlays(ax: Any, a: Atlas, sx: float, sy: float, legend: list[Any]) -> None:
    """Stable outline, boundary curves and the box, in display units, on one panel; legend handles appended."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    ex, ey = sx * cell_edges(a.values[0]), sy * cell_edges(a.values[1])
    _stable_outline(ax, ex, ey, a.stable)
    seen: set[str] = set()
    for c in a.curves:
        pts = np.asarray(c.points, dtype=float).reshape(-1, 2)
        style = dict(CURVE_STYLES.get(str(c.kind), {"color": "tab:gray", "ls": "-", "label": str(c.kind)}))
        label = style.pop("label")
        span = np.array([np.ptp(a.values[0]), np.ptp(a.values[1])])
        # a curve on a sliver of the plane (a grazing of a few points) is drawn as a mark, or it would not show
        few = bool(np.all(np.ptp(pts, axis=0) < 0.01 * span)) if len(pts) else False
        ax.plot(sx * pts[:, 0], sy * pts[:, 1], lw=2.0, zorder=7, marker="o" if few else "", ms=5, **style)
        if c.kind not in seen:
            seen.add(str(c.kind))
            legend.append(Line2D([], [], lw=2.0, label=label, **style))
    if len(a.box) == 2:
        (bx0, bx1), (by0, by1) = a.box[a.axes[0]], a.box[a.axes[1]]
        ax.add_patch(Rectangle((sx * bx0, sy * by0), sx * (bx1 - bx0), sy * (by1 - by0), **_BOX))
    ax.set_xlim(ex[0], ex[-1])
    ax.set_ylim(ey[0], ey[-1])


def _answer(a: Atlas) -> str:
    n = a.numbers
    if not n:
        return ""
    share = n["box_share_stable"]
    d_st, d_un = n["box_distance_to_stable"], n["box_distance_to_unstable"]
    if not np.isfinite(d_st):
        where = "no cell is stable periodic vibro-impact"
    elif d_st > 0:
        where = f"the stable region is {d_st:.3g} away from the box"
    else:
        where = f"nearest non-stable cell {d_un:.3g} from the box"
    by = ("a stable orbit exists (census)" if a.settings.get("stable_by") == "existence"
          else "stable from rest")
    rest = n.get("reached_box_share_stable")
    reached = f"; reached from rest: {100 * rest:.0f} %" if rest is not None and np.isfinite(rest) else ""
    return f"paper's box: {100 * share:.0f} % where {by}{reached}; {where}"


#: Cell marks of the census: the launch from rest reaches a stable orbit; several attractors coexist.
_REACHED: dict[str, Any] = {"ls": "none", "marker": "o", "ms": 6, "mfc": "white", "mec": "#005a32", "mew": 1.6}
_COEXIST: dict[str, Any] = {"ls": "none", "marker": "x", "ms": 5, "color": "#6a00a8", "mew": 1.4}


def _census_marks(ax: Any, a: Atlas, X: np.ndarray, Y: np.ndarray, sx: float, sy: float,
                  handles: list[Any]) -> None:
    """Mark the cells whose launch from rest reaches a stable orbit, and those where several attractors coexist."""
    from matplotlib.lines import Line2D

    for mask, style, label in ((a.reached_from_rest, _REACHED, "stable orbit reached from rest"),
                               (a.coexisting, _COEXIST, "several attractors coexist")):
        if mask is None:
            continue
        ax.plot(sx * X[mask], sy * Y[mask], zorder=8, **style)
        handles.append(Line2D([], [], label=f"{label} ({int(np.sum(mask))})", **style))


def plot_atlas(atlas_result: Atlas, title: str | None = None) -> Any:
    """The atlas figure: regime map with the stable region (hatched, outlined), the boundary curves and the paper's
    box; the largest Lyapunov exponent beside it when computed.

    Parameters
    ----------
    atlas_result : Atlas
        From :func:`vibrodrill.atlas`.
    title : str, optional
        The figure's title (default: the scene and the box's numbers).

    Returns
    -------
    matplotlib Figure
    """
    a = require("atlas_result", atlas_result, Atlas)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = pyplot()
    panels = 2 if a.lyapunov is not None else 1
    fig, axs = plt.subplots(1, panels, figsize=(6.6 * panels + 0.6, 6.6), constrained_layout=True, squeeze=False)
    xn, yn = a.axes
    (_, sx), (_, sy) = AXIS_LABELS[xn], AXIS_LABELS[yn]
    X, Y = np.meshgrid(a.values[0], a.values[1], indexing="ij")
    reached = a.regimes != ""
    ax = axs[0, 0]
    regime_map(X[reached], Y[reached], a.regimes[reached], xn, yn, ax=ax)
    ex, ey = sx * cell_edges(a.values[0]), sy * cell_edges(a.values[1])
    _hatch(ax, ex, ey, a.stable)
    what = ("a stable periodic vibro-impact orbit exists" if a.settings.get("stable_by") == "existence"
            else "stable periodic vibro-impact from rest")
    handles: list[Any] = [Patch(facecolor="none", edgecolor=_STABLE_EDGE["color"], hatch="///", lw=1.5,
                                label=f"{what} ({int(np.sum(a.stable))})")]
    impacts = np.nan_to_num(np.asarray(a.sweep.as_grid("impacts_per_cycle"), dtype=float)) > 0
    if np.any(impacts):  # where the striker hits the bit at all: the regimes alone do not all say
        ax.plot(sx * X[impacts], sy * Y[impacts], ls="none", marker=".", ms=2.5, color="k", zorder=3)
        handles.append(Line2D([], [], ls="none", marker=".", ms=5, color="k",
                              label=f"impacts in the tail ({int(np.sum(impacts))})"))
    _census_marks(ax, a, X, Y, sx, sy, handles)
    _overlays(ax, a, sx, sy, handles)
    if len(a.box) == 2:
        handles.append(Patch(label="paper's box (sec. 3.2.4, 5)", **{k: v for k, v in _BOX.items() if k != "zorder"}))
    regimes = ax.get_legend()  # the map's regime legend, with its counts: moved below the figure with the rest
    handles = [*regimes.legend_handles, *handles]
    regimes.remove()
    if a.lyapunov is not None:
        from matplotlib.colors import TwoSlopeNorm

        ax2 = axs[0, 1]
        lam = np.ma.masked_invalid(np.where(reached, a.lyapunov, np.nan))
        finite = np.asarray(lam.compressed())
        lo = float(min(finite.min(), -1e-3)) if finite.size else -1.0
        hi = float(max(finite.max(), 1e-3)) if finite.size else 1.0
        mesh = ax2.pcolormesh(ex, ey, lam.T, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, lo, hi), shading="flat")
        fig.colorbar(mesh, ax=ax2, label="largest Lyapunov exponent [1/s]")
        _overlays(ax2, a, sx, sy, [])
        ax2.set_xlabel(AXIS_LABELS[xn][0])
        ax2.set_ylabel(AXIS_LABELS[yn][0])
        ax2.set_title("> 0: chaotic; 0: periodic or quasi-periodic; < 0: steady", fontsize=9)
    p = a.settings["base_params"]
    head = title if title is not None else (
        f"Design atlas: gap {1e3 * p.gap:g} mm, v_cr {p.v_cr:g} m/s, v {p.v:g} m/s; "
        f"{a.settings['t_end']:g}-s runs, tail from {a.settings['t_settle']:g} s"
    )
    answer = _answer(a)
    fig.suptitle(head + ("\n" + answer if answer else ""), fontsize=11)
    fig.legend(handles=handles, loc="outside lower center", ncol=3 * panels, fontsize=8, frameon=False)
    return fig


__all__ = ["CURVE_STYLES", "plot_atlas"]
