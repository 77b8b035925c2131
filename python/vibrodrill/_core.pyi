"""Type stubs of the private C++ extension (names match the C++ core one to one)."""

from enum import Enum
from typing import Any

import numpy as np

ENERGY_COLUMNS: tuple[str, ...]
EVENT_KINDS: tuple[str, ...]
BIT_MODES: tuple[str, ...]

class IntegrationError(RuntimeError):
    t: float
    mode: str

class SolverError(IntegrationError):
    call: str
    flag: str

class ZenoError(IntegrationError): ...
class BudgetError(IntegrationError): ...

class AddedFriction(Enum):
    NormalForce = 0
    Literal = 1

class Method(Enum):
    Bdf = 0
    Adams = 1
    DormandPrince = 2
    Verner = 3

class Friction(Enum):
    Switched = 0
    Regularised = 1
    Sign = 2

class EventLocation(Enum):
    Roots = 0
    StepEnd = 1

class Params:
    m1: float
    m2: float
    k1: float
    k2: float
    c2: float
    v: float
    mu: float
    g: float
    v_cr: float
    gap: float
    k0: float
    c0: float
    impact: bool
    added_friction: AddedFriction
    def __init__(self) -> None: ...
    def validate(self) -> None: ...
    def static_friction(self) -> float: ...

class Options:
    method: Method
    rtol: float
    atol: float
    max_step: float
    max_steps: int
    max_events: int
    zeno_events: int
    zeno_dt: float
    detect_grazing: bool
    energy: bool
    variational: bool
    friction: Friction
    epsilon: float
    event_location: EventLocation
    fixed_step: float
    def __init__(self) -> None: ...
    def validate(self) -> None: ...

class Solution:
    t: np.ndarray
    y: np.ndarray
    x_abs: np.ndarray
    friction: np.ndarray
    contact_force: np.ndarray
    bit_mode: np.ndarray
    contact: np.ndarray
    energy: np.ndarray
    event_t: np.ndarray
    event_kind: np.ndarray
    event_state: np.ndarray
    event_bit_mode: np.ndarray
    event_contact: np.ndarray
    event_recovered: np.ndarray
    stats: dict[str, Any]
    y_end: list[float]
    bit_mode_end: int
    contact_end: int
    t_end: float
    energy_end: list[float]
    phi_end: list[float]
    event_phi: np.ndarray
    params: Params
    options: Options

class LinearAnalysis:
    omega1: float
    omega2: float
    ratio: float
    omega_bit_partial: float
    undamped: list[float]
    damped: list[float]
    damping_ratio: list[float]
    sliding_growth_rate: list[float]
    sliding_frequency: list[float]
    friction_slope: float

def simulate(params: Params, options: Options, t_end: float, y0: list[float], t_eval: list[float]) -> Solution: ...
def linear_analysis(params: Params) -> LinearAnalysis: ...
def vector_field(params: Params, y: list[float], bit_mode: int, touching: bool) -> list[float]: ...
