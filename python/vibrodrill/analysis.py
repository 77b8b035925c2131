"""Linear analysis of the no-impact system (eq 5) and summary measures of a run."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from .params import Params
from .simulate import STICK, Result


@dataclass(frozen=True)
class NaturalFrequencies:
    """Frequencies of the no-impact system of eq 5 [rad/s].

    Attributes
    ----------
    undamped : tuple of float
        Normal frequencies without friction and without ``c2``, descending (the paper's 29.34 and
        15.97 rad/s).
    damped : tuple of float
        Imaginary parts of the eigenvalues with the dashpot ``c2``, descending.
    damping_ratio : tuple of float
        Modal damping ratios from ``c2`` alone [-].
    omega1, omega2 : float
        Partial frequencies ``sqrt(k1/m1)`` and ``sqrt(k2/m2)``.
    ratio : float
        ``omega2 / omega1`` [-] (the paper's rule: 0.75-0.8).
    omega_bit_partial : float
        ``sqrt((k1 + k2)/m1)``, the limit-cycle frequency the paper's conclusion quotes.
    sliding_growth_rate : tuple of float
        Real parts of the eigenvalues linearised about steady sliding with the drive, friction slope of
        eq 1 included [1/s]; a positive value means steady sliding is unstable (self-excitation).
    sliding_frequency : tuple of float
        Their imaginary parts [rad/s].
    friction_slope : float
        ``dF_r/dx'`` at ``x' = v`` [N s/m]; negative on the falling branch (``v < v_cr``).
    """

    undamped: tuple[float, float]
    damped: tuple[float, float]
    damping_ratio: tuple[float, float]
    omega1: float
    omega2: float
    ratio: float
    omega_bit_partial: float
    sliding_growth_rate: tuple[float, float]
    sliding_frequency: tuple[float, float]
    friction_slope: float


def natural_frequencies(params: Params | None = None) -> NaturalFrequencies:
    """Eigen-analysis of eq 5 (the paper's section 3.2.3), computed in C++ with Eigen."""
    p = Params() if params is None else params
    a = _core.linear_analysis(p.to_core())
    return NaturalFrequencies(
        undamped=tuple(a.undamped),
        damped=tuple(a.damped),
        damping_ratio=tuple(a.damping_ratio),
        omega1=a.omega1,
        omega2=a.omega2,
        ratio=a.ratio,
        omega_bit_partial=a.omega_bit_partial,
        sliding_growth_rate=tuple(a.sliding_growth_rate),
        sliding_frequency=tuple(a.sliding_frequency),
        friction_slope=a.friction_slope,
    )


@dataclass(frozen=True)
class Summary:
    """Steady-state measures over the tail of a run.

    Attributes
    ----------
    frequency : float
        Cycle frequency [rad/s] from the upward zero crossings of the relative bit velocity ``x1'``
        (NaN if fewer than two cycles).
    period : float
        ``2 pi / frequency`` [s].
    cycles : int
        Number of full cycles measured.
    stick_fraction : float
        Fraction of the measured time spent in stick [-].
    impacts_per_cycle : float
        ``contact_on`` events per cycle.
    striker_velocity_swing : float
        ``max(x2') - min(x2')`` over the measured window [m/s].
    reversals_per_cycle : float
        Backward-slip onsets per cycle.
    t_from : float
        Start of the measured window [s].
    """

    frequency: float
    period: float
    cycles: int
    stick_fraction: float
    impacts_per_cycle: float
    striker_velocity_swing: float
    reversals_per_cycle: float
    t_from: float


def upward_crossings(t: np.ndarray, x: np.ndarray, level: float = 0.0) -> np.ndarray:
    """Times where ``x`` crosses ``level`` upward, linearly interpolated between samples."""
    d = x - level
    k = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    return t[k] - d[k] * (t[k + 1] - t[k]) / (d[k + 1] - d[k])


def summarize(result: Result, t_from: float | None = None) -> Summary:
    """Cycle frequency, stick fraction, impacts per cycle and striker velocity swing over the tail.

    Parameters
    ----------
    result : Result
        A run with samples (``t_eval`` not empty).
    t_from : float, optional
        Start of the window [s]; default the second half of the run.
    """
    t = result.t
    if t.size < 3:
        raise ValueError(f"result has {t.size} samples which is out of range: summarize needs >= 3 (pass t_eval)")
    t0 = 0.5 * t[-1] if t_from is None else float(t_from)
    if not (t[0] <= t0 < t[-1]):
        raise ValueError(f"t_from = {t_from!r} is out of range: must lie inside [{t[0]}, {t[-1]})")
    w = t >= t0
    crossings = upward_crossings(t[w], result.v1[w])
    cycles = max(crossings.size - 1, 0)
    if cycles >= 1:
        a, b = crossings[0], crossings[-1]
        frequency = 2.0 * np.pi * cycles / (b - a)
    else:
        a, b = t0, t[-1]
        frequency = float("nan")
    in_window = (result.t >= a) & (result.t <= b)
    stick_fraction = float(np.mean(result.mode[in_window] == STICK)) if np.any(in_window) else float("nan")
    ev = result.events
    in_ev = (ev.t >= a) & (ev.t < b)
    n_imp = int(np.sum(in_ev & (ev.kind == "contact_on")))
    n_rev = int(np.sum(in_ev & (ev.kind == "reversal")))
    v2 = result.v2[w]
    return Summary(
        frequency=float(frequency),
        period=float(2 * np.pi / frequency) if cycles else float("nan"),
        cycles=int(cycles),
        stick_fraction=stick_fraction,
        impacts_per_cycle=n_imp / cycles if cycles else float("nan"),
        striker_velocity_swing=float(v2.max() - v2.min()),
        reversals_per_cycle=n_rev / cycles if cycles else float("nan"),
        t_from=t0,
    )
