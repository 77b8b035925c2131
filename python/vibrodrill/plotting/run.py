"""Figures of one run: time history and phase portraits."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .._support.checks import require
from ..core.simulation import STICK, Result
from ._mpl import pyplot, save_figure


def plot_time_history(result: Result, ax: Any = None, t_from: float = 0.0) -> Any:
    """Bit relative displacement and absolute velocity against time, stick intervals shaded."""
    require("result", result, Result)
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(9, 3.5))
    w = result.t >= t_from
    t = result.t[w]
    x1, x2, u = 1e3 * result.x1[w], 1e3 * result.x2[w], result.bit_velocity[w]
    edges = _cycle_bins(t, x1)
    ax2 = ax.twinx()
    if edges is None:
        ax.plot(t, x1, lw=0.8, label="bit $x_1$ [mm]")
        ax.plot(t, x2, lw=0.8, label="striker $x_2$ [mm]")
        ax2.plot(t, u, color="k", lw=0.6, alpha=0.7, label="bit velocity $\\dot x$ [m/s]")
    else:  # too many cycles to draw one by one: each quantity's range over every cycle, a band in time
        for y, color, label in ((x1, "tab:blue", "bit $x_1$ [mm]"), (x2, "tab:orange", "striker $x_2$ [mm]")):
            tc, lo, hi = _band(t, y, edges)
            ax.fill_between(tc, lo, hi, color=color, alpha=0.45, lw=0, label=label)
        tc, lo, hi = _band(t, u, edges)
        ax2.plot(tc, hi, color="k", lw=0.8, label="bit velocity $\\dot x$ [m/s]")
        ax2.plot(tc, lo, color="k", lw=0.8)
        ax.text(0.01, 0.97, f"{edges.size - 1} bins: the range of each\nquantity over every 1.5 cycles",
                transform=ax.transAxes, ha="left", va="top", fontsize=8, color="0.3")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("displacement relative to drive [mm]")
    ax2.set_ylabel("absolute bit velocity [m/s]")
    stick = result.mode[w] == STICK
    if np.any(stick):
        ax.fill_between(t, 0, 1, where=stick, transform=ax.get_xaxis_transform(), color="tab:red", alpha=0.15,
                        lw=0, label="stick")
    if result.params.impact:
        ax.axhline(1e3 * result.params.gap, color="tab:orange", ls="--", lw=0.8, label="gap $\\Delta$")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="lower left", bbox_to_anchor=(0.0, 1.0),
              fontsize=8, ncol=5, frameon=False, borderaxespad=0.2)
    return ax


#: Above this many cycles in view, a time history draws each quantity's range per cycle instead of the curve
#: (60 s of the paper's case is 280 cycles: drawn one by one they fill the panel solid).
MAX_DRAWN_CYCLES = 40


def _cycle_bins(t: np.ndarray, y: np.ndarray) -> np.ndarray | None:
    """Edges of bins of about 1.5 cycles each (the cycle from the count of ``y``'s upward mean crossings), or None
    when few enough cycles are in view to draw them."""
    if t.size < 3:
        return None
    s = np.sign(y - np.mean(y))
    cycles = int(np.sum((s[:-1] < 0) & (s[1:] >= 0)))
    if cycles <= MAX_DRAWN_CYCLES:
        return None
    n_bins = max(int(cycles / 1.5), 2)
    return np.linspace(float(t[0]), float(t[-1]), n_bins + 1)


def _band(t: np.ndarray, y: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bin centres, minimum and maximum of ``y`` in each bin of ``edges`` (empty bins dropped)."""
    k = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, edges.size - 2)
    lo = np.full(edges.size - 1, np.inf)
    hi = np.full(edges.size - 1, -np.inf)
    np.minimum.at(lo, k, y)
    np.maximum.at(hi, k, y)
    keep = np.isfinite(lo)
    return 0.5 * (edges[:-1] + edges[1:])[keep], lo[keep], hi[keep]


def plot_phase(result: Result, ax: Any = None, body: str = "bit", t_from: float = 0.0) -> Any:
    """Phase portrait of the bit (``x1, x'``) or the striker (``x2, x2'``), coloured by time."""
    require("result", result, Result)
    plt = pyplot()
    if body not in ("bit", "striker"):
        raise ValueError(f"body = {body!r} is out of range: must be 'bit' or 'striker'")
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 4.5))
    w = result.t >= t_from
    if body == "bit":
        x, v = 1e3 * result.x1[w], result.bit_velocity[w]
        ax.set_xlabel("bit displacement $x_1$ [mm]")
        ax.set_ylabel("absolute bit velocity $\\dot x$ [m/s]")
    else:
        x, v = 1e3 * result.x2[w], result.v2[w]
        ax.set_xlabel("striker displacement $x_2$ [mm]")
        ax.set_ylabel("striker velocity $\\dot x_2$ [m/s]")
    sc = ax.scatter(x, v, c=result.t[w], s=0.3, cmap="viridis", rasterized=True)
    plt.colorbar(sc, ax=ax, label="time [s]")
    ax.set_title(f"phase portrait of the {body}")
    return ax


def plot_run(result: Result, path: str | Path | None = None, title: str | None = None) -> Any:
    """The main job's figure: time history (whole run and the last second) and both phase portraits."""
    require("result", result, Result)
    if result.t.size == 0:
        raise ValueError("result has 0 samples which is out of range: plot_run needs samples (pass t_eval)")
    plt = pyplot()
    fig = plt.figure(figsize=(12, 8), constrained_layout=True)
    gs = fig.add_gridspec(2, 3)
    plot_time_history(result, fig.add_subplot(gs[0, :2]))
    ax_tail = fig.add_subplot(gs[1, :2])
    plot_time_history(result, ax_tail, t_from=max(0.0, result.t[-1] - 1.0))
    ax_tail.text(0.99, 0.02, "last second", transform=ax_tail.transAxes, ha="right", va="bottom", fontsize=9)
    plot_phase(result, fig.add_subplot(gs[0, 2]), "bit")
    plot_phase(result, fig.add_subplot(gs[1, 2]), "striker")
    if title:
        fig.suptitle(title)
    if path is not None:
        save_figure(fig, path, dpi=120)
    return fig
