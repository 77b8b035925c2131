"""vibrodrill: simulator of the self-excited percussive-rotary drill.

The model is the two-degree-of-freedom system of the paper in ``shared/paper`` (eqs 1-6): a bit dragged
through a spring by a drive at constant speed sticks and slips on falling-then-rising friction; a striker on
a lever, coupled through a second spring and a dashpot, hits the bit through a one-sided visco-elastic
contact with a gap. A C++ hybrid integrator on SUNDIALS (CVODE and ARKODE) does the numerics; this package sets
parameters, runs, analyses and plots.

The top level holds the entry points, the parameter and result types and the errors. The package has one layer
per folder, and each imports only from those below it: ``cli`` -> ``paper`` -> ``plotting`` -> ``studies`` ->
``analysis`` -> ``core`` -> ``_support`` -> ``_core`` (the extension). The figures in ``vibrodrill.plotting`` load
on first use, with matplotlib.

>>> import vibrodrill as vd
>>> r = vd.simulate(vd.Params(), t_end=5.0)
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._core import BudgetError, IntegrationError, Interrupted, SolverError, ZenoError
from ._version import __version__
from .analysis import Impacts, NaturalFrequencies, Summary, impacts, natural_frequencies, summarize
from .core.options import SolverOptions
from .core.params import Params
from .core.simulation import Events, Result, simulate
from .studies.atlas import Atlas, atlas
from .studies.basins import Attractor, Basins, basins
from .studies.boundaries import BoundaryCurve, boundaries, continue_boundary
from .studies.census import Census, CensusOptions, orbit_census
from .studies.design import Design, design
from .studies.lyapunov import LyapunovSpectrum, lyapunov_exponents
from .studies.orbits import BifurcationPoint, Branch, PeriodicOrbit, continue_orbit, find_periodic_orbit
from .studies.storage import load, save
from .studies.sweep import SweepResult, sweep

if TYPE_CHECKING:
    from . import plotting
    from .paper import reproduce

#: Loaded on first use: plotting brings matplotlib, and the reproduction needs plotting.
_LAZY = {"plotting": (".plotting", None), "reproduce": (".paper", "reproduce")}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        module_name, attr = _LAZY[name]
        module = importlib.import_module(module_name, __name__)
        value = module if attr is None else getattr(module, attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "Atlas",
    "Attractor",
    "Basins",
    "BifurcationPoint",
    "BoundaryCurve",
    "Branch",
    "BudgetError",
    "Census",
    "CensusOptions",
    "Design",
    "Events",
    "Impacts",
    "IntegrationError",
    "Interrupted",
    "LyapunovSpectrum",
    "NaturalFrequencies",
    "Params",
    "PeriodicOrbit",
    "Result",
    "SolverError",
    "SolverOptions",
    "Summary",
    "SweepResult",
    "ZenoError",
    "__version__",
    "atlas",
    "basins",
    "boundaries",
    "continue_boundary",
    "continue_orbit",
    "design",
    "find_periodic_orbit",
    "impacts",
    "load",
    "lyapunov_exponents",
    "natural_frequencies",
    "orbit_census",
    "plotting",
    "reproduce",
    "save",
    "simulate",
    "summarize",
    "sweep",
]
