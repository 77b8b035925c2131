"""vibrodrill: simulator of the self-excited percussive-rotary drill.

The model is the two-degree-of-freedom system of the paper in ``shared/paper`` (eqs 1-6): a bit dragged
through a spring by a drive at constant speed sticks and slips on falling-then-rising friction; a striker on
a lever, coupled through a second spring and a dashpot, hits the bit through a one-sided visco-elastic
contact with a gap. A C++ hybrid integrator on SUNDIALS CVODE does the numerics; this package sets
parameters, runs, analyses and plots.

>>> import vibrodrill as vd
>>> r = vd.simulate(vd.Params(), t_end=5.0)
"""

from __future__ import annotations

__version__ = "0.2.0"

from ._core import BudgetError, IntegrationError, SolverError, ZenoError
from .analysis import (
    REGIMES,
    Impacts,
    NaturalFrequencies,
    Summary,
    detect_period,
    fft_frequency,
    impacts,
    local_maxima,
    natural_frequencies,
    settling_index,
    summarize,
    upward_crossings,
)
from .design_search import Design, design
from .limit_cycle import (
    Branch,
    PeriodicOrbit,
    continue_orbit,
    find_periodic_orbit,
    finite_difference_jacobian,
    poincare_map,
)
from .params import Params
from .simulate import (
    BIT_MODES,
    ENERGY_COLUMNS,
    EVENT_KINDS,
    SLIP_BACKWARD,
    SLIP_FORWARD,
    STICK,
    Events,
    Result,
    simulate,
)
from .sweeps import SweepResult, sweep

__all__ = [
    "BIT_MODES",
    "ENERGY_COLUMNS",
    "EVENT_KINDS",
    "REGIMES",
    "SLIP_BACKWARD",
    "SLIP_FORWARD",
    "STICK",
    "Branch",
    "BudgetError",
    "Design",
    "Events",
    "Impacts",
    "IntegrationError",
    "NaturalFrequencies",
    "Params",
    "PeriodicOrbit",
    "Result",
    "SolverError",
    "Summary",
    "SweepResult",
    "ZenoError",
    "__version__",
    "continue_orbit",
    "design",
    "detect_period",
    "fft_frequency",
    "find_periodic_orbit",
    "finite_difference_jacobian",
    "impacts",
    "local_maxima",
    "natural_frequencies",
    "poincare_map",
    "settling_index",
    "simulate",
    "summarize",
    "sweep",
    "upward_crossings",
]
