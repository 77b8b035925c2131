"""The scenes of the reproduction: what is simulated, for how long, and the paper's numbers they are held against.

Everything a run of :func:`vibrodrill.paper.reproduce` varies lives in one frozen :class:`Config`, passed down to
every function (the full run or ``Config.quick()``); nothing is rewritten at run time.

Every scene is run from a small ensemble of launches (:func:`launch_state`): the paper's launch from rest and
``launches - 1`` launches perturbed by ``perturbation`` (1e-12) in one state component each. The impact scenes
are chaotic near the paper's box, so one trajectory's numbers move with every change of rounding; the report
gives each reading over the ensemble with its spread, and a verdict only when every launch gives it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._core import IntegrationError
from .._support.checks import count_at_least, positive_real
from ..analysis.grid import PAPER_BETA_STABLE, PAPER_RATIO_RULE
from ..analysis.measures import Summary, failed_summary, impacts, summarize
from ..core.params import Hold, Params
from ..core.simulation import Result, simulate

#: Numbers the paper reports (section 4 and the conclusions).
PAPER: dict[str, Any] = {
    "omega_n": (29.34, 15.97),
    "omega1": 25.0,
    "omega2": 18.75,
    "f_no_impact": 29.29,
    "f_impact": 27.45,
    "striker_swing": 4.0,
    "ratio_rule": PAPER_RATIO_RULE,
    "beta_stable": PAPER_BETA_STABLE,
}
#: The paper's design rules as ranges of the regime map's axes (section 3.2.4 and the conclusions).
PAPER_BANDS: dict[str, tuple[float, float]] = {
    "frequency_ratio": PAPER["ratio_rule"],
    "beta": PAPER["beta_stable"],
}

#: The paper's Simulink model (section 4.1): ode45 (Dormand-Prince), the bit velocity compared with zero at each
#: step, no event location; Simulink's default relative tolerance is 1e-3.
SIMULINK: dict[str, Any] = {"method": "dopri5", "event_location": "step_end", "atol": 1e-6}
#: Both readings of what a change of beta keeps (README, "Modelling decisions"), each run for Figs 19-27.
BETA_HOLDS: tuple[Hold, ...] = ("frequency_ratio", "k2")
#: Relative tolerances of the Simulink-style runs: Simulink's default and a tight one.
SIMULINK_RTOLS = (1e-3, 1e-6)


@dataclass(frozen=True)
class Config:
    """What one reproduction simulates.

    Attributes
    ----------
    t_run : float
        Length of each scene [s].
    t_tail : float
        Steady measures are taken over ``[t_tail, t_run]`` [s].
    sample_interval : float
        Sample spacing of every scene [s].
    betas : tuple of float
        The mass ratios of Figs 19-27.
    vcr_grid : tuple of float
        The ``v_cr`` calibration sweep [m/s] (no impact).
    gap_grid : tuple of float
        The gap calibration sweep [m] (with impact, default ``v_cr``).
    map_betas, map_ratios : tuple of float
        The regime map's mass ratios and frequency ratios ``omega2/omega1`` [-].
    launches : int
        Launches of every scene: the paper's (from rest) and ``launches - 1`` perturbed ones (>= 1).
    perturbation : float
        Size of each launch's perturbation of the rest state [m or m/s].
    first_launch : int
        Index of the ensemble's first launch (0: the paper's; 1: start at the first perturbed one, to check that
        the verdicts do not depend on which launches are drawn).
    """

    t_run: float = 60.0
    t_tail: float = 30.0
    sample_interval: float = 1e-3
    betas: tuple[float, ...] = (0.1, 0.3, 0.6, 1.3)
    vcr_grid: tuple[float, ...] = (1.7, 1.8, 1.9, 2.0, 2.25, 2.5, 3.0, 4.0, 5.0, 6.0)
    gap_grid: tuple[float, ...] = (0.002, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.025, 0.0275, 0.03, 0.032, 0.034)
    map_betas: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.3)
    map_ratios: tuple[float, ...] = (0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0)
    launches: int = 3
    perturbation: float = 1e-12
    first_launch: int = 0

    def __post_init__(self) -> None:
        count_at_least("launches", self.launches, 1)
        count_at_least("first_launch", self.first_launch, 0)
        positive_real("perturbation", self.perturbation)

    @property
    def launch_ids(self) -> range:
        """The launches run: ``first_launch``, ..., ``first_launch + launches - 1`` (see :func:`launch_state`)."""
        return range(self.first_launch, self.first_launch + self.launches)

    @classmethod
    def quick(cls) -> Config:
        """A smoke run: 12-s scenes, two-point sweeps and two launches (the numbers are then not the paper's
        steady state)."""
        return cls(t_run=12.0, t_tail=6.0, vcr_grid=(2.0, 3.0), gap_grid=(0.01, 0.03), map_betas=(0.3, 0.6),
                   map_ratios=(0.75, 0.9), launches=2)


def launch_state(launch: int, perturbation: float) -> np.ndarray:
    """The initial state ``(x1, x2, x1', x2')`` of launch number ``launch``: rest for 0 (the paper's), else rest
    moved by ``perturbation`` along component ``(launch - 1) % 4``, in the positive direction for launches
    1-4, the negative for 5-8, and so on [m, m, m/s, m/s]."""
    y0 = np.zeros(4)
    if launch > 0:
        k = launch - 1
        y0[k % 4] = perturbation * (1.0 if (k // 4) % 2 == 0 else -1.0)
    return y0


@dataclass(frozen=True)
class SceneSpec:
    """One run to make: its name, parameters, solver options, whether its trajectory is kept for figures, and its
    launch (:func:`launch_state`)."""

    name: str
    params: Params
    keep: bool = False
    solver: tuple[tuple[str, Any], ...] = ()
    launch: int = 0


@dataclass(frozen=True)
class Scene:
    """One simulated scene of the reproduction and its steady measures.

    ``result`` is kept only for the scenes that figures draw; ``failure`` says why a run that is only
    summarised raised (its summary is then ``failed_summary``); ``contact_time`` is the mean duration of the
    contacts that start in the steady window [s] (NaN without impacts).
    """

    name: str
    params: Params
    result: Result | None = field(repr=False)
    summary: Summary
    failure: str = ""
    contact_time: float = math.nan
    launch: int = 0


def beta_scene_name(beta: float, hold: str) -> str:
    """The name of the scene at mass ratio ``beta`` with ``hold`` kept (``Params.with_ratios``)."""
    return f"beta{beta}_{hold}"


def map_scene_name(beta: float, ratio: float) -> str:
    """The name of the regime-map scene at mass ratio ``beta`` and frequency ratio ``ratio``."""
    return f"map_{beta}_{ratio}"


def scene_specs(config: Config, base: Params) -> list[SceneSpec]:
    """Every run of the reproduction: the kept scenes of Figs 6-27 and the readings of the printed equations,
    the Simulink-style runs, the calibration sweeps and the regime map."""
    c0_ratio = 0.1 * 2 * math.sqrt(base.k0 * base.m2)  # c0 read as a damping ratio of 0.1
    kept = [
        ("no_impact", base.replace(impact=False)),
        ("impact", base),
        ("impact_literal", base.replace(added_friction="literal")),
        ("impact_c0_ratio", base.replace(c0=c0_ratio)),
    ]
    kept += [(beta_scene_name(b, h), base.with_ratios(beta=b, hold=h)) for h in BETA_HOLDS for b in config.betas]
    specs = [SceneSpec(name, p, keep=True) for name, p in kept]
    specs += [
        SceneSpec(f"simulink_{'impact' if imp else 'no_impact'}_{rtol:g}", base.replace(impact=imp),
                  solver=tuple({**SIMULINK, "rtol": rtol}.items()))
        for imp in (False, True)
        for rtol in SIMULINK_RTOLS
    ]
    specs += [SceneSpec(f"vcr{v}", base.replace(impact=False, v_cr=v)) for v in config.vcr_grid]
    specs += [SceneSpec(f"gap{g}", base.replace(gap=g)) for g in config.gap_grid]
    specs += [SceneSpec(map_scene_name(b, r), base.with_ratios(beta=b, frequency_ratio=r))
              for b in config.map_betas for r in config.map_ratios]
    # the figures draw the first launch; the others are summarised (and a failure of theirs is recorded)
    first = config.first_launch
    return [dataclasses.replace(spec, launch=k, keep=spec.keep and k == first)
            for k in config.launch_ids for spec in specs]


def run_scene(spec: SceneSpec, config: Config) -> Scene:
    """Simulate one scene over ``config.t_run`` from its launch and summarise its tail.

    A kept scene that raises an ``IntegrationError`` stops the reproduction (its figures cannot be drawn); a
    summarised one records the failure.
    """
    t_end, dt = config.t_run, config.sample_interval
    try:
        r = simulate(spec.params, t_end=t_end, t_eval=np.arange(round(t_end / dt) + 1) * dt,
                     y0=launch_state(spec.launch, config.perturbation), **dict(spec.solver))
    except KeyboardInterrupt:
        raise  # Ctrl-C stops the reproduction; it is not a failed scene
    except IntegrationError as e:
        if spec.keep:
            raise
        return Scene(spec.name, spec.params, None, failed_summary(config.t_tail),
                     f"{type(e).__name__} at t = {e.t:.1f} s in {e.mode}", launch=spec.launch)
    t_from = min(config.t_tail, 0.5 * t_end)
    s = summarize(r, t_from=t_from)
    imp = impacts(r, t_from=t_from)
    durations = (imp.t_off - imp.t_on)[np.isfinite(imp.t_off)]  # a contact still on at the end has no t_off
    contact = float(durations.mean()) if durations.size else math.nan
    return Scene(spec.name, spec.params, r if spec.keep else None, s, contact_time=contact, launch=spec.launch)
