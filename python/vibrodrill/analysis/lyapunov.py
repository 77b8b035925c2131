"""Readings of a Lyapunov trace: the largest exponent over a window of a run, and its spread.

The trace is what the core's QR steps record (``Result.lyapunov_times`` and ``Result.lyapunov_trace``, or a
:class:`vibrodrill.studies.lyapunov.LyapunovSpectrum`): running Benettin sums of ``log R_ii``. The run itself is
made by :func:`vibrodrill.lyapunov_exponents`; this module only reads its arrays, so the regime classifier
(``analysis.measures``) can use it too.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._support.checks import finite_real, reject, to_reals

__all__ = ["largest_over"]


def largest_over(times: np.ndarray, trace: np.ndarray, t_from: float, origin: float = 0.0) -> tuple[float, float]:
    """The largest Lyapunov exponent over ``[t_from, times[-1]]`` from a run's trace, and its spread [1/s].

    Benettin's sums are additive, so the exponent over a window of a run is the growth of a column's sum of
    ``log R_ii`` across it: ``(s(t_end) - s(t_k)) / (t_end - t_k)`` from the first QR step ``t_k >= t_from``
    (the frame is aligned by the run before it). The largest is the column whose window estimate is largest
    (column 0 once the frame has converged; over the whole trace it is ``LyapunovSpectrum.largest``). The
    spread is the largest distance of that column's running estimate from its final value over the second half
    of the window.

    Parameters
    ----------
    times : ndarray, shape (n,)
        QR step times [s]: ``Result.lyapunov_times`` (from the start of the run), or
        ``LyapunovSpectrum.times`` with ``origin = LyapunovSpectrum.t_from``.
    trace : ndarray, shape (n, 4)
        Running exponents [1/s]: the sums of ``log R_ii`` since ``origin`` over ``times - origin``
        (``Result.lyapunov_trace``, ``LyapunovSpectrum.trace``).
    t_from : float
        Start of the window [s], on the clock of ``times``.
    origin : float
        Where the trace's sums start, on the clock of ``times`` [s] (0 for a ``Result``'s trace).

    Returns
    -------
    (float, float)
        The exponent and its spread; NaN and NaN when fewer than two QR steps fall in the window.

    Raises
    ------
    ValueError
        For ``times`` not finite and strictly increasing, ``trace`` not of shape ``(times.size, 4)``, or a
        ``t_from`` that is not finite (the message names it, its value and the valid range).
    TypeError
        For an argument, or an element of one, that is not a real (a bool, a str, a complex, None).
    """
    times, trace, t_from = _checked_trace(times, trace, t_from)
    origin = finite_real("origin", origin)
    k = int(np.searchsorted(times, t_from))
    if times.size - k < 2 or not times[k] > origin:
        return math.nan, math.nan
    finite = np.all(np.isfinite(trace[k:]), axis=0)  # a collapsed direction's column is -inf throughout
    if not finite.any():
        return math.nan, math.nan
    sums = trace[k:, finite] * (times[k:] - origin)[:, None]
    elapsed = times[k + 1:] - times[k]
    running = (sums[1:] - sums[0]) / elapsed[:, None]
    j = int(np.argmax(running[-1]))
    estimate = float(running[-1, j])
    late = elapsed >= 0.5 * elapsed[-1]
    return estimate, float(np.max(np.abs(running[late, j] - estimate)))


def _checked_trace(times: Any, trace: Any, t_from: Any) -> tuple[np.ndarray, np.ndarray, float]:
    """``largest_over``'s arguments, strictly: ``times`` a 1-D array of finite, strictly increasing reals, ``trace``
    a real array of shape ``(times.size, 4)``, ``t_from`` a finite real (a str compared as NaN before, mismatched
    lengths failed inside numpy's broadcasting, repeated times divided by zero)."""
    times_text = "must be a one-dimensional array of finite, strictly increasing QR step times [s]"
    times_a = to_reals("times", times, times_text)
    if not (np.all(np.isfinite(times_a)) and np.all(np.diff(times_a) > 0)):
        raise reject("times", times, times_text)
    trace_text = f"must be a real array of shape ({times_a.size}, 4): the running exponents at each of times [1/s]"
    trace_a = to_reals("trace", trace, trace_text, ndim=2)
    if trace_a.shape != (times_a.size, 4):
        raise reject("trace", trace, trace_text)
    return times_a, trace_a, finite_real("t_from", t_from)
