"""matplotlib, loaded on first use and on a file backend unless an interactive one is already running."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

from .._optional import optional_import


def pyplot() -> Any:
    """``matplotlib.pyplot``, on the Agg backend unless Agg, an inline or a running GUI backend is in use."""
    matplotlib = optional_import("matplotlib", "plotting")
    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        with contextlib.suppress(Exception):  # a GUI backend already running: leave it
            matplotlib.use("Agg")
    return optional_import("matplotlib.pyplot", "plotting")


def save_figure(fig: Any, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` to ``path`` (the format from its suffix) and close it."""
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return Path(path)
