"""Measures of sampled signals: crossings, maxima, the dominant frequency, the period of a Poincare section and
its settling. Plain numpy on arrays; nothing here knows the drill model."""

from __future__ import annotations

import numpy as np


def upward_crossings(t: np.ndarray, x: np.ndarray, level: float = 0.0) -> np.ndarray:
    """Times where ``x`` crosses ``level`` upward, linearly interpolated between samples."""
    d = np.asarray(x, dtype=float) - level
    k = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    return t[k] - d[k] * (t[k + 1] - t[k]) / (d[k + 1] - d[k])


def values_at_upward_crossings(t: np.ndarray, x: np.ndarray, dx: np.ndarray) -> np.ndarray:
    """``x`` where its derivative ``dx`` crosses zero upward (the minima of ``x``).

    The crossing time comes from linear interpolation of ``dx``; ``x`` there from the cubic Hermite interpolant
    of ``(x, dx)`` between the two samples, accurate to O(h^4) (linear interpolation of ``x`` alone would be off
    by up to ``x'' h^2 / 8``, about 20 um at 2-ms samples of the bit: enough to hide periodicity).
    """
    k = np.nonzero((dx[:-1] < 0) & (dx[1:] >= 0))[0]
    if k.size == 0:
        return np.empty(0)
    h = t[k + 1] - t[k]
    s = -dx[k] / (dx[k + 1] - dx[k])  # where dx crosses zero, as a fraction of the sample interval
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return np.asarray(h00 * x[k] + h10 * h * dx[k] + h01 * x[k + 1] + h11 * h * dx[k + 1])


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

    Raises
    ------
    ValueError
        For fewer than 16 samples or a non-uniform ``t``.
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


def detect_period(
    values: np.ndarray,
    rtol: float = 1e-3,
    max_period: int = 8,
    min_repeats: int = 3,
    *,
    atol: float = 0.0,
    window: int | None = None,
    min_comparisons: int = 0,
) -> int:
    """Smallest n such that a Poincare-section sequence repeats with period n (0: none up to ``max_period``).

    ``values[k + n]`` must equal ``values[k]`` within ``atol + rtol * scale`` for every ``k``, ``scale`` the
    sequence's magnitude (``max(|values|, ptp(values))``). A period n is tried only while the sequence holds at
    least ``min_repeats`` periods past the first and at least ``min_comparisons`` pairs.

    Parameters
    ----------
    values : array_like
        Section samples, in order.
    rtol : float
        Tolerance relative to the sequence's scale [-].
    max_period : int
        Longest period looked for [samples].
    min_repeats : int
        Repeats of the period needed besides the first.
    atol : float
        Absolute tolerance, in the values' unit.
    window : int, optional
        Judge only the last ``window`` samples (a transient before them does not count).
    min_comparisons : int
        Fewest pairs ``(k, k + n)`` that must agree.
    """
    v = np.asarray(values, dtype=float)
    if window is not None:
        v = v[max(v.size - window, 0) :]
    if v.size == 0:
        return 0
    tol = atol
    if rtol:
        tol = tol + rtol * max(np.max(np.abs(v)), np.ptp(v), 1e-300)
    for n in range(1, max_period + 1):
        if v.size - n < max(min_repeats * n, min_comparisons):
            break
        if np.all(np.abs(v[n:] - v[:-n]) <= tol):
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
