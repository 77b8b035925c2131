"""Design search: the parameters inside given bounds that maximise an objective, subject to a stable periodic
vibro-impact cycle.

A coarse grid over the bounds (``vd.sweep``, all cores), then ``refine`` finer grids around the best feasible
point; feasible means the simulated motion settled on a periodic vibro-impact cycle (regime
``"periodic_vibro_impact"``); the winner is then confirmed by shooting its periodic orbit and checking its Floquet
multipliers (``limit_cycle.find_periodic_orbit``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._support.checks import check_work, count_at_least, finite_reals, require
from .._support.display import html_repr, short_repr
from .._support.parallel import PartialInterrupt, ProgressArg
from .._support.renamed import renamed_arguments
from ..core.params import DEFAULT_HOLD, Hold, Params
from .orbits import PeriodicOrbit, find_periodic_orbit
from .sweep import POINT_BYTES, SweepResult, sweep


def impact_power(table: Mapping[str, np.ndarray]) -> np.ndarray:
    """Blow energy delivered per second [W]: mean blow energy x impacts per cycle x cycles per second."""
    return table["impact_energy"] * table["impacts_per_cycle"] * table["frequency"] / (2 * np.pi)


OBJECTIVES: dict[str, Callable[[Mapping[str, np.ndarray]], np.ndarray]] = {"impact_power": impact_power}


@dataclass(frozen=True)
class Design:
    """The outcome of :func:`design`.

    Attributes
    ----------
    params : Params
        The best feasible design.
    values : dict
        Its coordinates on the design axes.
    objective : float
        Its objective value (``impact_power`` in W unless a callable was given).
    orbit : PeriodicOrbit or None
        Its periodic orbit by shooting (None if shooting did not converge).
    stable : bool
        The orbit's Floquet multipliers are all inside the unit circle.
    rounds : list of SweepResult
        The coarse grid and each refinement.
    feasible_points : int
        Feasible points seen over all rounds.
    """

    params: Params
    values: dict[str, float]
    objective: float
    orbit: PeriodicOrbit | None
    stable: bool
    rounds: list[SweepResult]
    feasible_points: int

    __repr__ = short_repr
    _repr_html_ = html_repr


@renamed_arguments(base="params", n="resolution")
def design(
    params: Params,
    bounds: Mapping[str, tuple[float, float]],
    objective: str | Callable[[Mapping[str, np.ndarray]], np.ndarray] = "impact_power",
    resolution: int = 7,
    refine: int = 1,
    t_end: float = 60.0,
    progress: ProgressArg = None,
    hold: Hold = DEFAULT_HOLD,
    **sweep_kwargs: Any,
) -> Design:
    """Maximise ``objective`` over ``bounds`` subject to a periodic vibro-impact cycle.

    Parameters
    ----------
    params : Params
        Everything not in ``bounds``.
    bounds : dict axis -> (low, high)
        Any sweep axis (a ``Params`` field, ``beta`` or ``frequency_ratio``), SI units.
    objective : str or callable
        ``"impact_power"`` (blow energy per second, W), or a function of the sweep table (dict of columns) that
        returns one value per point, larger is better.
    resolution : int
        Values per axis in each grid (>= 2).
    refine : int
        Refinement rounds: each a grid of ``resolution`` values per axis over one coarse cell around the best point.
    t_end : float
        Simulated time per point [s].
    progress : bool or callable
        The sweeps' progress (see :func:`vibrodrill.sweep`).
    hold : {"k2", "frequency_ratio"}
        What a ``beta`` axis keeps besides ``m1`` (default ``"k2"``, ``params.DEFAULT_HOLD``), in the sweeps and
        for the winner.
    **sweep_kwargs
        Passed to :func:`vibrodrill.sweep` (``workers``, ``executor``, ``solver``, ...).

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        Bad bounds, counts or objective, or no feasible point in the coarse grid.
    KeyboardInterrupt
        Ctrl-C during one of the sweeps: the search needs every round, so it stops rather than refine a grid
        whose points were not all run. The exception's ``partial`` holds the rounds run (a list of
        ``SweepResult``, the last one interrupted).
    """
    base = require("params", params, Params)
    if not isinstance(bounds, Mapping) or not bounds:
        raise ValueError(f"bounds = {bounds!r} is out of range: give at least one axis with (low, high)")
    lo: dict[str, float] = {}
    hi: dict[str, float] = {}
    for ax, lh in bounds.items():
        pair = finite_reals(f"bounds[{ax!r}]", lh)
        if len(pair) != 2 or not pair[0] < pair[1]:
            raise ValueError(f"bounds[{ax!r}] = {lh!r} is out of range: must be (low, high) with low < high")
        lo[ax], hi[ax] = pair
    n = count_at_least("resolution", resolution, 2)
    check_work("resolution", repr(n), n ** len(lo), POINT_BYTES, f"points in each grid of {len(lo)} axes")
    refine = count_at_least("refine", refine, 0)
    f = OBJECTIVES.get(objective) if isinstance(objective, str) else objective
    if f is None or not callable(f):
        raise ValueError(
            f"objective = {objective!r} is out of range: must be one of {sorted(OBJECTIVES)} or a callable"
        )
    limits = {ax: (lo[ax], hi[ax]) for ax in bounds}
    rounds: list[SweepResult] = []
    best: tuple[float, dict[str, float]] | None = None
    feasible = 0
    for _ in range(refine + 1):
        grid = {ax: np.linspace(lo[ax], hi[ax], n) for ax in bounds}
        res = sweep(base, grid=grid, t_end=t_end, progress=progress, hold=hold, **sweep_kwargs)
        rounds.append(res)
        if res.interrupted:  # a search over part of a grid would mislead: stop, with the rounds run
            raise PartialInterrupt(f"design interrupted in round {len(rounds)} of {refine + 1}: the rounds run are "
                                   "in .partial (the last one partial)", rounds)
        ok = res.ok & (res.column("regime") == "periodic_vibro_impact")
        vals = np.asarray(f(res.table), dtype=float)
        ok &= np.isfinite(vals)
        feasible += int(ok.sum())
        if ok.any():
            k = int(np.argmax(np.where(ok, vals, -np.inf)))
            if best is None or vals[k] > best[0]:
                best = (float(vals[k]), {ax: float(res.column(ax)[k]) for ax in bounds})
        if best is None:
            raise ValueError("bounds give no periodic vibro-impact cycle on the coarse grid: widen them or raise "
                             "resolution")
        for ax in bounds:  # the next grid spans one cell of this one around the best point
            cell = (hi[ax] - lo[ax]) / (n - 1)
            c = best[1][ax]
            lo[ax], hi[ax] = max(limits[ax][0], c - cell), min(limits[ax][1], c + cell)
    assert best is not None
    p = base.with_axes(best[1], hold)
    try:
        orbit = find_periodic_orbit(p)
    except Exception:  # shooting is a confirmation only; the design stands on the simulation
        orbit = None
    return Design(p, best[1], best[0], orbit, bool(orbit is not None and orbit.stable), rounds, feasible)
