"""Linear analysis of the no-impact system (eq 5): normal frequencies and the stability of steady sliding."""

from __future__ import annotations

from dataclasses import dataclass

from .. import _core
from .._support.checks import require
from .._support.display import html_repr, short_repr
from ..core.params import Params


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

    __repr__ = short_repr
    _repr_html_ = html_repr


def _pair(values: list[float]) -> tuple[float, float]:
    return (float(values[0]), float(values[1]))


def natural_frequencies(params: Params | None = None) -> NaturalFrequencies:
    """Eigen-analysis of eq 5 (the paper's section 3.2.3), computed in C++ with Eigen.

    Parameters
    ----------
    params : Params, optional
        Default ``Params()``, the paper's case.

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.

    Examples
    --------
    >>> import vibrodrill as vd
    >>> [round(w, 2) for w in vd.natural_frequencies(vd.Params()).undamped]   # rad/s; the paper: 29.34, 15.97
    [29.37, 15.96]
    """
    p = Params() if params is None else require("params", params, Params)
    a = _core.linear_analysis(p.to_core())
    return NaturalFrequencies(
        undamped=_pair(a.undamped),
        damped=_pair(a.damped),
        damping_ratio=_pair(a.damping_ratio),
        omega1=a.omega1,
        omega2=a.omega2,
        ratio=a.ratio,
        omega_bit_partial=a.omega_bit_partial,
        sliding_growth_rate=_pair(a.sliding_growth_rate),
        sliding_frequency=_pair(a.sliding_frequency),
        friction_slope=a.friction_slope,
    )
