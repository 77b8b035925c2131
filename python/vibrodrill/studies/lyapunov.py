"""Lyapunov exponents of the hybrid flow: Benettin's QR method on the core's variational equations.

The core integrates ``Phi' = J Phi`` (the Jacobian of eqs 2-6 in the current mode) and applies the saltation
matrix ``S = R + (f+ - R f-) grad(g)^T / (grad(g) . f-)`` at every stick, slip, reversal and contact switch; with
``lyapunov_interval`` it replaces ``Phi`` by the ``Q`` of its QR factorisation every interval of model time and
sums ``log R_ii`` (``cpp/src/hybrid/lyapunov.cpp``). This module runs the transient, then that run, and reads
the spectrum and its convergence.

Sticking: a slip -> stick switch fixes ``x1' = -v``, so its saltation matrix has a zero singular value and
``Phi`` loses a direction for good. The fourth exponent is then reported as exactly ``-inf`` (decided from the
mode sequence, never from a rounding residue of ``R_44``); the three others are those of the rank-3 product.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _core
from .._core import IntegrationError, Interrupted
from .._support.checks import finite_real, positive_real, reject, require
from .._support.display import html_repr, short_repr
from .._support.frozen import ReadOnlyArrays
from ..analysis.lyapunov import largest_over
from ..core.options import SolverOptions
from ..core.params import Params
from ..core.simulation import Cancel, Result, simulate

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from ..core.simulation import SolverShortcuts

__all__ = ["LYAPUNOV_INTERVAL", "LyapunovSpectrum", "lyapunov_exponents"]

#: Default model time between QR steps [s]. Measured (docs/lyapunov.rst): on the README's stable orbit the
#: exponents at 0.01, 0.05 and 0.2 s agree to 2e-6 1/s; on the paper's impact scene (largest exponent about
#: 1.3 1/s, so Phi stretches by e^(1.3 x 0.05) = 1.07 between steps) the cost is 2.3x a plain run with
#: Dormand-Prince (2.8x at 0.01 s: every QR step restarts the integrator) and 4.0x with BDF (10x at 0.01 s).
LYAPUNOV_INTERVAL = 0.05


@dataclass(frozen=True)
class LyapunovSpectrum(ReadOnlyArrays):
    """The Lyapunov spectrum of one trajectory and its convergence (arrays read-only).

    Attributes
    ----------
    exponents : ndarray, shape (4,)
        The exponents [1/s] over the window, in descending order. The fourth is ``-inf`` when the bit switched
        into stick in the window (sticking contracts a direction completely); one of the others is the flow's
        own direction (0 on a periodic orbit, to the convergence of the estimate).
    times : ndarray, shape (n,)
        Times of the QR steps [s], in ``(t_from, t_to]``.
    trace : ndarray, shape (n, 4)
        The running estimate at each of ``times``: the sums of ``log R_ii`` since ``t_from`` over the time
        elapsed [1/s], in the order of the orthonormal frame's columns (column 0 converges to the largest).
    params : Params
        The parameters of the run.
    t_from, t_to : float
        The window [s]: after the transient ``t_from`` up to where the run ended (``t_end``, or where an early
        stop settled).
    interval : float
        Model time between QR steps [s].
    complete : bool
        False for the partial spectrum an early stop carries.
    settings : dict
        The Lyapunov run's ``Result.settings`` (method, tolerances, ...).
    """

    exponents: np.ndarray
    times: np.ndarray
    trace: np.ndarray
    params: Params
    t_from: float
    t_to: float
    interval: float
    complete: bool
    settings: dict[str, Any]

    __repr__ = short_repr
    _repr_html_ = html_repr

    @property
    def largest(self) -> float:
        """The largest exponent [1/s] (NaN when the window holds no QR step): ``exponents[0]``, the largest
        column of the trace's last row (``largest_over`` picks the largest column the same way, over a window that
        starts at its first QR step)."""
        return float(self.exponents[0])

    @property
    def spread(self) -> float:
        """How far the running estimate of the largest exponent strays from its final value over the second
        half of the window [1/s] (``largest_over``): the convergence the trace shows."""
        return largest_over(self.times, self.trace, self.t_from, origin=self.t_from)[1]


@dataclass(frozen=True)
class _Derived:
    """One run ``lyapunov_exponents`` derives, and how its ``t_end`` reads in the caller's terms.

    ``expression`` is that ``t_end`` written in the caller's arguments (``t_transient``, ``t_end - t_transient``,
    ``t_end / 2`` where the caller left ``t_transient`` at its default); ``name`` and ``value`` are the argument a
    message about it blames (``t_end`` itself when the run's ``t_end`` is its default half); ``role`` what the run
    is."""

    name: str
    value: float
    expression: str
    role: str

    def message(self, e: ValueError) -> ValueError:
        """The core's message about this run (``name = value is out of range: ...``) in the caller's terms: its
        ``t_end`` as ``expression`` and its ``lyapunov_interval`` as ``interval``, whichever argument it names."""
        head, sep, rest = str(e).partition(" is out of range: ")
        if not sep:
            return e
        rest = _T_END.sub(self._t_end, rest).replace("lyapunov_interval", "interval")
        core_name, _, core_value = head.partition(" = ")
        if core_name == "t_end":
            if self.name == self.expression:
                return ValueError(f"{self.name} = {core_value} is out of range (as {self.role}): {rest}")
            return ValueError(f"{self.name} = {self.value!r} is out of range ({self.expression} = {core_value} s is "
                              f"{self.role}): {rest}")
        if core_name == "lyapunov_interval":
            return ValueError(f"interval = {core_value} is out of range (as the Lyapunov run's lyapunov_interval): "
                              f"{rest}")
        return ValueError(f"{head} is out of range: {rest}")

    def _t_end(self, match: re.Match[str]) -> str:
        """The run's ``t_end`` in a message as ``expression``, in parentheses inside a formula (``(t_end -
        t_transient) / interval``)."""
        bare = match.group(1) is not None or " " not in self.expression
        return self.expression + (match.group(1) or "") if bare else f"({self.expression})"


#: A ``t_end`` of the core's messages, which names the derived run's own span (with its `` = `` when it gives it).
_T_END = re.compile(r"\bt_end\b( = )?")


def _derived_runs(t_end: float, t_transient: float | None, t_from: float) -> tuple[_Derived, _Derived]:
    """The transient run (to ``t_from``) and the Lyapunov run (over ``t_end - t_from``) in the caller's terms."""
    if t_transient is None:
        note = ", with the default t_transient = t_end / 2"
        return (_Derived("t_end", t_end, "t_end / 2", "the transient run's t_end" + note),
                _Derived("t_end", t_end, "t_end / 2", "the Lyapunov run's t_end" + note))
    window = "t_end" if t_from == 0.0 else "t_end - t_transient"
    return (_Derived("t_transient", t_from, "t_transient", "the transient run's t_end; 0 skips that run"),
            _Derived(window, t_end - t_from, window, "the Lyapunov run's t_end"))


def _lyapunov_run_error(e: ValueError, given: SolverOptions, run: _Derived) -> ValueError:
    """The core's refusal of the Lyapunov run, naming what the caller wrote: the variational run this module adds
    needs switched friction and located events; any other message in the caller's terms (``run``)."""
    if str(e).startswith("variational = "):  # the variational run this function adds, not the caller's option
        return ValueError(
            f"friction = {given.friction!r}, event_location = {given.event_location!r} is out of range: "
            "lyapunov_exponents needs friction='switched' and event_location='roots' (the exponents come from "
            "the variational equations with the saltation matrix at every located switch)")
    return run.message(e)


def _spectrum(r: Result, p: Params, t_from: float, interval: float) -> LyapunovSpectrum:
    """The spectrum a Lyapunov run (started at t_from) carries, complete or partial."""
    assert r.lyapunov_times is not None and r.lyapunov_trace is not None  # the run had lyapunov_interval
    times = t_from + r.lyapunov_times
    trace = r.lyapunov_trace
    exponents = np.sort(trace[-1])[::-1].copy() if len(times) else np.full(4, math.nan)
    return LyapunovSpectrum(
        exponents=exponents,
        times=times,
        trace=trace,
        params=p,
        t_from=t_from,
        t_to=t_from + float(r.settings["t_end"]),
        interval=interval,
        complete=r.settings["stopped"] is None,
        settings=r.settings,
    )


def lyapunov_exponents(
    params: Params | None,
    t_end: float,
    y0: Sequence[float] | np.ndarray | None = None,
    *,
    t_transient: float | None = None,
    interval: float = LYAPUNOV_INTERVAL,
    options: SolverOptions | None = None,
    cancel: Cancel | None = None,
    **shortcuts: Unpack[SolverShortcuts],
) -> LyapunovSpectrum:
    """The Lyapunov spectrum of the trajectory from ``y0``, over ``[t_transient, t_end]``.

    A first run (events only, no variational equations) carries the state from ``y0`` through the transient;
    from there a second run integrates the variational equations with the saltation matrix at every event
    (eqs 2-6) and re-orthonormalises them every ``interval`` (Benettin's QR method) up to ``t_end``.

    Parameters
    ----------
    params : Params or None
        Model parameters; ``None``: ``Params()`` (the paper's case).
    t_end : float
        End of the run [s] (> ``t_transient``).
    y0 : array_like of 4 floats, optional
        Initial ``(x1, x2, x1', x2')`` [m, m, m/s, m/s] as in ``simulate`` (default the paper's launch).
    t_transient : float, optional
        Time left to the transient before the exponents are measured [s], in ``[0, t_end)``; default
        ``t_end / 2`` (as ``summarize`` and ``sweep`` measure the second half of a run). The estimate converges
        like ``1 / (t_end - t_transient)``: the trace shows how far.
    interval : float
        Model time between QR steps [s] (> 0, default ``LYAPUNOV_INTERVAL`` = 0.05 s).
    options : SolverOptions, optional
        How to integrate (as in ``simulate``); ``variational`` and ``lyapunov_interval`` are set here.
    cancel : object with ``is_set()``, optional
        As in ``simulate``: once set, the run stops with ``Interrupted``.
    **shortcuts
        Any field of :class:`SolverOptions` by name (``method="bdf"``, ``rtol=1e-10``...).

    Returns
    -------
    LyapunovSpectrum
        ``.exponents`` (4, descending, 1/s; the fourth ``-inf`` once the bit has switched into stick in the
        window), ``.largest``, ``.times`` and ``.trace`` (the running estimate).

    Raises
    ------
    ValueError
        For an argument out of range (the message names it, its value and the valid range).
    TypeError
        As ``simulate``.
    SolverError, ZenoError, BudgetError, Interrupted
        As ``simulate`` (Ctrl-C, or ``cancel`` set). Besides ``result`` the exception carries ``spectrum``: the
        partial ``LyapunovSpectrum`` up to where the run stopped (``complete = False``), or None when it stopped
        in the transient.
    """
    p = Params() if params is None else require("params", params, Params)
    t_end_f = positive_real("t_end", t_end)
    t_from = 0.5 * t_end_f if t_transient is None else finite_real("t_transient", t_transient)
    if not (0.0 <= t_from < t_end_f):
        raise reject("t_transient", t_transient, f"must lie in [0, t_end = {t_end_f!r})")
    interval_f = positive_real("interval", interval)
    for name in ("variational", "lyapunov_interval"):
        if name in shortcuts:
            raise TypeError(f"lyapunov_exponents() sets {name} itself: pass interval, not {name}")
    given = (SolverOptions() if options is None else require("options", options, SolverOptions)).replace(**shortcuts)
    transient, window = _derived_runs(t_end_f, t_transient, t_from)
    lyapunov_run = given.replace(variational=True, lyapunov_interval=interval_f)
    try:  # the Lyapunov run's checks, before the transient run (which would otherwise run first, for nothing)
        _core.check_run(p._core_view(), lyapunov_run.resolve(p)[0].to_core(), t_end_f - t_from, [0.0] * 4)
    except ValueError as e:
        raise _lyapunov_run_error(e, given, window) from None
    y = _after_transient(p, t_from, y0, given, cancel, transient)
    return _measure(p, t_end_f - t_from, y, given, lyapunov_run, cancel, window, t_from, interval_f)


def _after_transient(p: Params, t_from: float, y0: Sequence[float] | np.ndarray | None, given: SolverOptions,
                     cancel: Cancel | None, run: _Derived) -> Sequence[float] | np.ndarray | None:
    """The state at ``t_from`` from ``y0``: an events-only run through the transient (none for ``t_from = 0``);
    an early stop carries no spectrum, a bad argument is named in the caller's terms."""
    if t_from == 0.0:
        return y0
    try:
        return simulate(p, t_end=t_from, y0=y0, t_eval=[], options=given, cancel=cancel).y_end
    except (IntegrationError, Interrupted) as e:
        e.spectrum = None  # type: ignore[union-attr]
        raise
    except ValueError as e:
        raise run.message(e) from None


def _measure(p: Params, span: float, y: Sequence[float] | np.ndarray | None, given: SolverOptions,
             lyapunov_run: SolverOptions, cancel: Cancel | None, run: _Derived, t_from: float,
             interval: float) -> LyapunovSpectrum:
    """The Lyapunov run over ``span`` from ``y`` with ``lyapunov_run`` (the variational equations with a QR step
    every ``interval``); an early stop carries its partial spectrum, a bad argument is named in the caller's
    terms."""
    try:
        r = simulate(p, t_end=span, y0=y, t_eval=[], cancel=cancel, options=lyapunov_run)
    except ValueError as e:
        raise _lyapunov_run_error(e, given, run) from None
    except (IntegrationError, Interrupted) as e:
        partial = getattr(e, "result", None)
        e.spectrum = None if partial is None else _spectrum(partial, p, t_from, interval)  # type: ignore[union-attr]
        raise
    return _spectrum(r, p, t_from, interval)
