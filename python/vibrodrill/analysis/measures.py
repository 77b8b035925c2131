"""Measures of a run: its impacts (one impulse definition), the steady summary and the one regime classifier.

Post-processing of result arrays with numpy; no numerics that belong in the core.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._support.checks import finite_real, positive_real, reject, require, to_real
from .._support.display import html_repr, short_repr
from .._support.frozen import ReadOnlyArrays
from ..core.simulation import STICK, Result
from .lyapunov import largest_over
from .signal import detect_period, fft_frequency, local_maxima, settling_index, upward_crossings

#: Regime labels, in the order of the regime-map legend (``"failed"``: the run raised).
REGIMES: tuple[str, ...] = (
    "slip_only",
    "stick_slip",
    "periodic_vibro_impact",
    "weak_impact_extra_oscillation",
    "multi_cycle",
    "quasi_periodic",
    "chaotic",
    "irregular",
    "failed",
)
#: Where the Poincare section does not repeat (``"irregular"``) and the run carries its largest Lyapunov exponent
#: ``lam`` [1/s] with the spread ``d`` of its running estimate (``lyapunov.largest_over``), the label is
#: ``"chaotic"`` when ``lam > max(CHAOS_SPREAD_FACTOR d, CHAOS_FLOOR)`` and ``"quasi_periodic"`` otherwise. The
#: spread is how far the estimate still moves over the second half of its window, so twice it is the most a
#: finite window makes of a zero exponent. Measured (docs/lyapunov.rst), ``lam / d`` on six consecutive windows of
#: two chaotic scenes: 4.0-9.0 over 30 s (the tail of a default 60-s sweep), 2.2-4.7 over 15 s, 1.1-2.7 over 5 s;
#: on the README's stable orbit it is <= 0 over every window (its exponent 0 is estimated at -0.03 to -0.15 1/s
#: with a spread of at least as much). The floor (an e-fold of a separation in 10 s, about 45 cycles of the
#: paper's case) keeps a converged but tiny exponent, which a window of a few tens of seconds cannot tell from
#: zero, out of "chaotic".
CHAOS_SPREAD_FACTOR = 2.0
CHAOS_FLOOR = 0.1


@dataclass(frozen=True)
class Impacts(ReadOnlyArrays):
    """One row per contact (``contact_on`` to ``contact_off``) inside a window (read-only arrays).

    Attributes
    ----------
    t_on, t_off : ndarray
        Contact start and end [s] (``t_off`` NaN where the contact has not ended by the end of the run).
    striker_velocity : ndarray
        Striker velocity ``x2'`` at first touch [m/s].
    energy : ndarray
        Blow energy, the striker's kinetic energy at first touch ``m2 x2'^2 / 2`` [J].
    impulse : ndarray
        Contact impulse, the integral of the eq-6 force over the contact [N s], from the striker's momentum
        balance (see :func:`contact_impulses`); NaN where the contact has not ended or the run has no samples.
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

    __repr__ = short_repr
    _repr_html_ = html_repr

    def __len__(self) -> int:
        return int(self.t_on.size)


def contact_impulses(result: Result, on: np.ndarray, off: np.ndarray) -> np.ndarray:
    """Contact-force impulse ``int I dt`` [N s] of each contact from event ``on[i]`` to event ``off[i]``.

    From the striker's momentum balance over the contact (eq 2, second line),
    ``int I dt = -m2 [x2'] - c2 [x2] - k2 int (x2 - x1) dt`` with ``[.]`` the change from ``contact_on`` to
    ``contact_off``: the jumps come exactly from the event states, and only the smooth spring term is
    integrated (trapezoid over the event states and the samples in between), so a coarse sample grid
    suffices even for contacts a few samples long: on the paper's case at 1-ms samples (about 9 per contact) it
    is within 5e-4 of the 1-us force integral (7e-5 on average), where a trapezoid of the force itself errs by
    up to 6e-2 (1e-2 on average). Vectorised over the contacts; needs at least one sample.

    Parameters
    ----------
    result : Result
        A run with samples.
    on, off : ndarray of int
        Indices into ``result.events`` of each contact's ``contact_on`` and ``contact_off``.
    """
    require("result", result, Result)
    if on.size == 0:
        return np.empty(0)
    p = result.params
    ev = result.events
    t, g = result.t, result.x2 - result.x1
    cum = np.concatenate(([0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(t))))
    ta, tb = ev.t[on], ev.t[off]
    ya, yb = ev.state[on], ev.state[off]
    ga, gb = ya[:, 1] - ya[:, 0], yb[:, 1] - yb[:, 0]
    i0 = np.searchsorted(t, ta, side="right")  # first sample after the touch
    i1 = np.searchsorted(t, tb, side="left") - 1  # last sample before the release
    inside = i1 >= i0
    j0, j1 = np.where(inside, i0, 0), np.where(inside, i1, 0)
    through_samples = (
        0.5 * (ga + g[j0]) * (t[j0] - ta) + (cum[j1] - cum[j0]) + 0.5 * (g[j1] + gb) * (tb - t[j1])
    )
    spring_integral = np.where(inside, through_samples, 0.5 * (ga + gb) * (tb - ta))
    return np.asarray(-p.m2 * (yb[:, 3] - ya[:, 3]) - p.c2 * (yb[:, 1] - ya[:, 1]) - p.k2 * spring_integral)


def impacts(result: Result, t_from: float = 0.0, t_to: float | None = None, period: float | None = None) -> Impacts:
    """The impacts of a run that start between ``t_from`` and ``t_to`` [s] (see ``Impacts``).

    Parameters
    ----------
    result : Result
        A run (samples are needed for the impulse and the phase only).
    t_from, t_to : float
        Window of the contact starts [s]; ``t_to`` default the end of the run.
    period : float, optional
        Cycle period for the phase [s]; default the median spacing of the upward zero crossings of ``x1'``.

    Raises
    ------
    TypeError
        For ``result`` not a ``Result``.
    ValueError
        For ``t_to <= t_from`` (an empty window).
    """
    require("result", result, Result)
    t_from = finite_real("t_from", t_from)
    t_to = np.inf if t_to is None else to_real("t_to", t_to)
    if not t_to > t_from:  # an empty window is a swapped or mistyped bound, not "no impacts"
        raise reject("t_to", t_to, f"must be > t_from = {t_from!r} s")
    period = None if period is None else positive_real("period", period)
    ev = result.events
    on = np.nonzero((ev.kind == "contact_on") & (ev.t >= t_from) & (ev.t <= t_to))[0]
    t_on = ev.t[on]
    v2 = ev.state[on, 3]
    u_on = ev.state[on, 2] + result.params.v
    offs = np.nonzero(ev.kind == "contact_off")[0]
    j = np.searchsorted(offs, on, side="right")  # the first contact_off after each contact_on
    ended = j < offs.size
    off = offs[j[ended]]
    t_off = np.full(t_on.size, np.nan)
    t_off[ended] = ev.t[off]
    impulse = np.full(t_on.size, np.nan)
    if result.t.size:
        impulse[ended] = contact_impulses(result, on[ended], off)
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
    lyapunov : float
        The largest Lyapunov exponent over the window [1/s] when the run carries a Lyapunov trace
        (``simulate(..., variational=True, lyapunov_interval=...)``); else NaN.
    lyapunov_spread : float
        How far its running estimate strays over the second half of the window [1/s] (NaN without a trace).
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
    lyapunov: float = float("nan")
    lyapunov_spread: float = float("nan")

    __repr__ = short_repr
    _repr_html_ = html_repr


def failed_summary(t_from: float = float("nan")) -> Summary:
    """The summary recorded for a run that raised an ``IntegrationError`` (regime ``"failed"``)."""
    nan = float("nan")
    return Summary(nan, nan, nan, 0, 0, nan, nan, nan, nan, nan, nan, nan, False, nan, nan, "failed", t_from)


def classify(
    has_stick: bool, has_impacts: bool, period_n: int, extra_oscillation: bool, oscillating: bool = True,
    lyapunov: float = float("nan"), lyapunov_spread: float = 0.0,
) -> str:
    """The regime label (one of ``REGIMES``) from what the steady window shows.

    Parameters
    ----------
    has_stick : bool
        The bit sticks in the window.
    has_impacts : bool
        The striker hits the bit in the window.
    period_n : int
        Period of the Poincare section (0: none found, irregular).
    extra_oscillation : bool
        The striker's velocity has more maxima than the bit has cycles (the paper's beta = 0.1 case).
    oscillating : bool
        False when the window holds no full cycle: then steady sliding (``"slip_only"``), or ``"irregular"``
        if it still sticks or strikes (not settled).
    lyapunov, lyapunov_spread : float
        The largest Lyapunov exponent over the window and the spread of its running estimate [1/s]. Where the
        section does not repeat (``period_n == 0`` while oscillating) a finite exponent tells the two readings
        apart: ``"chaotic"`` above ``max(CHAOS_SPREAD_FACTOR lyapunov_spread, CHAOS_FLOOR)``, else
        ``"quasi_periodic"`` (a torus, or a periodic orbit longer than the section's window). NaN (not
        computed): ``"irregular"``.
    """
    label = _section_label(has_stick, has_impacts, period_n, extra_oscillation, oscillating)
    if label != "irregular" or not oscillating or not np.isfinite(lyapunov):
        return label
    return "chaotic" if lyapunov > max(CHAOS_SPREAD_FACTOR * lyapunov_spread, CHAOS_FLOOR) else "quasi_periodic"


def _section_label(
    has_stick: bool, has_impacts: bool, period_n: int, extra_oscillation: bool, oscillating: bool
) -> str:
    """The label the Poincare section and the event log alone give (``classify`` without an exponent)."""
    if not oscillating:
        return "irregular" if (has_stick or has_impacts) else "slip_only"
    if not has_impacts:
        if period_n == 0:
            return "irregular"
        return "stick_slip" if has_stick else "slip_only"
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

    Raises
    ------
    TypeError
        For ``result`` not a ``Result``.
    ValueError
        For fewer than 3 samples, or ``t_from`` outside the samples.

    Examples
    --------
    >>> import vibrodrill as vd
    >>> s = vd.summarize(vd.simulate(vd.Params(impact=False), t_end=30.0))   # over t = 15-30 s
    >>> round(s.frequency, 1)                            # rad/s; the paper's no-impact cycle: 29.29
    29.3
    """
    require("result", result, Result)
    t = result.t
    if t.size < 3:
        raise ValueError(f"result has {t.size} samples which is out of range: summarize needs >= 3 (pass t_eval)")
    t0 = 0.5 * t[-1] if t_from is None else finite_real("t_from", t_from)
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
    has_stick = bool(stick_fraction > 0)  # False for NaN (no sample in the window)
    has_impacts = bool(np.isfinite(ipc) and ipc > 0)
    lam = spread = float("nan")
    if result.lyapunov_times is not None and result.lyapunov_trace is not None:
        lam, spread = largest_over(result.lyapunov_times, result.lyapunov_trace, t0)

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
        regime=classify(has_stick, has_impacts, period_n, extra, lyapunov=lam, lyapunov_spread=spread),
        t_from=t0,
        lyapunov=lam,
        lyapunov_spread=spread,
    )
