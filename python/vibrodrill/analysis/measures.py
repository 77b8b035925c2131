"""Measures of a run: its impacts (one impulse definition), the steady summary and the one regime classifier.

Post-processing of result arrays with numpy; no numerics that belong in the core.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .._support.checks import finite_real, positive_real, reject, require, to_real
from .._support.display import html_repr, short_repr
from .._support.frozen import ReadOnlyArrays
from ..core.simulation import STICK, Result
from .lyapunov import largest_over
from .signal import (
    detect_period,
    fft_frequency,
    local_maxima,
    settling_index,
    upward_crossings,
    values_at_upward_crossings,
)

#: Regime labels, in the order of the regime-map legend. Each is read from the event log (stick, impact) and the
#: period of the Poincare sections (:func:`read_sections`); what the curves look like within a period (the
#: striker's extra oscillation of the paper's beta = 0.1 case) is a descriptor beside the label
#: (``Summary.striker_extra_oscillation``, the sweep's ``extra_oscillation`` column), not a class.
#: ``"unsettled"``: the sections neither repeat nor have settled into a steady spread (a transient still decaying
#: or growing at the end of the window); ``"failed"``: the run raised.
REGIMES: tuple[str, ...] = (
    "slip_only",
    "stick_slip",
    "periodic_vibro_impact",
    "multi_cycle",
    "quasi_periodic",
    "chaotic",
    "irregular",
    "unsettled",
    "failed",
)
#: Longest Poincare period looked for [section samples].
PERIOD_MAX = 8
#: A section has settled when its last samples, read as two windows of at least ``SETTLE_WINDOW`` each, either
#: repeat with a period of at most ``PERIOD_MAX`` or, where they do not repeat, spread alike (``spread_alike``).
#: The period is judged on the last ``PERIOD_WINDOW`` samples (a transient before them does not count).
SETTLE_WINDOW = 16
PERIOD_WINDOW = 2 * SETTLE_WINDOW
#: Section samples count as repeating when they agree to this fraction of the scale ``v`` (velocities) or
#: ``v / omega1`` (displacements).
PERIOD_RTOL = 1e-4
#: Where the section does not repeat, its two windows count as one steady (chaotic or quasi-periodic) motion when
#: the range of each is at most this factor times the other's; a transient decaying to an orbit with a Floquet
#: multiplier of modulus below 0.957 shrinks its range by more than that over 16 samples.
SPREAD_RATIO = 2.0
#: The two windows of that comparison are as long as the samples allow up to this many each, so that the range of
#: a chaotic section is read over enough of its points to be steady.
SPREAD_WINDOW = 64
#: The same for the largest change over ``q`` samples (``spread_alike``), looser because a maximum over a few
#: pairs of a chaotic section scatters more than its range: a transient closing in on a period-``q`` orbit with a
#: multiplier of modulus below 0.917 shrinks it by more than that over 16 samples.
CLOSING_RATIO = 4.0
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


@dataclass(frozen=True, eq=False)
class Sections(ReadOnlyArrays):
    """The Poincare sections of a window of a run and what they say: the one reading of the period and of the
    settling, shared by :func:`summarize` and the sweep (read-only arrays).

    Attributes
    ----------
    impact_velocity : ndarray
        The absolute bit velocity ``x1' + v`` [m/s] at each ``contact_on`` event of the window.
    stick_x1 : ndarray
        The relative bit displacement ``x1`` [m] at each ``slip`` event (end of a stick) of the window or, when the
        window has none, at each upward zero crossing of ``x1'`` (from the samples, cubic Hermite).
    at_slip : bool
        Which of the two ``stick_x1`` holds (True: at ``slip`` events).
    period_x1 : int
        Period of ``stick_x1`` (0: none up to ``PERIOD_MAX``).
    period : int
        Period of the motion, 0 when either section does not repeat: where there are impacts, the period of
        ``impact_velocity`` (the blows per period of the orbit, ``n_impacts`` of ``find_periodic_orbit``), else
        ``period_x1``. A vibro-impact orbit whose bit oscillates twice per blow is period 1, as its blows are.
    settled : bool
        The sections read the same over two windows of ``SETTLE_WINDOW`` samples: they repeat (``period > 0``) or
        they spread alike (``spread_alike``); also True where the window holds no section point at all. A period
        whose divisor the last window alone repeats with is a spiral closing in on the shorter orbit: not settled
        (and ``period`` 0).
    """

    impact_velocity: np.ndarray
    stick_x1: np.ndarray
    at_slip: bool
    period_x1: int
    period: int
    settled: bool


def section_period(values: np.ndarray, atol: float) -> int:
    """The period of a Poincare section [samples], the one reading: ``signal.detect_period`` to ``atol`` over the
    last ``PERIOD_WINDOW`` samples, up to ``PERIOD_MAX``, with at least ``max(2 q, 4)`` comparisons for period q."""
    return detect_period(
        values, rtol=0.0, atol=atol, max_period=PERIOD_MAX, min_repeats=2, window=PERIOD_WINDOW, min_comparisons=4
    )


def spread_alike(values: np.ndarray) -> bool:
    """Whether the last two windows of section samples spread alike, each window half of the last samples, at
    least ``SETTLE_WINDOW`` (else False) and at most ``SPREAD_WINDOW`` long: the range of each window at most
    ``SPREAD_RATIO`` times the other's, and, for
    every ``q`` up to ``PERIOD_MAX``, the largest change over ``q`` samples at most ``CLOSING_RATIO`` times the
    other window's. The changes over ``q`` samples shrink where the motion still closes in on a period-``q``
    orbit, whose points keep their range; on a chaotic or quasi-periodic set none of them shrinks for long."""
    v = np.asarray(values, dtype=float)
    if v.size < 2 * SETTLE_WINDOW:
        return False
    w = min(v.size // 2, SPREAD_WINDOW)
    older, newer = v[-2 * w : -w], v[-w:]
    for q in range(PERIOD_MAX + 1):
        a = np.ptp(older) if q == 0 else np.max(np.abs(older[q:] - older[:-q]))
        b = np.ptp(newer) if q == 0 else np.max(np.abs(newer[q:] - newer[:-q]))
        ratio = SPREAD_RATIO if q == 0 else CLOSING_RATIO
        if not (b <= ratio * a and a <= ratio * b):
            return False
    return True


def _closing_in(values: np.ndarray, period: int, atol: float) -> bool:
    """Whether a section read as period ``period`` repeats with a divisor of it over its last ``SETTLE_WINDOW``
    samples alone: a spiral closing in on that shorter orbit, which passes the longer period to ``atol`` first."""
    newer = np.asarray(values, dtype=float)[-SETTLE_WINDOW:]
    return any(
        period % d == 0 and newer.size > 2 * d and bool(np.all(np.abs(newer[d:] - newer[:-d]) <= atol))
        for d in range(1, period)
    )


def read_sections(
    result: Result, t_from: float, before: Sections | None = None, rtol: float = PERIOD_RTOL
) -> Sections:
    """The Poincare sections of ``result`` from ``t_from`` on (see :class:`Sections`) and their reading.

    Parameters
    ----------
    result : Result
        A run; samples are needed only where the window has no ``slip`` event (the ``stick_x1`` section is then
        read at the upward zero crossings of ``x1'``).
    t_from : float
        Start of the window [s].
    before : Sections, optional
        The sections of the window just before this run (a run continued from where an earlier one ended): their
        points come first, for the period and the settling (``stick_x1`` only where both read it alike).
    rtol : float
        Tolerance of the period, as a fraction of the scale ``v`` (velocities) or ``v / omega1`` (displacements).
    """
    p = result.params
    ev = result.events
    tail = ev.t >= t_from
    impact_velocity = ev.state[tail & (ev.kind == "contact_on"), 2] + p.v
    slip = tail & (ev.kind == "slip")
    at_slip = bool(np.any(slip))
    if at_slip:
        stick_x1 = ev.state[slip, 0]
    else:
        w = result.t >= t_from
        stick_x1 = values_at_upward_crossings(result.t[w], result.x1[w], result.v1[w])
    if before is not None:
        impact_velocity = np.concatenate([before.impact_velocity, impact_velocity])
        if before.at_slip == at_slip:
            stick_x1 = np.concatenate([before.stick_x1, stick_x1])
    period_x1 = section_period(stick_x1, rtol * (p.v / p.omega1))
    period_impact = section_period(impact_velocity, rtol * p.v) if impact_velocity.size else 1
    if period_x1 == 0 or period_impact == 0:
        period = 0
    else:  # in blows where it strikes: a stick-slip cycle or a bit oscillation more per blow is one orbit still
        period = period_impact if impact_velocity.size else period_x1
    deciding, atol = (impact_velocity, rtol * p.v) if impact_velocity.size else (stick_x1, rtol * (p.v / p.omega1))
    if period and _closing_in(deciding, period, atol):
        settled = False
        period = 0
    elif period or stick_x1.size == 0:
        settled = True
    else:
        # Blows sparser than one per four stick-section points (intermittent impacts) are too few to show a trend
        # over the window: the stick section judges alone there. An orbit with one blow per two bit oscillations
        # is not sparse: its blows are judged.
        sparse = 4 * impact_velocity.size < stick_x1.size and impact_velocity.size < 2 * SETTLE_WINDOW
        settled = spread_alike(stick_x1) and (sparse or spread_alike(impact_velocity))
    return Sections(impact_velocity, stick_x1, at_slip, period_x1, period, settled)


@dataclass(frozen=True)
class Summary:
    """Steady-state measures over the tail of a run.

    Attributes
    ----------
    frequency : float
        Cycle frequency [rad/s] from the upward zero crossings of the relative bit velocity ``x1'``
        (NaN if fewer than two cycles).
    fft_frequency : float
        Dominant frequency [rad/s] of the bit's relative displacement ``x1`` over the window (Hann window,
        interpolated peak).
    period : float
        ``2 pi / frequency`` [s].
    cycles : int
        Number of full cycles measured.
    period_n : int
        Period of the motion from its Poincare sections (``Sections.period``: in blows where it strikes, else in
        stick ends or bit oscillations): 1 periodic, n > 1 a period-n (multi-cycle) orbit, 0 none found up to
        ``PERIOD_MAX``.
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
        The striker's velocity has more local maxima than the bit has cycles (the paper's beta = 0.1 case): a
        descriptor beside the regime, not a regime of its own.
    reversals_per_cycle : float
        Backward-slip onsets per cycle.
    settling_time : float
        Time [s] after which the bit's velocity maximum per cycle stays within 1 % of its final range (see
        ``settling_index``).
    regime : str
        One of ``REGIMES`` (:func:`classify` of the event log and the sections).
    t_from : float
        Start of the measured window [s].
    lyapunov : float
        The largest Lyapunov exponent over the window [1/s] when the run carries a Lyapunov trace
        (``simulate(..., variational=True, lyapunov_interval=...)``); else NaN.
    lyapunov_spread : float
        How far its running estimate strays over the second half of the window [1/s] (NaN without a trace).
    settled : bool
        The sections have settled (``Sections.settled``); False where the regime is ``"unsettled"``.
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
    settled: bool = True

    __repr__ = short_repr
    _repr_html_ = html_repr


def failed_summary(t_from: float = float("nan")) -> Summary:
    """The summary recorded for a run that raised an ``IntegrationError`` (regime ``"failed"``)."""
    nan = float("nan")
    return Summary(nan, nan, nan, 0, 0, nan, nan, nan, nan, nan, nan, nan, False, nan, nan, "failed", t_from)


def classify(
    has_stick: bool, has_impacts: bool, period_n: int, oscillating: bool = True,
    lyapunov: float = float("nan"), lyapunov_spread: float = 0.0, settled: bool = True,
) -> str:
    """The regime label (one of ``REGIMES``) from the event log and the Poincare sections of the steady window.

    Parameters
    ----------
    has_stick : bool
        The bit sticks in the window.
    has_impacts : bool
        The striker hits the bit in the window.
    period_n : int
        Period of the motion (``Sections.period``; 0: none found). A periodic motion with impacts is
        ``"periodic_vibro_impact"`` for period 1 (every blow alike) and ``"multi_cycle"`` for more, whatever the
        shape of its curves within the period.
    oscillating : bool
        False when the window holds no full cycle: then steady sliding (``"slip_only"``), or ``"unsettled"`` if it
        still sticks or strikes.
    lyapunov, lyapunov_spread : float
        The largest Lyapunov exponent over the window and the spread of its running estimate [1/s]. Where the
        sections do not repeat but have settled, a finite exponent tells the two readings apart: ``"chaotic"``
        above ``max(CHAOS_SPREAD_FACTOR lyapunov_spread, CHAOS_FLOOR)``, else ``"quasi_periodic"`` (a torus, or a
        periodic orbit longer than the section's window). NaN (not computed): ``"irregular"``.
    settled : bool
        The sections have settled (``Sections.settled``). Where they neither repeat nor have settled:
        ``"unsettled"``, whatever the exponent.
    """
    if not oscillating:
        return "unsettled" if (has_stick or has_impacts) else "slip_only"
    if period_n == 0:
        if not settled:
            return "unsettled"
        if not np.isfinite(lyapunov):
            return "irregular"
        return "chaotic" if lyapunov > max(CHAOS_SPREAD_FACTOR * lyapunov_spread, CHAOS_FLOOR) else "quasi_periodic"
    if not has_impacts:
        return "stick_slip" if has_stick else "slip_only"
    return "multi_cycle" if period_n > 1 else "periodic_vibro_impact"


class _Window(NamedTuple):
    """The measured window of a run: from the first to the last upward zero crossing of ``x1'`` after ``t0``."""

    t0: float
    a: float
    b: float
    cycles: int


def _window(result: Result, t_from: float | None) -> _Window:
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
        return _Window(float(t0), float(crossings[0]), float(crossings[-1]), int(cycles))
    return _Window(float(t0), float(t0), float(t[-1]), 0)


def _extra_oscillation(result: Result, win: _Window) -> bool:
    """More local maxima of the striker's velocity in the window than 1.5 per cycle of the bit."""
    t = result.t
    inside = (t >= win.a) & (t <= win.b)
    _, v2max = local_maxima(t[inside], result.v2[inside])
    return bool(win.cycles and v2max.size > 1.5 * win.cycles)


def _settling_time(result: Result) -> float:
    """When the bit's velocity maximum per cycle settles over the whole run (``signal.settling_index``)."""
    tm, um = local_maxima(result.t, result.bit_velocity)
    k = settling_index(um)
    return float(tm[k]) if um.size and k < tm.size else float("nan")


def _mean_finite(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(x.mean()) if x.size else float("nan")


def summarize(
    result: Result, t_from: float | None = None, section_rtol: float = PERIOD_RTOL, *, before: Sections | None = None
) -> Summary:
    """Steady measures over the tail of a run: frequency, period, stick fraction, impacts, regime.

    The period and the regime are read from the Poincare sections of :func:`read_sections`, the sweep's reading,
    so a run and a sweep point of the same run get the same regime.

    Parameters
    ----------
    result : Result
        A run with samples (``t_eval`` not empty), fine enough to resolve a cycle (the default 1 ms is).
    t_from : float, optional
        Start of the measured window [s]; default the second half of the run.
    section_rtol : float
        Tolerance of the period of the Poincare sections, as a fraction of the scale ``v`` (velocities) or
        ``v / omega1`` (displacements); default ``PERIOD_RTOL``, the sweep's.
    before : Sections, optional
        The sections read just before this run, for a run continued from where an earlier one ended
        (:func:`read_sections`).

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
    return summarize_with_sections(result, t_from, section_rtol, before=before)[0]


class TailReading(NamedTuple):
    """What every reading of a tail needs, read once (:func:`read_tail`): the window, the Poincare sections, the
    cycle counts from the event log and the samples, and the regime. :func:`summarize` adds its descriptors (the
    FFT frequency, the impacts' energy, impulse and phase, the settling time); the sweep's table holds none of
    those and reads this alone."""

    window: _Window
    sections: Sections
    stick_fraction: float
    impacts: int
    reversals: int
    striker_velocity_swing: float
    striker_extra_oscillation: bool
    lyapunov: float
    lyapunov_spread: float
    regime: str

    @property
    def cycles(self) -> int:
        return self.window.cycles

    @property
    def frequency(self) -> float:
        """Mean angular frequency of the bit's cycles in the window [rad/s] (NaN without a cycle)."""
        w = self.window
        return float(2.0 * np.pi * w.cycles / (w.b - w.a)) if w.cycles else float("nan")

    def per_cycle(self, count: int) -> float:
        return count / self.window.cycles if self.window.cycles else float("nan")


def read_tail(
    result: Result, t_from: float | None = None, section_rtol: float = PERIOD_RTOL, *, before: Sections | None = None
) -> TailReading:
    """The :class:`TailReading` of a run over ``t >= t_from`` [s] (arguments as :func:`summarize`'s)."""
    require("result", result, Result)
    win = _window(result, t_from)
    t = result.t
    w = t >= win.t0
    in_window = (t >= win.a) & (t <= win.b)
    stick_fraction = float(np.mean(result.mode[in_window] == STICK)) if np.any(in_window) else float("nan")
    ev = result.events
    in_ev = (ev.t >= win.a) & (ev.t < win.b)
    sec = read_sections(result, win.t0, before, section_rtol)
    lam = spread = float("nan")
    if result.lyapunov_times is not None and result.lyapunov_trace is not None:
        lam, spread = largest_over(result.lyapunov_times, result.lyapunov_trace, win.t0)
    # Stick and impacts from the event log, so a stick shorter than a sample still counts (and a stick in the
    # samples' modes, for a window that starts inside one).
    tail = ev.t >= win.t0
    has_stick = bool(np.any(tail & (ev.kind == "stick"))) or bool(stick_fraction > 0)
    has_impacts = bool(np.any(tail & (ev.kind == "contact_on")))
    v2 = result.v2[w]
    return TailReading(
        window=win,
        sections=sec,
        stick_fraction=stick_fraction,
        impacts=int(np.sum(in_ev & (ev.kind == "contact_on"))),
        reversals=int(np.sum(in_ev & (ev.kind == "reversal"))),
        striker_velocity_swing=float(v2.max() - v2.min()),
        striker_extra_oscillation=_extra_oscillation(result, win),
        lyapunov=lam,
        lyapunov_spread=spread,
        regime=classify(has_stick, has_impacts, sec.period, oscillating=win.cycles > 0, lyapunov=lam,
                        lyapunov_spread=spread, settled=sec.settled),
    )


def summarize_with_sections(
    result: Result, t_from: float | None = None, section_rtol: float = PERIOD_RTOL, *, before: Sections | None = None
) -> tuple[Summary, Sections]:
    """:func:`summarize` and the :class:`Sections` it read the period from."""
    tr = read_tail(result, t_from, section_rtol, before=before)
    win, cycles = tr.window, tr.cycles
    t = result.t
    w = t >= win.t0
    imp = impacts(result, win.a, win.b, period=(win.b - win.a) / cycles if cycles else None)
    try:
        fft_f = fft_frequency(t[w], result.x1[w])
    except ValueError:
        fft_f = float("nan")
    frequency = tr.frequency
    return Summary(
        frequency=frequency,
        fft_frequency=fft_f,
        period=float(2 * np.pi / frequency) if cycles else float("nan"),
        cycles=int(cycles),
        period_n=tr.sections.period,
        stick_fraction=tr.stick_fraction,
        impacts_per_cycle=tr.per_cycle(tr.impacts),
        impact_energy=_mean_finite(imp.energy),
        impact_impulse=_mean_finite(imp.impulse),
        impact_phase=_mean_finite(imp.phase),
        striker_velocity_swing=tr.striker_velocity_swing,
        bit_velocity_max=float(result.bit_velocity[w].max()),
        striker_extra_oscillation=tr.striker_extra_oscillation,
        reversals_per_cycle=tr.per_cycle(tr.reversals),
        settling_time=_settling_time(result),
        regime=tr.regime,
        t_from=win.t0,
        lyapunov=tr.lyapunov,
        lyapunov_spread=tr.lyapunov_spread,
        settled=tr.sections.settled,
    ), tr.sections


# --------------------------------------------------------------------------------------------------------
# A drift through the window: the one test of a build-up that the two-window settling cannot see.

#: A tail whose Poincare section (the bit's velocity maxima) spans more than this share of its mean ...
TREND_SPREAD = 0.01
#: ... and whose values rank with time (Spearman's rho) beyond this is still drifting: a transient. Measured on the
#: paper's scenes (from rest, and launched 1e-12 off): the build-up of 5-30 s runs has rho 0.97-1.00 and spreads of
#: 2-37 %; the irregular motion over 60-120 s abs(rho) <= 0.19, and over 30-60 s of a 60-s run, which still grows a
#: little, -0.04 to 0.51 (10 launches each of Dormand-Prince and Verner at rtol 1e-8; spreads 10-12 %); a settled
#: cycle a spread below 1e-4. The threshold lies midway between 0.51 and 0.97.
TREND_RHO = 0.75


class Trend(NamedTuple):
    """How the Poincare section (the bit's velocity maxima) of a tail drifts: ``spread``, its range over its mean
    [-]; ``rho``, the rank correlation of its values with time (0 when they do not vary)."""

    spread: float
    rho: float

    @property
    def drifting(self) -> bool:
        """Whether the section still grows or decays through the window (``TREND_SPREAD``, ``TREND_RHO``)."""
        return self.spread > TREND_SPREAD and abs(self.rho) > TREND_RHO


def section_trend(result: Result, t_from: float) -> Trend:
    """The :class:`Trend` of the run's Poincare section over ``t >= t_from`` [s] (a run with samples).

    :func:`summarize` reads a tail as ``"unsettled"`` when its two windows neither repeat nor spread alike; a
    section that rises steadily through the whole window (the build-up from rest of a short run) spreads alike in
    both and passes that test, so a reading that must say whether the run has settled checks this too
    (``Summary.regime != "unsettled" and not section_trend(...).drifting``).
    """
    tm, um = local_maxima(np.asarray(result.t), np.asarray(result.bit_velocity))
    w = um[tm >= t_from]
    if w.size < 4 or not np.mean(w):
        return Trend(0.0, 0.0)
    spread = float(np.ptp(w) / abs(np.mean(w)))
    if spread < 1e-6:
        return Trend(spread, 0.0)
    ranks = np.argsort(np.argsort(w))
    return Trend(spread, float(np.corrcoef(np.arange(w.size), ranks)[0, 1]))


def settled(summary: Summary, result: Result) -> bool:
    """Whether the run has settled over the summary's window: its sections settled (not ``"unsettled"``) and not
    drifting through it (:func:`section_trend`). A failed run (``failed_summary``: no window) has not."""
    if summary.regime in ("unsettled", "failed") or not np.isfinite(summary.t_from):
        return False
    return not section_trend(result, summary.t_from).drifting
