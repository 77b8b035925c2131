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


# ----------------------------------------------------------------------------------------------------------
# Measures of a run (post-processing of result arrays with numpy; no numerics that belong in the core).

REGIMES: tuple[str, ...] = (
    "slip_only",
    "stick_slip",
    "periodic_vibro_impact",
    "weak_impact_extra_oscillation",
    "multi_cycle",
    "irregular",
    "failed",
)


def upward_crossings(t: np.ndarray, x: np.ndarray, level: float = 0.0) -> np.ndarray:
    """Times where ``x`` crosses ``level`` upward, linearly interpolated between samples."""
    d = np.asarray(x, dtype=float) - level
    k = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    return t[k] - d[k] * (t[k + 1] - t[k]) / (d[k + 1] - d[k])


def local_maxima(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Times and values of the strict local maxima of sampled ``x``, refined by a parabola through 3 samples."""
    x = np.asarray(x, dtype=float)
    k = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
    a, b, c = x[k - 1], x[k], x[k + 1]
    den = a - 2 * b + c
    off = np.where(den != 0, 0.5 * (a - c) / np.where(den != 0, den, 1.0), 0.0)
    dt = t[k + 1] - t[k]
    return t[k] + off * dt, b - 0.25 * (a - c) * off


def _smooth_length_at_most(n: int) -> int:
    """The largest m <= n whose prime factors are 2, 3 and 5 only (an FFT of that length is fast; numpy's FFT
    of a length with a large prime factor falls back to Bluestein's algorithm, about 10x slower)."""
    for m in range(n, 0, -1):
        r = m
        for f in (2, 3, 5):
            while r % f == 0:
                r //= f
        if r == 1:
            return m
    return 1


def fft_frequency(t: np.ndarray, x: np.ndarray) -> float:
    """Dominant angular frequency [rad/s] of a uniformly sampled signal.

    Hann window, mean removed, the largest spectral peak refined by Gaussian (log-parabolic) interpolation
    over its two neighbours: for a pure sinusoid the error is a small fraction of the bin width. The transform
    runs over the last ``m`` samples, ``m`` the largest length with prime factors 2, 3, 5 only (at most a few
    samples fewer for the lengths a sweep uses, e.g. 15000 of 15001).
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 16:
        raise ValueError(f"signal has {t.size} samples which is out of range: fft_frequency needs >= 16")
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6, atol=0):
        raise ValueError("t is not uniformly sampled: fft_frequency needs uniform samples")
    x = x[x.size - _smooth_length_at_most(x.size) :]
    w = np.hanning(x.size)
    spec = np.abs(np.fft.rfft((x - x.mean()) * w))
    k = int(np.argmax(spec[1:])) + 1
    if 1 <= k < spec.size - 1 and np.all(spec[k - 1 : k + 2] > 0):
        la, lb, lc = np.log(spec[k - 1 : k + 2])
        den = la - 2 * lb + lc
        k_ref = k + (0.5 * (la - lc) / den if den != 0 else 0.0)
    else:
        k_ref = float(k)
    return float(2 * np.pi * k_ref / (x.size * dt[0]))


def detect_period(values: np.ndarray, rtol: float = 1e-3, max_period: int = 8, min_repeats: int = 3) -> int:
    """Smallest n such that the section sequence repeats with period n (0: none up to ``max_period``).

    ``values[k + n]`` must equal ``values[k]`` within ``rtol`` of the sequence's scale for every ``k``, over at
    least ``min_repeats`` periods.
    """
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return 0
    scale = max(np.max(np.abs(v)), np.ptp(v), 1e-300)
    for n in range(1, max_period + 1):
        if v.size < n * (min_repeats + 1):
            break
        if np.all(np.abs(v[n:] - v[:-n]) <= rtol * scale):
            return n
    return 0


def settling_index(values: np.ndarray, rtol: float = 0.01, tail: float = 0.25) -> int:
    """First index after which every section value stays inside the range of the final ``tail`` fraction.

    The range is widened by ``rtol`` of the values' scale. Works alike for a fixed point (period 1),
    period-n and bounded irregular motion.
    """
    v = np.asarray(values, dtype=float)
    if v.size < 4:
        return 0
    final = v[int(np.floor((1 - tail) * v.size)) :]
    scale = max(np.max(np.abs(final)), 1e-300)
    lo, hi = final.min() - rtol * scale, final.max() + rtol * scale
    outside = np.nonzero((v < lo) | (v > hi))[0]
    return int(outside[-1] + 1) if outside.size else 0


@dataclass(frozen=True)
class Impacts:
    """One row per contact (``contact_on`` to ``contact_off``) inside a window.

    Attributes
    ----------
    t_on, t_off : ndarray
        Contact start and end [s].
    striker_velocity : ndarray
        Striker velocity ``x2'`` at first touch [m/s].
    energy : ndarray
        Blow energy, the striker's kinetic energy at first touch ``m2 x2'^2 / 2`` [J].
    impulse : ndarray
        Contact impulse, the integral of the eq-6 force over the contact [N s] (trapezoid over the samples;
        as accurate as the sampling resolves the ~10-ms contact).
    bit_velocity : ndarray
        Absolute bit velocity at first touch [m/s].
    phase : ndarray
        Time from the bit's last velocity maximum to the impact, as a fraction of the cycle period [-]
        (0: at the maximum, the paper's aim "at or just after maximum bit velocity").
    """

    t_on: np.ndarray
    t_off: np.ndarray
    striker_velocity: np.ndarray
    energy: np.ndarray
    impulse: np.ndarray
    bit_velocity: np.ndarray
    phase: np.ndarray

    def __len__(self) -> int:
        return int(self.t_on.size)


def impacts(result: Result, t_from: float = 0.0, t_to: float | None = None, period: float | None = None) -> Impacts:
    """The impacts of a run between ``t_from`` and ``t_to`` [s] (see ``Impacts``)."""
    ev = result.events
    t_to = np.inf if t_to is None else float(t_to)
    on_mask = (ev.kind == "contact_on") & (ev.t >= t_from) & (ev.t <= t_to)
    t_on = ev.t[on_mask]
    v2 = ev.state[on_mask, 3]
    u_on = ev.state[on_mask, 2] + result.params.v
    offs = ev.t[ev.kind == "contact_off"]
    j = np.searchsorted(offs, t_on, side="left")
    t_off = np.where(j < offs.size, offs[np.minimum(j, max(offs.size - 1, 0))] if offs.size else np.nan, np.nan)
    impulse = np.full(t_on.size, np.nan)
    if result.t.size:
        # Trapezoidal int I dt over [t_on, t_off], with I = 0 at both ends and the samples strictly inside:
        # the end pieces plus a difference of one cumulative integral (vectorised over the impacts).
        t, f = result.t, result.contact_force
        lo = np.searchsorted(t, t_on, side="right")  # samples strictly inside each contact
        hi = np.searchsorted(t, np.nan_to_num(t_off, nan=-np.inf), side="left")
        cum = np.concatenate(([0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(t))))
        done = np.isfinite(t_off)
        inside = done & (hi > lo)
        impulse[done & ~inside] = 0.0  # no sample inside: I = 0 at both ends
        i, a, b = lo[inside], hi[inside] - 1, t_off[inside]
        impulse[inside] = (0.5 * f[i] * (t[i] - t_on[inside]) + (cum[a] - cum[i])
                           + 0.5 * f[a] * (b - t[a]))
    phase = np.full(t_on.size, np.nan)
    if result.t.size and t_on.size:
        tm, _ = local_maxima(result.t, result.bit_velocity)
        T = period
        if T is None:
            c = upward_crossings(result.t, result.v1)
            T = float(np.median(np.diff(c))) if c.size > 2 else np.nan
        k = np.searchsorted(tm, t_on) - 1
        ok = k >= 0
        phase[ok] = (t_on[ok] - tm[k[ok]]) / T
    return Impacts(
        t_on=t_on,
        t_off=t_off,
        striker_velocity=v2,
        energy=0.5 * result.params.m2 * v2**2,
        impulse=impulse,
        bit_velocity=u_on,
        phase=phase,
    )


@dataclass(frozen=True)
class Summary:
    """Steady-state measures over the tail of a run.

    Attributes
    ----------
    frequency : float
        Cycle frequency [rad/s] from the upward zero crossings of the relative bit velocity ``x1'``
        (a Poincare section; NaN if fewer than two cycles).
    fft_frequency : float
        Dominant frequency [rad/s] of the bit's relative displacement ``x1`` over the window (Hann window,
        interpolated peak).
    period : float
        ``2 pi / frequency`` [s].
    cycles : int
        Number of full cycles measured.
    period_n : int
        Period of the Poincare section (the bit's velocity maximum in each cycle): 1 periodic, n > 1 a
        period-n (multi-cycle) orbit, 0 none found up to 8 (irregular).
    stick_fraction : float
        Fraction of the measured time spent in stick [-].
    impacts_per_cycle : float
        ``contact_on`` events per cycle.
    impact_energy : float
        Mean blow energy ``m2 x2'^2 / 2`` at first touch [J] (NaN without impacts).
    impact_impulse : float
        Mean contact impulse [N s].
    impact_phase : float
        Mean time from the bit's velocity maximum to the impact, in cycles [-].
    striker_velocity_swing : float
        ``max(x2') - min(x2')`` over the measured window [m/s] (the paper: "about 4 m/s").
    bit_velocity_max : float
        Largest absolute bit velocity in the window [m/s].
    striker_extra_oscillation : bool
        The striker's velocity has more local maxima than the bit has cycles (the paper's beta = 0.1 case).
    reversals_per_cycle : float
        Backward-slip onsets per cycle.
    settling_time : float
        Time [s] after which the section stays within 1 % of its final range (see ``settling_index``).
    regime : str
        One of ``REGIMES``.
    t_from : float
        Start of the measured window [s].
    """

    frequency: float
    fft_frequency: float
    period: float
    cycles: int
    period_n: int
    stick_fraction: float
    impacts_per_cycle: float
    impact_energy: float
    impact_impulse: float
    impact_phase: float
    striker_velocity_swing: float
    bit_velocity_max: float
    striker_extra_oscillation: bool
    reversals_per_cycle: float
    settling_time: float
    regime: str
    t_from: float


def failed_summary(t_from: float = float("nan")) -> Summary:
    """The summary recorded for a run that raised an ``IntegrationError`` (regime ``"failed"``)."""
    nan = float("nan")
    return Summary(nan, nan, nan, 0, 0, nan, nan, nan, nan, nan, nan, nan, False, nan, nan, "failed", t_from)


def classify(
    stick_fraction: float, impacts_per_cycle: float, period_n: int, extra_oscillation: bool
) -> str:
    """The regime label from the steady measures (see ``REGIMES``)."""
    has_impacts = np.isfinite(impacts_per_cycle) and impacts_per_cycle > 0
    if not has_impacts:
        if period_n == 0:
            return "irregular"
        return "stick_slip" if stick_fraction > 0 else "slip_only"
    if period_n == 0:
        return "irregular"
    if period_n > 1:
        return "multi_cycle"
    return "weak_impact_extra_oscillation" if extra_oscillation else "periodic_vibro_impact"


def summarize(result: Result, t_from: float | None = None, section_rtol: float = 1e-3) -> Summary:
    """Steady measures over the tail of a run: frequency, period, stick fraction, impacts, regime.

    Parameters
    ----------
    result : Result
        A run with samples (``t_eval`` not empty), fine enough to resolve a cycle (the default 1 ms is).
    t_from : float, optional
        Start of the measured window [s]; default the second half of the run.
    section_rtol : float
        Relative tolerance of the period detection on the Poincare section.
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
    in_window = (t >= a) & (t <= b)
    stick_fraction = float(np.mean(result.mode[in_window] == STICK)) if np.any(in_window) else float("nan")
    ev = result.events
    in_ev = (ev.t >= a) & (ev.t < b)
    n_imp = int(np.sum(in_ev & (ev.kind == "contact_on")))
    n_rev = int(np.sum(in_ev & (ev.kind == "reversal")))
    v2 = result.v2[w]
    u = result.bit_velocity
    # Poincare section: the bit's velocity maximum in each cycle.
    tm, um = local_maxima(t, u)
    sec_all = um
    sec_tail = um[tm >= a]
    period_n = detect_period(sec_tail, rtol=section_rtol)
    k_settle = settling_index(sec_all)
    settling_time = float(tm[k_settle]) if sec_all.size and k_settle < tm.size else float("nan")
    _, v2max = local_maxima(t[in_window], result.v2[in_window])
    extra = bool(cycles and v2max.size > 1.5 * cycles)
    imp = impacts(result, a, b, period=(b - a) / cycles if cycles else None)
    try:
        fft_f = fft_frequency(t[w], result.x1[w])
    except ValueError:
        fft_f = float("nan")
    ipc = n_imp / cycles if cycles else float("nan")

    def mean(x: np.ndarray) -> float:
        x = x[np.isfinite(x)]
        return float(x.mean()) if x.size else float("nan")

    return Summary(
        frequency=float(frequency),
        fft_frequency=fft_f,
        period=float(2 * np.pi / frequency) if cycles else float("nan"),
        cycles=int(cycles),
        period_n=period_n,
        stick_fraction=stick_fraction,
        impacts_per_cycle=ipc,
        impact_energy=mean(imp.energy),
        impact_impulse=mean(imp.impulse),
        impact_phase=mean(imp.phase),
        striker_velocity_swing=float(v2.max() - v2.min()),
        bit_velocity_max=float(u[w].max()),
        striker_extra_oscillation=extra,
        reversals_per_cycle=n_rev / cycles if cycles else float("nan"),
        settling_time=settling_time,
        regime=classify(stick_fraction, ipc, period_n, extra),
        t_from=t0,
    )
