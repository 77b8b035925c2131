"""Figures: of a run (:mod:`.run`), of sweeps and continuations (:mod:`.sweep`), regime maps (:mod:`.maps`), the
design atlas (:mod:`.atlas`) and basins of attraction (:mod:`.basins`).

The package's only matplotlib imports are here, made on first use: ``import vibrodrill`` does not load matplotlib.
"""

from ._mpl import figure_path, pyplot, save_figure
from .atlas import CURVE_STYLES, plot_atlas
from .basins import STATE_LABELS, attractor_colors, plot_basins
from .maps import REGIME_COLORS, plot_regime_map, regime_map
from .run import plot_phase, plot_run, plot_time_history
from .sweep import AXIS_LABELS, SECTION_LABELS, bifurcation_figure, plot_bifurcation, plot_branch

__all__ = [
    "AXIS_LABELS",
    "CURVE_STYLES",
    "REGIME_COLORS",
    "SECTION_LABELS",
    "STATE_LABELS",
    "attractor_colors",
    "bifurcation_figure",
    "figure_path",
    "plot_atlas",
    "plot_basins",
    "plot_bifurcation",
    "plot_branch",
    "plot_phase",
    "plot_regime_map",
    "plot_run",
    "plot_time_history",
    "pyplot",
    "regime_map",
    "save_figure",
]
