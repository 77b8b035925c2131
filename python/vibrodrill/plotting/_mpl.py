"""matplotlib, loaded on first use and on a file backend unless an interactive one is already running."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

from .._support.optional import optional_import


def pyplot() -> Any:
    """``matplotlib.pyplot``, on the Agg backend unless Agg, an inline or a running GUI backend is in use."""
    matplotlib = optional_import("matplotlib", "plotting")
    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        with contextlib.suppress(Exception):  # a GUI backend already running: leave it
            matplotlib.use("Agg")
    return optional_import("matplotlib.pyplot", "plotting")


def no_data(ax: Any, message: str) -> None:
    """Say on the canvas why ``ax`` shows no data (centred, in grey), and drop its meaningless value ticks: a panel
    is never left blank without a word."""
    ax.text(0.5, 0.5, message, transform=ax.transAxes, ha="center", va="center", fontsize=10, color="0.35",
            wrap=True)
    ax.set_yticks([])


def figure_path(path: str | Path, name: str = "path") -> Path:
    """The file ``savefig(path)`` writes, checked before anything is drawn: the format comes from the suffix
    (matplotlib's default format, with its suffix appended, when there is none).

    Raises
    ------
    ValueError
        Naming ``name`` and the path, for a format matplotlib cannot write.
    """
    matplotlib = optional_import("matplotlib", "plotting")
    backend_bases = optional_import("matplotlib.backend_bases", "plotting")
    supported = backend_bases.FigureCanvasBase.get_supported_filetypes()
    p = Path(path)
    fmt = p.suffix[1:].lower()
    if not fmt:
        fmt = str(matplotlib.rcParams["savefig.format"])
        p = Path(str(p).rstrip(".") + "." + fmt)  # what savefig does to a name without a suffix
    if fmt not in supported:
        raise ValueError(f"{name} = {str(path)!r} is out of range: the figure format {fmt!r} must be one of "
                         f"{sorted(supported)}")
    return p


def save_figure(fig: Any, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` to ``path`` (the format from its suffix), making its folder if missing, and close it; the path
    written."""
    written = figure_path(path)
    written.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(written, dpi=dpi)
    pyplot().close(fig)
    return written
