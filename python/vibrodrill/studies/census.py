"""The orbit census of one scene: every periodic vibro-impact orbit that shooting finds from several seeds, its
stability, whether the paper's launch reaches it, and the share of a space-filling set of launches that ends on it.

A single run from rest answers "what does this launch reach", not "what exists": the drill is multistable, and a
stable orbit whose basin the launch misses is invisible to it. The census looks from several places:

1. the run from rest (the paper's launch, ``y0 = 0``): its tail read as a sweep point is read, and its last first
   touch a start for Newton shooting;
2. a small space-filling set of launches over the state space (:func:`launch_states`: a Halton set in the box of
   :func:`state_bounds`), each read the same way (:mod:`vibrodrill.studies.basins`);
3. given seeds: the orbits of neighbouring scenes when the census is called from a map (:func:`census_map`).

Every start is shot on the contact section of :mod:`vibrodrill.studies.orbits` (``find_periodic_orbit``: Newton on
``P^n(z) = z`` with the Jacobian from the variational equations and saltation matrices), so each orbit comes with its
Floquet multipliers. Orbits are told apart by their points on the section and their event counts per period; a
launch ends on an orbit when its settled section points lie on the orbit's (``basins.MATCH_RTOL``).

>>> import vibrodrill as vd
>>> c = vd.orbit_census(vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.25, frequency_ratio=0.78))  # doctest: +SKIP
>>> [(o.n_impacts, o.stable, o.reached_from_rest, o.basin_share) for o in c.orbits]                 # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import functools
import math
import threading
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._core import IntegrationError
from .._support.checks import check_range, count_at_least, finite_reals, positive_real, require, to_state
from .._support.frozen import ReadOnlyArrays
from .._support.parallel import ProgressArg, check_workers, parallel_map
from ..core.params import Params
from ..core.simulation import simulate
from .basins import (
    MATCH_RTOL,
    SECTIONLESS,
    STATE_COMPONENTS,
    Attractor,
    _CellOutcome,
    _CellTask,
    _evaluate_cell,
    _same,
    group_outcomes,
)
from .orbits import PeriodicOrbit, event_counts, find_periodic_orbit, first_touches, poincare_map
from .sweep import TAIL_SAMPLE_INTERVAL

#: Two converged orbits are one when every section point of one lies within this fraction of the scale ``v``
#: (velocities) or ``v / omega1`` (displacements) of a point of the other: Newton stops at ``|P(z) - z| < 1e-10``
#: (SI), so one orbit found from two seeds agrees far closer, while two orbits of one scene lie much farther apart.
ORBIT_RTOL = 1e-6
#: How the census's orbit is read in the atlas: stable, and one first touch of the bit per period (a periodic
#: vibro-impact cycle, whatever else the cycle does: sticks, slips, the striker's extra oscillations).
STABLE_PERIOD = 1


@dataclass(frozen=True)
class CensusOptions:
    """How a census looks for orbits (every field checked by :func:`orbit_census` before any work).

    Attributes
    ----------
    t_rest : float
        The run from rest [s], read over its second half (the atlas's and the sweep's default cell, 60 s).
    t_launch : float
        Each launch's run [s], read over its second half.
    bounds : dict of str to (float, float), optional
        The launch box per state component (``STATE_COMPONENTS``) [m, m/s]; default :func:`state_bounds`.
    seed : int
        Shift of the Halton set (0: the plain set; another value: a Cranley-Patterson rotation drawn from it).
    tol : float
        Newton's convergence on ``|P^n(z) - z|`` (infinity norm, SI).
    max_iter : int
        Newton iterations per start (a start that has not converged by then is dropped: a converging start
        takes 3-8).
    settle_periods : int
        A stable seed orbit (from a neighbouring scene) is also followed for this many of its periods at this
        scene's parameters before shooting: a stable orbit that moved attracts it, where Newton from the seed
        alone can jump to another branch.
    lyapunov : bool
        Read the launches with the largest Lyapunov exponent (``"chaotic"`` / ``"quasi_periodic"`` instead of
        ``"irregular"``; about twice the cost of the launches).
    rest : tuple of 4 float
        The state "from rest" starts from ``(x1, x2, x1', x2')`` [m, m, m/s, m/s]: the paper's launch, zeros (a
        perturbed one checks that an answer does not hang on the launch's last digits).
    """

    t_rest: float = 60.0
    t_launch: float = 30.0
    bounds: Mapping[str, tuple[float, float]] | None = None
    seed: int = 0
    tol: float = 1e-10
    max_iter: int = 12
    settle_periods: int = 20
    lyapunov: bool = False
    rest: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)

    def checked(self) -> CensusOptions:
        """A copy with every field converted strictly (a ``ValueError`` naming the first bad one)."""
        bounds = None
        if self.bounds is not None:
            if not isinstance(self.bounds, Mapping):
                raise ValueError(f"options.bounds = {self.bounds!r} is out of range: must be a dict state "
                                 f"component -> (low, high), the components among {list(STATE_COMPONENTS)}")
            bounds = {}
            for k, rng in self.bounds.items():
                if k not in STATE_COMPONENTS:
                    raise ValueError(f"options.bounds key {k!r} is out of range: must be one of "
                                     f"{list(STATE_COMPONENTS)}")
                bounds[k] = check_range(f"options.bounds[{k!r}]", rng)
        if not isinstance(self.lyapunov, bool):
            raise ValueError(f"options.lyapunov = {self.lyapunov!r} is out of range: must be True or False")
        return CensusOptions(
            t_rest=positive_real("options.t_rest", self.t_rest),
            t_launch=positive_real("options.t_launch", self.t_launch),
            bounds=bounds,
            seed=count_at_least("options.seed", self.seed, 0),
            tol=positive_real("options.tol", self.tol),
            max_iter=count_at_least("options.max_iter", self.max_iter, 1),
            settle_periods=count_at_least("options.settle_periods", self.settle_periods, 0),
            lyapunov=self.lyapunov,
            rest=_rest_state(self.rest),
        )


def _rest_state(rest: Any) -> tuple[float, ...]:
    return tuple(float(v) for v in to_state("options.rest", rest, finite=True))


@dataclass(frozen=True, eq=False)
class CensusOrbit(ReadOnlyArrays):
    """One periodic vibro-impact orbit of a census (read-only arrays).

    Attributes
    ----------
    orbit : PeriodicOrbit
        The converged orbit (``z``, ``jacobian``, ``events``, ``residual``): its section point is ``section[0]``.
    n_impacts : int
        First touches of the bit per period (the orbit's period on the contact section; 1: period-1 vibro-impact).
    period : float
        Its period [s].
    multipliers : ndarray of complex, shape (3,)
        Nontrivial Floquet multipliers, by decreasing modulus (a stick gives one of exactly 0).
    stable : bool
        All multipliers inside the unit circle.
    impacts : int
        ``contact_on`` events per period (first touches and re-contacts above the gap).
    sticks : int
        ``stick`` events per period.
    impact_velocity : ndarray, shape (n_impacts,)
        The striker's velocity at each first touch ``x2'`` [m/s] (the blows).
    section : ndarray, shape (n_impacts, 3)
        The orbit's points on the contact section ``(x1, x1', x2')`` [m, m/s, m/s], in the order the orbit
        visits them.
    reached_from_rest : bool
        The run from rest ends on it.
    basin_share : float
        The share of the census's launches that end on it [-] (NaN without launches).
    found_from : str
        The start of the shooting that found it first: ``"rest"``, ``"launch"`` or ``"seed"``.
    """

    orbit: PeriodicOrbit
    n_impacts: int
    period: float
    multipliers: np.ndarray
    stable: bool
    impacts: int
    sticks: int
    impact_velocity: np.ndarray
    section: np.ndarray
    reached_from_rest: bool
    basin_share: float
    found_from: str

    @property
    def state(self) -> np.ndarray:
        """The full state ``(x1, x2, x1', x2')`` at ``section[0]`` [m, m, m/s, m/s]."""
        return self.orbit.state

    @property
    def vibro_impact(self) -> bool:
        """Stable with ``STABLE_PERIOD`` first touch per period: what the atlas counts as stable operation."""
        return self.stable and self.n_impacts == STABLE_PERIOD

    def describe(self) -> str:
        """``"period 1, stable (|mu| 0.62), 1 impact, 1 stick, blow 2.15 m/s, not reached from rest, basin 6 %"``."""
        mu = float(np.max(np.abs(self.multipliers)))
        blows = ", ".join(f"{v:.3g}" for v in self.impact_velocity)
        share = f"{100 * self.basin_share:.0f} %" if math.isfinite(self.basin_share) else "-"
        return (f"period {self.n_impacts}, {'stable' if self.stable else 'unstable'} (|mu| {mu:.3g}), "
                f"{self.impacts} impact(s), {self.sticks} stick(s), blow {blows} m/s, "
                f"{'' if self.reached_from_rest else 'not '}reached from rest, basin {share}")


@dataclass(frozen=True, eq=False, repr=False)
class Census(ReadOnlyArrays):
    """The outcome of :func:`orbit_census` (read-only arrays).

    Attributes
    ----------
    params : Params
    orbits : tuple of CensusOrbit
        Every periodic vibro-impact orbit found, stable ones first, then by basin share.
    attractors : tuple of Attractor
        What the launches (and the run from rest) end on that is none of ``orbits``: irregular, chaotic or
        quasi-periodic motion, motion without impacts, or a periodic reading that no shooting confirmed, each read
        as a sweep point is (``analysis.classify``); ``share`` is its share of the launches.
    rest_regime : str
        The regime the run from rest settles on (the sweep's reading).
    launches : ndarray, shape (n, 4)
        The launch states ``(x1, x2, x1', x2')`` [m, m, m/s, m/s].
    launch_orbit : ndarray of int, shape (n,)
        Index into ``orbits`` of the orbit each launch ends on, -1 for none.
    launch_attractor : ndarray of int, shape (n,)
        Index into ``attractors`` of what each launch ends on otherwise, -1 for an orbit or a failed run.
    readings : tuple
        The reading of the run from rest and of each launch (what :meth:`with_seeds` matches new orbits against).
    settings : dict
        ``max_period``, the options, the launch box, the number of shooting starts and converged solves.
    cost : dict of str to float
        Wall time [s] of the runs (``"runs"``) and of the shooting (``"shooting"``), the CPU time of the thread that
        took the census in each (``"runs_cpu"``: all of the runs' when they ran in that thread, ``workers=1``;
        ``"shooting_cpu"``) [s], and the number of shooting starts (``"starts"``).
    interrupted : bool
        Ctrl-C stopped it: what was found so far is kept.
    rest_attractor : int
        Index into ``attractors`` of what the run from rest settles on, -1 when it is one of ``orbits`` (or failed).
    """

    params: Params
    orbits: tuple[CensusOrbit, ...]
    attractors: tuple[Attractor, ...]
    rest_regime: str
    launches: np.ndarray
    launch_orbit: np.ndarray
    launch_attractor: np.ndarray
    readings: tuple[Any, ...] = field(repr=False)
    settings: dict[str, Any] = field(default_factory=dict)
    cost: dict[str, float] = field(default_factory=dict)
    interrupted: bool = False
    rest_attractor: int = -1

    def __repr__(self) -> str:
        return (f"Census(orbits={len(self.orbits)}, stable={sum(o.stable for o in self.orbits)}, "
                f"attractors={len(self.attractors)}, rest_regime={self.rest_regime!r})")

    @property
    def stable_vibro_impact(self) -> bool:
        """A stable periodic vibro-impact orbit (one first touch per period) exists."""
        return any(o.vibro_impact for o in self.orbits)

    @property
    def reached_from_rest(self) -> bool:
        """The run from rest ends on a stable periodic vibro-impact orbit."""
        return any(o.vibro_impact and o.reached_from_rest for o in self.orbits)

    @property
    def n_attractors(self) -> int:
        """Distinct attractors found: the stable orbits, and what the launches or the run from rest settle on besides.

        A launch that reads irregular (``basins.SECTIONLESS``) over its short run is not taken as an attractor of its
        own: it may still be on its way (a transient of tens of seconds is common here); irregular motion counts when
        the run from rest, the longest run, reads it too."""
        settled = [a for a in self.attractors if a.regime not in SECTIONLESS or a.label == self.rest_attractor]
        return sum(o.stable for o in self.orbits) + len(settled)

    @property
    def coexisting(self) -> bool:
        """Several attractors coexist (``n_attractors >= 2``)."""
        return self.n_attractors >= 2

    def table(self) -> dict[str, np.ndarray]:
        """The orbits as columns (numpy arrays): ``n_impacts``, ``period``, ``max_multiplier``, ``stable``,
        ``impacts``, ``sticks``, ``impact_velocity`` (the first blow), ``reached_from_rest``, ``basin_share``."""
        o = self.orbits
        return {
            "n_impacts": np.array([x.n_impacts for x in o], dtype=np.int64),
            "period": np.array([x.period for x in o], dtype=float),
            "max_multiplier": np.array([float(np.max(np.abs(x.multipliers))) for x in o], dtype=float),
            "stable": np.array([x.stable for x in o], dtype=bool),
            "impacts": np.array([x.impacts for x in o], dtype=np.int64),
            "sticks": np.array([x.sticks for x in o], dtype=np.int64),
            "impact_velocity": np.array([x.impact_velocity[0] for x in o], dtype=float),
            "reached_from_rest": np.array([x.reached_from_rest for x in o], dtype=bool),
            "basin_share": np.array([x.basin_share for x in o], dtype=float),
        }


# ----------------------------------------------------------------------------------------- the launch states


def state_bounds(params: Params) -> dict[str, tuple[float, float]]:
    """The box of launch states, from the scene's physics (relative to the drive, as the state is).

    ``x1`` within ``+-v / omega1`` [m]: the bit spring's deflection when it takes up the drive's speed in a free
    swing at the bit's partial frequency (the stick-slip cycles of the paper's scenes stay inside; it is ten times
    the static deflection ``f_st / k1``); ``x2`` within ``+-gap`` [m]: from the contact to its mirror image, the
    striker's reach on its spring; ``x1'`` within ``+-v`` [m/s]: the bit from rest (``x' = 0``) to twice the drive's
    speed; ``x2'`` within ``+-2 v`` [m/s]: the striker's swing (the blows of the census's scenes are 1-3 m/s, with
    ``v`` 1.5 m/s).
    """
    p = require("params", params, Params)
    x1 = p.v / p.omega1
    return {"x1": (-x1, x1), "x2": (-p.gap, p.gap), "x1'": (-p.v, p.v), "x2'": (-2.0 * p.v, 2.0 * p.v)}


_PRIMES = (2, 3, 5, 7)


def _halton(n: int, seed: int) -> np.ndarray:
    """The first ``n`` points (from index 1) of the 4-D Halton set in bases 2, 3, 5, 7, in ``[0, 1)^4``; with
    ``seed > 0`` shifted modulo 1 by a vector drawn from ``numpy.random.default_rng(seed)``."""
    out = np.empty((n, 4))
    for d, b in enumerate(_PRIMES):
        for i in range(n):
            k, f, x = i + 1, 1.0, 0.0
            while k:
                f /= b
                x += f * (k % b)
                k //= b
            out[i, d] = x
    if seed:
        out = (out + np.random.default_rng(seed).random(4)) % 1.0
    return out


def launch_states(params: Params, launches: int, bounds: Mapping[str, tuple[float, float]] | None = None,
                  seed: int = 0) -> np.ndarray:
    """``launches`` states ``(x1, x2, x1', x2')`` spread over ``bounds`` (default :func:`state_bounds`) by a Halton
    set: space-filling and the same on every machine. A component missing from ``bounds`` takes the default."""
    box = {**state_bounds(params), **dict(bounds or {})}
    lo = np.array([box[c][0] for c in STATE_COMPONENTS])
    hi = np.array([box[c][1] for c in STATE_COMPONENTS])
    return lo + _halton(launches, seed) * (hi - lo)


# ------------------------------------------------------------------------------------- orbits from one start


@dataclass(frozen=True)
class _Start:
    """A start for shooting: a section point, the periods to try, and where it came from."""

    z: tuple[float, ...]
    periods: tuple[int, ...]
    origin: str
    #: A stable orbit of a neighbouring scene: also followed for ``settle_periods`` periods before shooting.
    state: tuple[float, ...] | None = None
    period: float = math.nan


def _scales(p: Params) -> np.ndarray:
    return np.array([p.v / p.omega1, p.v, p.v])


def _cycle(p: Params, orbit: PeriodicOrbit) -> np.ndarray:
    """The orbit's ``n_impacts`` section points in the order it visits them (one map application each)."""
    pts = [np.asarray(orbit.z, dtype=float)]
    z = pts[0]
    for _ in range(orbit.n_impacts - 1):
        z = poincare_map(p, z, 1, variational=False, guess_period=orbit.period / orbit.n_impacts)[0]
        pts.append(z)
    return np.array(pts)


def _least_period(points: np.ndarray, scale: np.ndarray) -> int:
    """The least ``q`` dividing ``len(points)`` with ``points[q] == points[0]`` (to ``ORBIT_RTOL``)."""
    n = len(points)
    for q in range(1, n):
        if n % q == 0 and np.all(np.abs(points[q] - points[0]) <= ORBIT_RTOL * scale):
            return q
    return n


def _shoot(p: Params, z: np.ndarray, n: int, opts: CensusOptions) -> tuple[PeriodicOrbit, np.ndarray] | None:
    """Newton from ``z`` for a period-``n`` orbit, reduced to its least period; None where it does not converge."""
    try:
        orb = find_periodic_orbit(p, z, n, tol=opts.tol, max_iter=opts.max_iter)
        pts = _cycle(p, orb)
        q = _least_period(pts, _scales(p))
        if q < n:
            orb = find_periodic_orbit(p, orb.z, q, tol=opts.tol, max_iter=opts.max_iter)
            pts = pts[:q]
    except (ValueError, IntegrationError):
        return None
    return orb, pts


def _same_orbit(a: CensusOrbit, orb: PeriodicOrbit, pts: np.ndarray, scale: np.ndarray) -> bool:
    """One orbit: the same period, the same event counts per period, and every section point on the other's."""
    if a.n_impacts != orb.n_impacts or event_counts(a.orbit.events) != event_counts(orb.events):
        return False
    return all(np.any(np.all(np.abs(a.section - z) <= ORBIT_RTOL * scale, axis=1)) for z in pts)


def _ends_on(reading: _CellOutcome, section: np.ndarray, scale: np.ndarray) -> bool:
    """A launch's settled reading lies on an orbit: its section points each within ``MATCH_RTOL`` of one of the
    orbit's, with as many per period."""
    if reading.error or reading.section_kind != "contact" or reading.period != len(section):
        return False
    return all(np.any(np.all(np.abs(section - z) <= MATCH_RTOL * scale, axis=1)) for z in reading.section)


def _new_orbit(orb: PeriodicOrbit, pts: np.ndarray, origin: str) -> CensusOrbit:
    kinds = orb.events
    return CensusOrbit(
        orbit=orb, n_impacts=orb.n_impacts, period=orb.period, multipliers=orb.multipliers, stable=orb.stable,
        impacts=kinds.count("contact_on"), sticks=kinds.count("stick"), impact_velocity=pts[:, 2].copy(),
        section=pts, reached_from_rest=False, basin_share=math.nan, found_from=origin,
    )


def _settled_start(p: Params, s: _Start, opts: CensusOptions) -> np.ndarray | None:
    """A stable seed orbit followed for ``settle_periods`` of its periods at ``p``: its last first touch."""
    if s.state is None or not opts.settle_periods or not math.isfinite(s.period):
        return None
    try:
        r = simulate(p, t_end=opts.settle_periods * s.period, y0=list(s.state), t_eval=[])
    except (ValueError, IntegrationError):
        return None
    on = first_touches(r, p)
    return r.events.state[on[-1]][[0, 2, 3]].copy() if on.size else None


def _search(p: Params, starts: Sequence[_Start], known: list[CensusOrbit], opts: CensusOptions,
            cancel: threading.Event | None) -> int:
    """Shoot from every start, appending each new orbit to ``known``; returns the number of shooting starts."""
    scale = _scales(p)
    shots = 0

    def add(z: np.ndarray, n: int, origin: str) -> bool:
        """Shoot from ``z`` for period ``n``; True when it converged."""
        nonlocal shots
        if cancel is not None and cancel.is_set():
            raise KeyboardInterrupt  # the map's cancel: stop between two solves
        if not z.size or not z[2] > 0:
            return False
        shots += 1
        found = _shoot(p, z, n, opts)
        if found is None:
            return False
        orb, pts = found
        if not any(_same_orbit(k, orb, pts, scale) for k in known):
            known.append(_new_orbit(orb, pts, origin))
        return True

    for s in starts:
        z = np.asarray(s.z, dtype=float)
        hits = [add(z, n, s.origin) for n in s.periods]
        # a stable neighbour's point where Newton finds nothing: let the flow bring it onto the orbit first
        if s.state is not None and not any(hits):
            zs = _settled_start(p, s, opts)
            if zs is not None:
                for n in s.periods:
                    add(zs, n, s.origin)
    return shots


# ------------------------------------------------------------------------------------------- the census


def _readings(p: Params, launches: np.ndarray, opts: CensusOptions, cancel: threading.Event | None,
              executor: Executor | None, workers: int | None, progress: ProgressArg) -> tuple[list[Any], bool]:
    """The run from rest and every launch, read as a sweep point (``basins._evaluate_cell``); index 0 is rest."""
    tasks = [_CellTask(0, p, opts.rest, opts.t_rest, 0.5 * opts.t_rest, TAIL_SAMPLE_INTERVAL, (),
                       opts.lyapunov)]
    tasks += [_CellTask(k + 1, p, tuple(float(c) for c in y), opts.t_launch, 0.5 * opts.t_launch,
                        TAIL_SAMPLE_INTERVAL, (), opts.lyapunov) for k, y in enumerate(launches)]
    fn = _evaluate_cell if cancel is None else functools.partial(_evaluate_cell, cancel=cancel)
    mapped = parallel_map(fn, tasks, executor=executor, workers=workers, progress=progress, desc="census",
                          unit="runs", failed=lambda o: bool(o.error), cancel=cancel)
    return mapped.results, mapped.interrupted


def _starts_from(p: Params, readings: Sequence[_CellOutcome | None], max_period: int) -> list[_Start]:
    """One start per distinct settled reading: a periodic one with its own period, the others (irregular motion)
    with every period up to ``max_period``; the run from rest (index 0) first, then each group's first launch."""
    starts: list[_Start] = []
    groups: list[_CellOutcome] = []
    for k, o in enumerate(readings):
        if o is None or o.error or not o.z_last.size:
            continue
        if k > 0 and any(_same(o, g, p, MATCH_RTOL) for g in groups):
            continue
        groups.append(o)
        origin = "rest" if k == 0 else "launch"
        if o.section_kind == "contact" and 1 <= o.period <= max_period:
            starts.append(_Start(tuple(o.z_last), (o.period,), origin))
        elif o.section_kind == "none":
            starts.append(_Start(tuple(o.z_last), tuple(range(1, max_period + 1)), origin))
    return starts


def _seed_starts(seeds: Sequence[Any], max_period: int) -> list[_Start]:
    """The given seeds as starts: an orbit (``CensusOrbit`` or ``PeriodicOrbit``, of any scene) with its own period
    (a stable one also settled on, see ``CensusOptions.settle_periods``); a section point with every period."""
    starts = []
    for k, s in enumerate(seeds):
        orb = s.orbit if isinstance(s, CensusOrbit) else s
        if isinstance(orb, PeriodicOrbit):
            if orb.n_impacts <= max_period:
                starts.append(_Start(tuple(float(c) for c in orb.z), (orb.n_impacts,), "seed",
                                     tuple(float(c) for c in orb.state) if orb.stable else None, orb.period))
            continue
        z = finite_reals(f"seeds[{k}]", s)
        if len(z) != 3:
            raise ValueError(f"seeds[{k}] = {s!r} is out of range: must be a CensusOrbit, a PeriodicOrbit or a "
                             "section point (x1, x1', x2') of 3 finite numbers")
        starts.append(_Start(tuple(z), tuple(range(1, max_period + 1)), "seed"))
    return starts


def _conclude(p: Params, known: list[CensusOrbit], readings: Sequence[_CellOutcome | None], launches: np.ndarray,
              settings: dict[str, Any], cost: dict[str, float], interrupted: bool) -> Census:
    """The census from its orbits and readings: which orbit each launch ends on, the shares, the other attractors."""
    scale = _scales(p)
    rest = readings[0] if readings else None
    launch_readings = list(readings[1:])
    n_ok = sum(o is not None and not o.error for o in launch_readings)
    on_orbit = np.full(len(launch_readings), -1, dtype=np.int64)
    for j, o in enumerate(launch_readings):
        for i, orb in enumerate(known):
            if o is not None and _ends_on(o, orb.section, scale):
                on_orbit[j] = i
                break
    orbits = []
    for i, orb in enumerate(known):
        share = float(np.sum(on_orbit == i)) / n_ok if n_ok else math.nan
        reached = rest is not None and _ends_on(rest, orb.section, scale)
        orbits.append(dataclasses.replace(orb, reached_from_rest=bool(reached), basin_share=share))
    order = sorted(range(len(orbits)), key=lambda i: (not orbits[i].stable, -np.nan_to_num(orbits[i].basin_share),
                                                      orbits[i].n_impacts, i))
    rank = {i: r for r, i in enumerate(order)}
    on_orbit = np.array([rank[int(i)] if i >= 0 else -1 for i in on_orbit], dtype=np.int64)
    rest_on_orbit = any(o.reached_from_rest for o in orbits)
    others, on_other = _other_attractors(p, readings, on_orbit, rest_on_orbit, launches, n_ok)
    rest_group = -1
    if rest is not None and not rest.error and not rest_on_orbit:
        rest_group = next((a.label for a in others if _same(rest, _CellOutcome(0, a.regime, a.period, a.section_kind,
                                                                               a.section, ""), p, MATCH_RTOL)), -1)
    return Census(
        params=p, orbits=tuple(orbits[i] for i in order), attractors=tuple(others),
        rest_regime="" if rest is None else rest.regime, launches=launches, launch_orbit=on_orbit,
        launch_attractor=on_other, readings=tuple(readings), settings=settings, cost=cost, interrupted=interrupted,
        rest_attractor=rest_group,
    )


def _other_attractors(p: Params, readings: Sequence[_CellOutcome | None], on_orbit: np.ndarray, rest_on_orbit: bool,
                      launches: np.ndarray, n_ok: int) -> tuple[list[Attractor], np.ndarray]:
    """The launches (and the run from rest) that end on no orbit, grouped as basins groups its cells
    (``basins.group_outcomes``); ``share`` counts the launches only."""
    off = [o if (k == 0 and not rest_on_orbit) or (k > 0 and on_orbit[k - 1] < 0) else None
           for k, o in enumerate(readings)]
    on_other = np.full(max(len(readings) - 1, 0), -1, dtype=np.int64)
    out: list[Attractor] = []
    for members, ref in group_outcomes(off, p, MATCH_RTOL):
        cells = [k for k in members if k > 0]
        for k in cells:
            on_other[k - 1] = len(out)
        y0 = launches[cells[0] - 1] if cells else np.zeros(4)
        out.append(Attractor(label=len(out), regime=ref.regime, period=ref.period, section_kind=ref.section_kind,
                             section=ref.section, share=len(cells) / n_ok if n_ok else math.nan, cells=len(cells),
                             y0=np.array(y0, dtype=float)))
    return out, on_other


def _check_seeds(seeds: Any, max_period: int) -> list[_Start]:
    if seeds is None:
        return []
    if isinstance(seeds, (str, bytes)) or not isinstance(seeds, Sequence):
        raise ValueError(f"seeds = {seeds!r} is out of range: must be a sequence of CensusOrbit, PeriodicOrbit or "
                         "section points (x1, x1', x2')")
    return _seed_starts(seeds, max_period)


def _census(p: Params, max_period: int, starts: list[_Start], launches: np.ndarray, opts: CensusOptions,
            cancel: threading.Event | None, executor: Executor | None, workers: int | None,
            progress: ProgressArg) -> Census:
    """The census with its arguments checked: the runs, then the shooting from every start."""
    t0, c0 = time.perf_counter(), time.thread_time()
    readings, interrupted = _readings(p, launches, opts, cancel, executor, workers, progress)
    t1, c1 = time.perf_counter(), time.thread_time()
    known: list[CensusOrbit] = []
    shots = 0
    if not interrupted:
        try:
            shots = _search(p, [*_starts_from(p, readings, max_period), *starts], known, opts, cancel)
        except KeyboardInterrupt:
            interrupted = True
    settings = {"max_period": max_period, "launches": len(launches), "options": opts,
                "bounds": {**state_bounds(p), **dict(opts.bounds or {})}}
    cost = {"runs": t1 - t0, "shooting": time.perf_counter() - t1, "starts": float(shots),
            "runs_cpu": c1 - c0, "shooting_cpu": time.thread_time() - c1}
    return _conclude(p, known, readings, launches, settings, cost, interrupted)


def orbit_census(
    params: Params,
    *,
    max_period: int = 4,
    seeds: Sequence[Any] | None = None,
    launches: int = 16,
    options: CensusOptions | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg = False,
) -> Census:
    """The periodic vibro-impact orbits of one scene, their stability and basins, and what else the launches reach.

    Parameters
    ----------
    params : Params
        The scene (``impact=True``).
    max_period : int
        The longest orbit looked for, in first touches of the bit per period (>= 1).
    seeds : sequence, optional
        More starts for shooting: ``CensusOrbit`` or ``PeriodicOrbit`` (of this or a neighbouring scene; shot with
        its own period), or section points ``(x1, x1', x2')`` [m, m/s, m/s] (shot with every period up to
        ``max_period``).
    launches : int
        The space-filling launches over :func:`state_bounds` (``launch_states``; >= 0). Each is run for
        ``options.t_launch`` and read over its second half.
    options : CensusOptions, optional
        Run lengths, the launch box, Newton's tolerance and iterations.
    executor, workers, progress
        Where the runs go and what is shown, as for :func:`vibrodrill.sweep` (the shooting runs in this thread).

    Returns
    -------
    Census

    Raises
    ------
    TypeError
        For ``params`` not a ``Params``.
    ValueError
        For a bad argument (named, with its value and range), or ``params.impact`` False.

    Notes
    -----
    Starts: the last first touch of the run from rest and of each distinct settled launch reading (a periodic one
    shot with its period on the section; irregular motion, which may hold unstable orbits, with every period up to
    ``max_period``), and the seeds. An orbit found with period ``n`` that repeats after ``q < n`` touches is
    reported with period ``q``. A census proves existence (a converged orbit and its multipliers), not absence: an
    orbit that no start is near, and whose basin no launch hits, stays unseen; seeding from neighbouring scenes
    (:func:`census_map`) finds the branches that reach into the scene. Ctrl-C stops it with what was found.
    """
    p = require("params", params, Params)
    if not p.impact:
        raise ValueError("params.impact = False is out of range: the census's section is the striker's first touch "
                         "of the bit (impact=True)")
    max_period = count_at_least("max_period", max_period, 1)
    n_launch = count_at_least("launches", launches, 0)
    opts = (CensusOptions() if options is None else require("options", options, CensusOptions)).checked()
    starts = _check_seeds(seeds, max_period)
    check_workers(executor, workers)
    in_process = executor is None or isinstance(executor, ThreadPoolExecutor)
    cancel = threading.Event() if in_process else None
    states = launch_states(p, n_launch, opts.bounds, opts.seed)
    c = _census(p, max_period, starts, states, opts, cancel, executor, workers, progress)
    if c.interrupted:
        import warnings

        warnings.warn(f"census interrupted: {len(c.orbits)} orbits found so far", RuntimeWarning, stacklevel=2)
    return c


def with_seeds(census: Census, seeds: Sequence[Any], cancel: threading.Event | None = None) -> Census:
    """The census with more starts shot (its runs are not repeated): the new orbits are matched against its
    launches and its run from rest."""
    c = require("census", census, Census)
    max_period = int(c.settings["max_period"])
    starts = _check_seeds(seeds, max_period)
    if not starts:
        return c
    known = list(c.orbits)
    t0, c0 = time.perf_counter(), time.thread_time()
    shots = _search(c.params, starts, known, c.settings["options"], cancel)
    cost = dict(c.cost, shooting=c.cost["shooting"] + time.perf_counter() - t0, starts=c.cost["starts"] + shots,
                shooting_cpu=c.cost["shooting_cpu"] + time.thread_time() - c0)
    if len(known) == len(c.orbits):
        return dataclasses.replace(c, cost=cost)
    return _conclude(c.params, known, list(c.readings), c.launches, c.settings, cost, c.interrupted)


# ------------------------------------------------------------------------------------ a census over a grid


@dataclass(frozen=True)
class _CellCensus:
    params: Params
    max_period: int
    launches: int
    options: CensusOptions


def _cell_census(task: _CellCensus, cancel: threading.Event | None = None) -> Census:
    states = launch_states(task.params, task.launches, task.options.bounds, task.options.seed)
    return _census(task.params, task.max_period, [], states, task.options, cancel, None, 1, False)


def _orbit_key(o: CensusOrbit) -> bytes:
    return np.round(o.section[0] / _scales(o.orbit.params), 9).tobytes() + bytes([o.n_impacts])


def _walk(line: tuple[tuple[Census, frozenset[bytes]], ...],
          cancel: threading.Event | None = None) -> tuple[tuple[Census, frozenset[bytes]], ...]:
    """One walk along a line of cells, in order: each cell shot from the orbits of the cell before it (those not
    tried there yet), after that cell has gained the orbits of the walk so far."""
    out = [line[0]]
    for c, tried in line[1:]:
        prev = out[-1][0]
        seeds = [o for o in prev.orbits if _orbit_key(o) not in tried]
        if seeds:
            c = with_seeds(c, seeds, cancel)
            tried = tried | {_orbit_key(o) for o in seeds}
        out.append((c, tried))
    return tuple(out)


@dataclass(frozen=True, eq=False, repr=False)
class CensusMap(ReadOnlyArrays):
    """The census of every cell of a two-axis grid, continued cell to cell (:func:`census_map`).

    Attributes
    ----------
    axes : tuple of (str, str)
    values : tuple of (ndarray, ndarray)
        The grid values [SI].
    cells : ndarray of object, shape (n_x, n_y)
        Each cell's :class:`Census` (None where Ctrl-C stopped the map before it).
    rounds : int
        Rounds of continuation walked (each: both ways along each axis).
    gained : tuple of int
        Orbits gained by each round of continuation.
    interrupted : bool
    cost : dict of str to float
        Wall time [s] of the first pass (every cell's own census) and of the continuation, and the sums over the
        cells of the runs' and the shooting's wall and CPU time [s] and starts (each cell runs in one thread, so its
        CPU time is its cost whatever else the machine runs).
    """

    axes: tuple[str, str]
    values: tuple[np.ndarray, np.ndarray]
    cells: np.ndarray
    rounds: int
    gained: tuple[int, ...]
    interrupted: bool
    cost: dict[str, float]

    def grid(self, name: str) -> np.ndarray:
        """A Census property over the grid (``"stable_vibro_impact"``, ``"reached_from_rest"``, ``"coexisting"``,
        ``"n_attractors"``): bool or int arrays, False / 0 where no census."""
        return np.vectorize(lambda c: getattr(c, name) if c is not None else False, otypes=[object])(
            self.cells).astype(int if name == "n_attractors" else bool)


def census_map(
    base: Params,
    grid: Mapping[str, Sequence[float] | np.ndarray],
    *,
    max_period: int = 2,
    launches: int = 8,
    options: CensusOptions | None = None,
    rounds: int = 2,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: ProgressArg = True,
) -> CensusMap:
    """The census of every cell of a grid over two axes, with the orbits continued across the grid.

    Each cell first takes its own census (its run from rest and ``launches`` launches). Then every line of the grid
    is walked both ways along each axis, each cell shot from the orbits of the cell before it, so that a branch
    found anywhere is followed into the cells it reaches (``rounds`` times, stopping early once a round finds
    nothing new). Lines run in parallel.

    Parameters
    ----------
    base : Params
        Everything but the two axes.
    grid : dict of two str to sequence of float
        Axis name -> sorted values [SI] (``Params.with_axes``; the first along the map's rows).
    max_period, launches, options
        As for :func:`orbit_census` (the defaults here are cheaper: period up to 2, 8 launches).
    rounds : int
        The most rounds of continuation (>= 0).
    executor, workers, progress
        As for :func:`vibrodrill.sweep`.
    """
    p = require("base", base, Params)
    if not isinstance(grid, Mapping) or len(grid) != 2:
        raise ValueError(f"grid = {grid!r} is out of range: must be a dict of two axis names -> values")
    names: tuple[str, str] = tuple(grid)  # type: ignore[assignment]
    x, y = (np.array(finite_reals(f"grid[{n!r}]", grid[n]), dtype=float) for n in names)
    max_period = count_at_least("max_period", max_period, 1)
    n_launch = count_at_least("launches", launches, 0)
    rounds = count_at_least("rounds", rounds, 0)
    opts = (CensusOptions() if options is None else require("options", options, CensusOptions)).checked()
    check_workers(executor, workers)
    tasks = [_CellCensus(p.with_axes({names[0]: float(a), names[1]: float(b)}), max_period, n_launch, opts)
             for a in x for b in y]
    for t in tasks:
        if not t.params.impact:
            raise ValueError("base.impact = False is out of range: the census needs impact=True")
    in_process = executor is None or isinstance(executor, ThreadPoolExecutor)
    cancel = threading.Event() if in_process else None
    t0 = time.perf_counter()
    fn = _cell_census if cancel is None else functools.partial(_cell_census, cancel=cancel)
    mapped = parallel_map(fn, tasks, executor=executor, workers=workers, progress=progress, desc="census",
                          unit="cells", cancel=cancel)
    cells = np.empty((x.size, y.size), dtype=object)
    for k, c in enumerate(mapped.results):
        cells[divmod(k, y.size)] = c
    interrupted = mapped.interrupted
    t1 = time.perf_counter()
    gained: list[int] = []
    tried = np.empty(cells.shape, dtype=object)
    tried.fill(frozenset())
    for _ in range(rounds if not interrupted else 0):
        before = sum(len(c.orbits) for c in cells.ravel())
        for axis, reverse in ((0, False), (0, True), (1, False), (1, True)):
            lines = _lines(cells.shape, axis, reverse)
            items = [tuple((cells[ij], tried[ij]) for ij in line) for line in lines]
            wfn = _walk if cancel is None else functools.partial(_walk, cancel=cancel)
            walked = parallel_map(wfn, items, executor=executor, workers=workers, progress=progress,
                                  desc=f"continuation {names[axis]} {'down' if reverse else 'up'}", unit="lines",
                                  cancel=cancel)
            for line, res in zip(lines, walked.results):
                for ij, got in zip(line, res or ()):
                    cells[ij], tried[ij] = got
            if walked.interrupted:
                interrupted = True
                break
        gained.append(sum(len(c.orbits) for c in cells.ravel()) - before)
        if interrupted or gained[-1] == 0:
            break
    done = [c for c in cells.ravel() if c is not None]
    cost = {"first_pass": t1 - t0, "continuation": time.perf_counter() - t1,
            **{k: float(sum(c.cost[k] for c in done)) for k in ("runs", "shooting", "starts", "runs_cpu",
                                                                 "shooting_cpu")}}
    return CensusMap(names, (x, y), cells, len(gained), tuple(gained), interrupted, cost)


def _lines(shape: tuple[int, int], axis: int, reverse: bool) -> list[list[tuple[int, int]]]:
    """The grid's lines along ``axis`` (0: along the first axis, one line per value of the second), in walk order."""
    nx, ny = shape
    if axis == 0:
        lines = [[(i, j) for i in range(nx)] for j in range(ny)]
    else:
        lines = [[(i, j) for j in range(ny)] for i in range(nx)]
    return [line[::-1] for line in lines] if reverse else lines


__all__ = ["ORBIT_RTOL", "STABLE_PERIOD", "Census", "CensusMap", "CensusOptions", "CensusOrbit", "census_map",
           "launch_states", "orbit_census", "state_bounds", "with_seeds"]
