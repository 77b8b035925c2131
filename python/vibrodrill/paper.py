"""Reproduce the paper's section 4: every figure's counterpart, every reported number, and the calibration of
the two parameters the paper does not give (``v_cr`` and the gap).

``vibrodrill paper --out DIR`` (or :func:`reproduce`) writes ``figNN_*.png``, ``calibration_*.png``,
``design_map.png`` and ``REPRODUCTION.md`` into ``DIR``.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ._core import IntegrationError
from .analysis import Summary, failed_summary, fft_frequency, impacts, natural_frequencies, summarize
from .params import Params
from .simulate import Result, simulate

#: Numbers the paper reports (section 4 and the conclusions).
PAPER = {
    "omega_n": (29.34, 15.97),
    "omega1": 25.0,
    "omega2": 18.75,
    "f_no_impact": 29.29,
    "f_impact": 27.45,
    "striker_swing": 4.0,
    "ratio_rule": (0.75, 0.8),
    "beta_stable": (0.25, 0.5),
}

T_RUN = 60.0  #: length of each scene [s]
T_TAIL = 30.0  #: steady measures are taken over [T_TAIL, T_RUN]
BETAS = (0.1, 0.3, 0.6, 1.3)  #: the mass ratios of Figs 19-27


@dataclass(frozen=True)
class Scene:
    """One simulated scene of the reproduction and its steady measures."""

    name: str
    params: Params
    result: Result = field(repr=False)
    summary: Summary


class _Progress:
    def __init__(self, total: int, enabled: bool) -> None:
        self.total, self.done, self.enabled, self.t0 = total, 0, enabled, time.perf_counter()

    def step(self, what: str) -> None:
        self.done += 1
        if self.enabled:
            el = time.perf_counter() - self.t0
            print(f"[{self.done:3d}/{self.total}] {el:5.1f} s  {what}", file=sys.stderr, flush=True)


def _run(name: str, p: Params, t_end: float | None = None, dt: float = 1e-3, **solver: Any) -> Scene:
    t_end = T_RUN if t_end is None else t_end
    r = simulate(p, t_end=t_end, t_eval=np.arange(int(round(t_end / dt)) + 1) * dt, **solver)
    return Scene(name, p, r, summarize(r, t_from=min(T_TAIL, 0.5 * t_end)))


#: The paper's Simulink model (section 4.1): ode45 (Dormand-Prince), the bit velocity compared with zero at each
#: step, no event location; Simulink's default relative tolerance is 1e-3.
SIMULINK = {"method": "dopri5", "event_location": "step_end", "atol": 1e-6}


def beta_params(base: Params, beta: float, hold: str) -> Params:
    """Parameters at mass ratio ``beta``: ``hold="ratio"`` keeps omega2/omega1 (k2 scales with m2),
    ``hold="k2"`` keeps the spring k2 (omega2 changes)."""
    if hold not in ("ratio", "k2"):
        raise ValueError(f"hold = {hold!r} is out of range: must be 'ratio' or 'k2'")
    return base.with_ratios(beta=beta, frequency_ratio=base.frequency_ratio if hold == "ratio" else None)


def _map(fn: Callable[[Any], Any], items: Sequence[Any], progress: _Progress, label: Callable[[Any], str]) -> list:
    out: list = [None] * len(items)
    with ThreadPoolExecutor() as ex:  # the GIL is released while integrating
        futures = {ex.submit(fn, it): i for i, it in enumerate(items)}
        for fut in futures:
            i = futures[fut]
            out[i] = fut.result()
            progress.step(label(items[i]))
    return out


# ------------------------------------------------------------------------------------------------ figures


def _plt() -> Any:
    from .plotting import _plt as plt

    return plt()


def _save(fig: Any, out: Path, name: str, written: list[Path]) -> None:
    path = out / name
    fig.savefig(path, dpi=110)
    _plt().close(fig)
    written.append(path)


def _fig(title: str, size: tuple[float, float] = (8, 4)) -> tuple[Any, Any]:
    fig, ax = _plt().subplots(figsize=size, constrained_layout=True)
    ax.set_title(title, fontsize=10)
    return fig, ax


def _tail(r: Result, seconds: float = 1.0) -> np.ndarray:
    return r.t >= r.t[-1] - seconds


def _phase(ax: Any, x: np.ndarray, v: np.ndarray, t: np.ndarray, xl: str, yl: str) -> None:
    sc = ax.scatter(x, v, c=t, s=0.3, cmap="viridis", rasterized=True)
    _plt().colorbar(sc, ax=ax, label="time t [s]")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)


def figures_no_impact(s: Scene, out: Path, written: list[Path]) -> None:
    """Figs 6-11: the system without impact."""
    r = s.result
    plt = _plt()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    a1.plot(r.t, 1e3 * r.x1, lw=0.5)
    a1.set_xlabel("time t [s]")
    a1.set_ylabel("bit displacement $x_1$ [mm]")
    a1.set_title("Fig 6 (left): bit relative displacement, no impact", fontsize=10)
    w = r.t >= T_TAIL
    x = r.x1[w] - r.x1[w].mean()
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size))) * 2 / x.size
    om = 2 * np.pi * np.fft.rfftfreq(x.size, d=r.t[1] - r.t[0])
    a2.plot(om, 1e3 * spec, lw=0.8)
    f = fft_frequency(r.t[w], r.x1[w])
    a2.axvline(f, color="tab:red", ls="--", lw=0.8, label=f"peak {f:.2f} rad/s (paper 29.29)")
    a2.set_xlim(0, 120)
    a2.set_xlabel("angular frequency [rad/s]")
    a2.set_ylabel("amplitude of $x_1$ [mm]")
    a2.set_title(f"Fig 6 (right): spectrum over t = {T_TAIL:g}-{T_RUN:g} s", fontsize=10)
    a2.legend(fontsize=8)
    _save(fig, out, "fig06_displacement_spectrum.png", written)

    w1 = _tail(r)
    fig, ax = _fig("Fig 7: relative periodic motion of the bit (last second)")
    ax.plot(r.t[w1], 1e3 * r.x1[w1])
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("bit displacement $x_1$ [mm]")
    _save(fig, out, "fig07_periodic_motion.png", written)

    fig, ax = _fig("Fig 8: bit relative velocity: self-excitation and stabilisation")
    ax.plot(r.t, r.v1, lw=0.4)
    ax.axhline(-r.params.v, color="tab:red", ls="--", lw=0.8, label="$-v$ (bit at rest)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("bit relative velocity $\\dot x_1$ [m/s]")
    ax.legend(fontsize=8, loc="upper left")
    _save(fig, out, "fig08_velocity_buildup.png", written)

    fig, ax = _fig("Fig 9: phase portrait of the bit tending to the limit cycle", (6, 5))
    _phase(ax, 1e3 * r.x1, r.v1, r.t, "bit displacement $x_1$ [mm]", "bit relative velocity $\\dot x_1$ [m/s]")
    _save(fig, out, "fig09_phase_portrait.png", written)

    fig, ax = _fig("Fig 10: evolution of the friction force (eq 3)")
    ax.plot(r.t, r.friction, lw=0.4)
    ax.axhline(r.params.static_friction, color="tab:red", ls="--", lw=0.8, label="static friction $f_{st}$")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("friction force $F_r$ [N]")
    ax.legend(fontsize=8)
    _save(fig, out, "fig10_friction_evolution.png", written)

    fig, ax = _fig("Fig 11: friction force and bit velocity in the steady cycle (last second)")
    ax.plot(r.t[w1], r.friction[w1], color="tab:blue", label="friction $F_r$ [N]")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("friction force $F_r$ [N]", color="tab:blue")
    ax2 = ax.twinx()
    ax2.plot(r.t[w1], r.bit_velocity[w1], color="k", lw=0.8, label="bit velocity")
    ax2.set_ylabel("absolute bit velocity $\\dot x$ [m/s]")
    _save(fig, out, "fig11_friction_velocity.png", written)


def figures_impact(s: Scene, out: Path, written: list[Path]) -> None:
    """Figs 12-18: the vibro-impact system."""
    r = s.result
    plt = _plt()
    on = r.events.of_kind("contact_on")
    fig, ax = _fig("Fig 12: bit velocity with imposed impacts (build-up)")
    ax.plot(r.t, r.bit_velocity, lw=0.4)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("absolute bit velocity $\\dot x$ [m/s]")
    if on.size:
        ax.axvline(on[0], color="tab:orange", ls=":", lw=1, label=f"first impact t = {on[0]:.1f} s")
        ax.legend(fontsize=8, loc="upper left")
    _save(fig, out, "fig12_impact_velocity_buildup.png", written)

    w1 = _tail(r)
    fig, ax = _fig("Fig 13: bit relative velocity in the impact regime (last second)")
    ax.plot(r.t[w1], r.v1[w1])
    t_on = on[on >= r.t[w1][0]]
    ax.plot(t_on, np.interp(t_on, r.t, r.v1), "v", color="tab:orange", label="impacts")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("bit relative velocity $\\dot x_1$ [m/s]")
    ax.legend(fontsize=8)
    _save(fig, out, "fig13_impact_relative_velocity.png", written)

    fig = plt.figure(figsize=(7, 5.5), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    k = slice(None, None, 5)
    ax.plot(r.t[k], 1e3 * r.x1[k], r.v1[k], lw=0.3)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("$x_1$ [mm]")
    ax.set_zlabel("$\\dot x_1$ [m/s]")
    ax.set_title("Fig 14: 3-D phase plot of the bit in impact motion", fontsize=10)
    _save(fig, out, "fig14_phase_3d.png", written)

    fig, ax = _fig("Fig 15: development of the striker velocity")
    ax.plot(r.t, r.v2, lw=0.4)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("striker velocity $\\dot x_2$ [m/s]")
    _save(fig, out, "fig15_striker_velocity.png", written)

    fig, ax = _fig("Fig 16: phase portrait of the striker", (6, 5))
    _phase(ax, 1e3 * r.x2, r.v2, r.t, "striker displacement $x_2$ [mm]", "striker velocity $\\dot x_2$ [m/s]")
    ax.axvline(1e3 * r.params.gap, color="tab:orange", ls="--", lw=0.8)
    _save(fig, out, "fig16_striker_phase.png", written)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True, constrained_layout=True)
    a1.plot(r.t[w1], 1e3 * r.x1[w1], label="bit $x_1$")
    a1.plot(r.t[w1], 1e3 * r.x2[w1], label="striker $x_2$")
    a1.axhline(1e3 * r.params.gap, color="tab:orange", ls="--", lw=0.8, label="gap")
    a1.set_ylabel("displacement [mm]")
    a1.legend(fontsize=8, ncol=3)
    a1.set_title("Fig 17: bit and striker in the steady process (last second)", fontsize=10)
    a2.plot(r.t[w1], r.v1[w1], label="bit $\\dot x_1$")
    a2.plot(r.t[w1], r.v2[w1], label="striker $\\dot x_2$")
    a2.set_ylabel("velocity [m/s]")
    a2.set_xlabel("time t [s]")
    a2.legend(fontsize=8, ncol=2)
    _save(fig, out, "fig17_synchronised_motion.png", written)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    a1.plot(r.t, r.x_abs, lw=0.8, label="bit $x = x_1 + v t$")
    a1.plot(r.t, r.params.v * r.t, "--", lw=0.8, label="drive $v t$")
    a1.set_xlabel("time t [s]")
    a1.set_ylabel("absolute displacement [m]")
    a1.legend(fontsize=8)
    a1.set_title("Fig 18: absolute displacement of the bit", fontsize=10)
    a2.plot(r.t[w1], r.x_abs[w1], lw=1.0, label="bit")
    a2.plot(r.t[w1], r.params.v * r.t[w1], "--", lw=0.8, label="drive")
    a2.set_xlabel("time t [s]")
    a2.set_ylabel("absolute displacement [m]")
    a2.set_title("last second: the bit lags and catches up", fontsize=10)
    a2.legend(fontsize=8)
    _save(fig, out, "fig18_absolute_displacement.png", written)


def figures_beta(scenes: dict[float, Scene], out: Path, written: list[Path]) -> None:
    """Figs 19-27: the mass-ratio cases beta = 0.1, 0.3, 0.6, 1.3."""
    numbers = {0.1: (19, 20), 0.3: (21, 22), 0.6: (23, 24), 1.3: (26, 27)}
    for beta, (nb, ns) in numbers.items():
        s = scenes[beta]
        r = s.result
        w = r.t >= T_TAIL
        what = "limit cycle" if beta == 1.3 else "phase portrait"
        fig, ax = _fig(f"Fig {nb}: {what} of the bit, beta = {beta} ({s.summary.regime})", (6, 5))
        _phase(ax, 1e3 * r.x1[w], r.bit_velocity[w], r.t[w], "bit displacement $x_1$ [mm]",
               "absolute bit velocity $\\dot x$ [m/s]")
        _save(fig, out, f"fig{nb}_bit_phase_beta{beta}.png", written)
        fig, ax = _fig(f"Fig {ns}: {what} of the striker, beta = {beta}", (6, 5))
        _phase(ax, 1e3 * r.x2[w], r.v2[w], r.t[w], "striker displacement $x_2$ [mm]",
               "striker velocity $\\dot x_2$ [m/s]")
        ax.axvline(1e3 * r.params.gap, color="tab:orange", ls="--", lw=0.8)
        _save(fig, out, f"fig{ns}_striker_phase_beta{beta}.png", written)
    r = scenes[0.6].result
    fig, ax = _fig("Fig 25: bit absolute velocity, beta = 0.6")
    ax.plot(r.t, r.bit_velocity, lw=0.4)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("absolute bit velocity $\\dot x$ [m/s]")
    _save(fig, out, "fig25_bit_velocity_beta0.6.png", written)


def figure_calibration(name: str, axis: str, values: np.ndarray, rows: list[Summary], chosen: float,
                       out: Path, written: list[Path]) -> None:
    plt = _plt()
    fig, axs = plt.subplots(1, 4, figsize=(15, 3.6), constrained_layout=True)
    unit = "m/s" if axis == "v_cr" else "m"
    series = [
        ("steady frequency [rad/s]", [s.frequency for s in rows], PAPER["f_no_impact" if name == "v_cr" else "f_impact"]),
        ("stick fraction [-]", [s.stick_fraction for s in rows], None),
        ("striker velocity swing [m/s]", [s.striker_velocity_swing for s in rows], PAPER["striker_swing"]),
        ("impacts per cycle [-]", [s.impacts_per_cycle for s in rows], None),
    ]
    for ax, (lab, ys, ref) in zip(axs, series):
        ax.plot(values, ys, "o-", ms=3)
        if ref is not None:
            ax.axhline(ref, color="tab:red", ls="--", lw=0.8, label=f"paper {ref}")
            ax.legend(fontsize=8)
        ax.axvline(chosen, color="k", ls=":", lw=0.8)
        ax.set_xlabel(f"{axis} [{unit}]")
        ax.set_ylabel(lab)
    title = ("no impact: v_cr sweep (dotted: default)" if name == "v_cr"
             else "with impact: gap sweep at the default v_cr (dotted: default)")
    fig.suptitle(title, fontsize=10)
    _save(fig, out, f"calibration_{name}.png", written)


def figure_design_map(betas: np.ndarray, ratios: np.ndarray, regimes: np.ndarray, out: Path,
                      written: list[Path]) -> None:
    from .analysis import REGIMES

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 5), constrained_layout=True)
    idx = np.vectorize(REGIMES.index)(regimes)
    cmap = plt.get_cmap("tab10", len(REGIMES))
    ax.pcolormesh(_edges(ratios), _edges(betas), idx, cmap=cmap, vmin=-0.5, vmax=len(REGIMES) - 0.5)
    for i, name in enumerate(REGIMES):
        ax.plot([], [], "s", color=cmap(i), label=name.replace("_", " "))
    ax.axvspan(*PAPER["ratio_rule"], ymin=0, ymax=1, fill=False, hatch="//", ec="k", lw=0)
    ax.axhspan(*PAPER["beta_stable"], fill=False, ec="k", ls="--", lw=1)
    ax.set_xlabel("frequency ratio $\\omega_2/\\omega_1$ [-] (hatched: the paper's rule 0.75-0.8)")
    ax.set_ylabel("mass ratio $\\beta = m_2/m_1$ [-] (dashed: the paper's stable 0.25-0.5)")
    ax.set_title("regime of the steady motion (impact on, default gap and v_cr)", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    _save(fig, out, "design_map.png", written)


def _edges(c: np.ndarray) -> np.ndarray:
    c = np.asarray(c, dtype=float)
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate(([c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]))


# ------------------------------------------------------------------------------------------ the reproduction

VCR_GRID = (1.7, 1.8, 1.9, 2.0, 2.25, 2.5, 3.0, 4.0, 5.0, 6.0)  #: [m/s]
GAP_GRID = (0.002, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.025, 0.0275, 0.03, 0.032, 0.034)  #: [m]
MAP_BETAS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.3)
MAP_RATIOS = (0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0)


def calibrate_v_cr(rows: Sequence[tuple[float, Summary]]) -> tuple[float, str]:
    """The documented choice of v_cr from the no-impact v_cr sweep.

    Admissible: stick-slip established by the measured window (stick fraction > 0) with no backward
    sliding (section 4.2.1: the relative velocity "increases until it reaches the value of driving velocity"
    and the system "operates only on the positive side of the friction characteristic"). Among those, the
    steady frequency nearest the paper's 29.29 rad/s.
    """
    ok = [(v, s) for v, s in rows if s.stick_fraction > 0 and s.reversals_per_cycle == 0 and math.isfinite(s.frequency)]
    if not ok:
        return float("nan"), "no admissible v_cr on the grid"
    v, s = min(ok, key=lambda vs: abs(vs[1].frequency - PAPER["f_no_impact"]))
    why = (f"admissible (stick-slip, no backward sliding): {', '.join(f'{a:g}' for a, _ in ok)} m/s; nearest to "
           f"29.29 rad/s: v_cr = {v:g} m/s ({s.frequency:.3f} rad/s)")
    return v, why


def gap_score(s: Summary) -> float:
    """Mismatch of an impact scene with the paper's section 4.2.2: striker swing (4 m/s), frequency
    (27.45 rad/s), relative errors, plus 0.5 unless the motion is a periodic vibro-impact cycle."""
    if not math.isfinite(s.frequency) or not (s.impacts_per_cycle > 0):
        return math.inf
    score = abs(s.striker_velocity_swing - PAPER["striker_swing"]) / PAPER["striker_swing"]
    score += abs(s.frequency - PAPER["f_impact"]) / PAPER["f_impact"]
    return score + (0.0 if s.regime == "periodic_vibro_impact" else 0.5)


def _verdict(ok: bool | str | None) -> str:
    if isinstance(ok, str):
        return ok
    return {True: "reproduced", False: "not reproduced", None: "ambiguous"}[ok]


def reproduce(out: str | Path, progress: bool = True, quick: bool = False) -> dict[str, Any]:
    """Regenerate the counterparts of Figs 6-27, the calibration plots, the design map and REPRODUCTION.md.

    Parameters
    ----------
    out : str or Path
        Output folder (created).
    progress : bool
        Print one line per finished run to stderr.
    quick : bool
        A smoke run: 12-s scenes and coarse sweeps (for tests); the numbers are then not the paper's steady
        state.

    Returns
    -------
    dict
        ``{"figures": [paths], "report": path, "rows": [...], "scenes": {name: Summary}}``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    global T_RUN, T_TAIL
    saved = (T_RUN, T_TAIL)
    try:
        if quick:
            T_RUN, T_TAIL = 12.0, 6.0
        vcr_grid = (2.0, 3.0) if quick else VCR_GRID
        gap_grid = (0.01, 0.03) if quick else GAP_GRID
        map_b, map_r = ((0.3, 0.6), (0.75, 0.9)) if quick else (MAP_BETAS, MAP_RATIOS)
        return _reproduce(out, progress, vcr_grid, gap_grid, map_b, map_r)
    finally:
        T_RUN, T_TAIL = saved


def _reproduce(out: Path, progress: bool, vcr_grid: Sequence[float], gap_grid: Sequence[float],
               map_b: Sequence[float], map_r: Sequence[float]) -> dict[str, Any]:
    base = Params()
    c0_ratio = 0.1 * 2 * math.sqrt(base.k0 * base.m2)  # c0 read as a damping ratio of 0.1
    kept = [
        ("no_impact", base.replace(impact=False)),
        ("impact", base),
        ("impact_literal", base.replace(added_friction="literal")),
        ("impact_c0_ratio", base.replace(c0=c0_ratio)),
    ]
    kept += [(f"beta{b}_{h}", beta_params(base, b, h)) for h in ("ratio", "k2") for b in BETAS]
    simulink = [(f"simulink_{'impact' if imp else 'no_impact'}_{rtol:g}", base.replace(impact=imp), rtol)
                for imp in (False, True) for rtol in (1e-3, 1e-6)]
    summaries_only = [(f"vcr{v}", base.replace(impact=False, v_cr=v)) for v in vcr_grid]
    summaries_only += [(f"gap{g}", base.replace(gap=g)) for g in gap_grid]
    summaries_only += [(f"map_{b}_{r}", base.with_ratios(beta=b, frequency_ratio=r)) for b in map_b for r in map_r]
    n_fig = 6
    prog = _Progress(len(kept) + len(simulink) + len(summaries_only) + n_fig + 1, progress)

    def run_kept(item: tuple[str, Params]) -> Scene:
        return _run(*item)

    def run_summary(item: tuple[str, Params]) -> Summary:
        try:
            return _run(*item).summary  # the trajectory is dropped at once
        except IntegrationError:
            return failed_summary(T_TAIL)

    scenes = dict(zip([n for n, _ in kept], _map(run_kept, kept, prog, lambda it: it[0])))

    failures: dict[str, str] = {}  # why a Simulink-style run failed (each thread writes its own key)

    def run_simulink(item: tuple[str, Params, float]) -> Summary:
        try:
            return _run(item[0], item[1], rtol=item[2], **SIMULINK).summary
        except IntegrationError as e:
            failures[item[0]] = f"{type(e).__name__} at t = {e.t:.1f} s in {e.mode}"
            return failed_summary(T_TAIL)

    sums = dict(zip([n for n, _, _ in simulink], _map(run_simulink, simulink, prog, lambda it: it[0])))
    sums.update(zip([n for n, _ in summaries_only], _map(run_summary, summaries_only, prog, lambda it: it[0])))

    written: list[Path] = []
    figures_no_impact(scenes["no_impact"], out, written)
    prog.step("figures 6-11")
    figures_impact(scenes["impact"], out, written)
    prog.step("figures 12-18")
    hold_fig = "ratio"
    figures_beta({b: scenes[f"beta{b}_{hold_fig}"] for b in BETAS}, out, written)
    prog.step("figures 19-27")
    vcr_rows = [(v, sums[f"vcr{v}"]) for v in vcr_grid]
    gap_rows = [(g, sums[f"gap{g}"]) for g in gap_grid]
    v_best, v_why = calibrate_v_cr(vcr_rows)
    g_best = min(gap_rows, key=lambda gs: gap_score(gs[1]))[0]
    figure_calibration("v_cr", "v_cr", np.array(vcr_grid), [s for _, s in vcr_rows], base.v_cr, out, written)
    figure_calibration("gap", "gap", np.array(gap_grid), [s for _, s in gap_rows], base.gap, out, written)
    prog.step("calibration figures")
    regimes = np.array([[sums[f"map_{b}_{r}"].regime for r in map_r] for b in map_b])
    figure_design_map(np.array(map_b), np.array(map_r), regimes, out, written)
    prog.step("design map")

    rows = _rows(base, scenes, sums, vcr_rows, gap_rows, v_best, v_why, g_best, regimes, map_b, map_r, failures)
    report = out / "REPRODUCTION.md"
    report.write_text(_report(base, rows, scenes, sums, vcr_rows, gap_rows, v_best, v_why, g_best, written, out))
    prog.step("REPRODUCTION.md")
    return {
        "figures": written,
        "report": report,
        "rows": rows,
        "scenes": {**{k: s.summary for k, s in scenes.items()}, **sums},
        "calibrated": {"v_cr": v_best, "gap": g_best},
    }


def _rows(base: Params, scenes: dict[str, Scene], sums: dict[str, Summary], vcr_rows: list, gap_rows: list,
          v_best: float, v_why: str, g_best: float, regimes: np.ndarray, map_b: Sequence[float],
          map_r: Sequence[float], failures: dict[str, str] | None = None) -> list[tuple[str, str, str, str, str]]:
    nf = natural_frequencies(base)
    s0, s1 = scenes["no_impact"].summary, scenes["impact"].summary
    lit, c0r = scenes["impact_literal"].summary, scenes["impact_c0_ratio"].summary
    rows: list[tuple[str, str, str, str, str]] = []

    def add(claim: str, paper: str, ours: str, ok: bool | str | None, why: str) -> None:
        rows.append((claim, paper, ours, _verdict(ok), why))

    add("normal frequencies of eq 5 (section 4.2.1)", "29.34, 15.97 rad/s",
        f"{nf.undamped[0]:.2f}, {nf.undamped[1]:.2f} rad/s (with c2: {nf.damped[0]:.2f}, {nf.damped[1]:.2f})",
        abs(nf.undamped[0] - 29.34) < 0.05 and abs(nf.undamped[1] - 15.97) < 0.05,
        "eigenvalues of the undamped eq 5; the small offset is the rounding of k2 = 35156 N/m in the paper")
    add("partial frequencies omega1, omega2", "25, 18.75 rad/s", f"{nf.omega1:.2f}, {nf.omega2:.2f} rad/s",
        abs(nf.omega1 - 25) < 1e-9 and abs(nf.omega2 - 18.75) < 1e-3, "sqrt(k1/m1), sqrt(k2/m2)")
    add("steady stick-slip frequency without impact", "29.29 rad/s (the upper normal frequency)",
        f"{s0.frequency:.2f} rad/s (FFT {s0.fft_frequency:.2f}), stick {100 * s0.stick_fraction:.1f} % of the cycle",
        abs(s0.frequency - PAPER["f_no_impact"]) < 0.15,
        "the self-excited cycle locks at the upper coupled mode, as the paper says; insensitive to v_cr (see the "
        "v_cr calibration)")
    add("self-excitation from zero, relative velocity grows until it reaches v (Fig 8), one attractor (Fig 9)",
        "build-up, then stick-slip limit cycle", f"settles by t = {s0.settling_time:.1f} s, period-{s0.period_n}, "
        f"{s0.regime}", s0.regime == "stick_slip" and s0.period_n == 1,
        "linear growth rate of steady sliding "
        f"{nf.sliding_growth_rate[0]:.3f} 1/s from the friction slope {nf.friction_slope:.0f} N s/m at u = v")
    add("no backward motion of the bit without impact (Fig 10 discussion)", "only the positive friction branch",
        f"{s0.reversals_per_cycle:.2f} reversals per cycle", s0.reversals_per_cycle == 0,
        "over the v_cr sweep, backward slides each cycle for v_cr = "
        + (", ".join(f"{v:g}" for v, s in vcr_rows if s.reversals_per_cycle > 0) or "none") + " m/s")
    f_gap = [s.frequency for _, s in gap_rows if s.impacts_per_cycle > 0]
    imp = impacts(scenes["impact"].result, t_from=T_TAIL)
    contact_ms = 1e3 * float(np.nanmean(imp.t_off - imp.t_on)) if len(imp) else float("nan")
    f_all = f_gap + [lit.frequency, c0r.frequency]
    add("frequency in the impact regime lower than without impact", "27.45 rad/s",
        f"{s1.frequency:.2f} rad/s at the defaults; {min(f_all):.2f}-{max(f_all):.2f} over the gap sweep and the "
        "literal and damping-ratio readings", bool(min(f_all) < s0.frequency - 1.0) if f_all else False,
        f"not reproduced under any reading tried: each blow adds friction for {contact_ms:.1f} ms only and the "
        "striker rebounds, "
        "so the cycle stays near the coupled mode; 27.45 rad/s is close to sqrt((k1+k2)/m1) = "
        f"{nf.omega_bit_partial:.2f} rad/s, the bit's frequency with the striker held still, which suggests a "
        "striker resting on the bit for most of the cycle in the paper's model")
    add("settling is shorter with impact (Fig 12 vs Fig 8), 'few cycles'", "few cycles",
        f"{s1.settling_time:.1f} s with impact vs {s0.settling_time:.1f} s without ({s1.regime})",
        None if s1.regime == "irregular" else s1.settling_time < s0.settling_time,
        "the settling time of the Poincare section (velocity maximum per cycle) within 1 % of its final range")
    add("striker velocity change 'about 4 m/s' (Fig 15)", "~4 m/s",
        f"{s1.striker_velocity_swing:.2f} m/s at the defaults; up to "
        f"{max(s.striker_velocity_swing for _, s in gap_rows):.2f} m/s over the gap sweep",
        abs(s1.striker_velocity_swing - 4.0) < 0.5, "max minus min of x2' over the steady window")
    add("impact at or just after the bit's velocity maximum (section 4.2.2)", "phase ~0",
        f"{s1.impact_phase:.2f} cycles after the maximum" if math.isfinite(s1.impact_phase) else "no impacts",
        math.isfinite(s1.impact_phase) and (s1.impact_phase < 0.15 or s1.impact_phase > 0.95),
        "above resonance (29 vs 18.75 rad/s) the striker moves in antiphase with the bit, so its peak, and the "
        "blow, falls while the bit accelerates")
    expected = {0.1: {"weak_impact_extra_oscillation"}, 0.3: {"periodic_vibro_impact"},
                0.6: {"slip_only"}, 1.3: {"multi_cycle"}}
    text = {0.1: "weak impact, extra striker oscillation", 0.3: "stable periodic vibro-impact",
            0.6: "periodic, no sticking (slip only)", 1.3: "bifurcation, three cycles"}
    for b in BETAS:
        sr, sk = scenes[f"beta{b}_ratio"].summary, scenes[f"beta{b}_k2"].summary
        hit = [h for h, s in (("ratio", sr), ("k2", sk)) if s.regime in expected[b]]
        add(f"mass ratio beta = {b} (Figs {({0.1: '19-20', 0.3: '21-22', 0.6: '23-25', 1.3: '26-27'})[b]})",
            text[b], f"omega2/omega1 kept: {sr.regime} (period-{sr.period_n}, {sr.impacts_per_cycle:.2f} "
            f"impacts/cycle); k2 kept: {sk.regime} (period-{sk.period_n}, {sk.impacts_per_cycle:.2f})",
            True if len(hit) == 2 else (None if hit else False),
            "reproduced under: " + (", ".join(hit) if hit else "neither reading of what is held fixed"))
    periodic = regimes == "periodic_vibro_impact"
    band = (np.array(map_r) >= 0.75) & (np.array(map_r) <= 0.8)
    frac_in = float(periodic[:, band].mean()) if band.any() else float("nan")
    frac_out = float(periodic[:, ~band].mean()) if (~band).any() else float("nan")
    add("frequency-ratio rule omega2/omega1 in 0.75-0.8", "stable vibro-impact only there",
        f"periodic vibro-impact in {100 * frac_in:.0f} % of the map cells inside the band, "
        f"{100 * frac_out:.0f} % outside", bool(frac_in > frac_out + 0.2) if periodic.any() else False,
        "design_map.png: regimes over beta x omega2/omega1 at the default gap and v_cr")
    bstab = (np.array(map_b) >= 0.25) & (np.array(map_b) <= 0.5)
    fb_in = float(periodic[bstab].mean()) if bstab.any() else float("nan")
    fb_out = float(periodic[~bstab].mean()) if (~bstab).any() else float("nan")
    add("mass ratio beta in 0.25-0.5 (0.25-0.4 in the conclusions) gives stable operation",
        "stable vibro-impact there", f"periodic vibro-impact in {100 * fb_in:.0f} % of cells inside, "
        f"{100 * fb_out:.0f} % outside", bool(fb_in > fb_out + 0.2) if periodic.any() else False,
        "design_map.png")
    add("conclusion: limit-cycle frequency sqrt((k1+k2)/m1)", f"{nf.omega_bit_partial:.2f} rad/s",
        f"{s0.frequency:.2f} rad/s without impact, {s1.frequency:.2f} with",
        abs(s1.frequency - nf.omega_bit_partial) < 0.3 or abs(s0.frequency - nf.omega_bit_partial) < 0.3,
        "the paper's own section 4.2.1 reports 29.29 rad/s, the coupled mode, not 27.67 rad/s")
    sim = {k: v for k, v in sums.items() if k.startswith("simulink_")}
    if sim:
        si3, si6 = sums["simulink_impact_0.001"], sums["simulink_impact_1e-06"]
        sn3 = sums["simulink_no_impact_0.001"]
        lowered = [x.frequency for x in (si3, si6) if math.isfinite(x.frequency) and x.frequency < s0.frequency - 1]
        failures = failures or {}

        def at(name: str, s: Summary, rtol: str) -> str:
            if name in failures:  # the late blows pumped energy until the state overflowed
                return f"the run fails at rtol {rtol} ({failures[name]})"
            return f"{s.frequency:.2f} rad/s, swing {s.striker_velocity_swing:.3g} m/s at rtol {rtol}"

        add("could the paper's per-step 'velocity equals zero' test (section 4.1) produce its impact numbers?",
            "27.45 rad/s, swing ~4 m/s",
            f"Simulink-style (dopri5, guards checked at step ends): without impact {sn3.frequency:.2f} rad/s at rtol "
            f"1e-3; with impact {at('simulink_impact_0.001', si3, '1e-3')} and "
            f"{at('simulink_impact_1e-06', si6, '1e-6')}",
            None if lowered else False,
            "a contact noticed only at a step end has already penetrated deep into the 9e6 N/m contact, so each "
            "late blow injects energy: the impact regime's frequency moves and the striker swing grows without "
            "bound, an artefact of the step-end test, not physics; without impact the test is harmless")
    add("calibrated v_cr", "not given", f"{v_best:g} m/s (package default {base.v_cr:g})",
        "calibrated" if v_best == base.v_cr else "default differs from calibration", v_why)
    add("calibrated gap", "not given", f"{g_best:g} m (package default {base.gap:g})",
        "calibrated" if g_best == base.gap else "default differs from calibration",
        "minimum of gap_score over the gap sweep: relative mismatch of the striker swing (4 m/s) and the impact "
        "frequency (27.45 rad/s), +0.5 unless periodic vibro-impact")
    return rows


def _report(base: Params, rows: list, scenes: dict[str, Scene], sums: dict[str, Summary], vcr_rows: list,
            gap_rows: list, v_best: float, v_why: str, g_best: float, written: list[Path], out: Path) -> str:
    lines = [
        "# Reproduction of the paper's section 4",
        "",
        "Generated by `vibrodrill paper`. Every number below was computed by this run; nothing is typed in.",
        f"Package defaults: v_cr = {base.v_cr:g} m/s, gap = {base.gap:g} m, added_friction = "
        f"{base.added_friction!r}, c0 = {base.c0:g} N s/m; runs of {T_RUN:g} s from the paper's launch, "
        f"steady measures over t = {T_TAIL:g}-{T_RUN:g} s.",
        "",
        "| claim | paper | vibrodrill | verdict | reason / evidence |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {c} | {p} | {o} | {v} | {w} |" for c, p, o, v, w in rows]
    lines += ["", "## Readings of the printed equations, side by side (impact scene)", "",
              "| reading | frequency [rad/s] | stick fraction | impacts/cycle | striker swing [m/s] | regime |",
              "|---|---|---|---|---|---|"]
    for name, label in (("impact", "normal-force eq 4 (default)"), ("impact_literal", "literal +Phi in eq 2"),
                        ("impact_c0_ratio", "c0 read as damping ratio 0.1")):
        s = scenes[name].summary
        lines.append(f"| {label} | {s.frequency:.2f} | {s.stick_fraction:.3f} | {s.impacts_per_cycle:.2f} | "
                     f"{s.striker_velocity_swing:.2f} | {s.regime} |")
    lines += ["", "## The paper's Simulink-style test (dopri5, guards at step ends only)", "",
              "| scene | rtol | frequency [rad/s] | stick fraction | impacts/cycle | striker swing [m/s] | regime |",
              "|---|---|---|---|---|---|---|"]
    for name, s in sums.items():
        if name.startswith("simulink_"):
            scene, rtol = name[len("simulink_"):].rsplit("_", 1)
            lines.append(f"| {scene} | {rtol} | {s.frequency:.2f} | {s.stick_fraction:.3f} | "
                         f"{s.impacts_per_cycle:.2f} | {s.striker_velocity_swing:.3g} | {s.regime} |")
    lines += ["", "## Calibration sweeps", "", "v_cr (no impact):", "",
              "| v_cr [m/s] | frequency | stick fraction | reversals/cycle | striker swing |", "|---|---|---|---|---|"]
    lines += [f"| {v:g} | {s.frequency:.3f} | {s.stick_fraction:.3f} | {s.reversals_per_cycle:.2f} | "
              f"{s.striker_velocity_swing:.2f} |" for v, s in vcr_rows]
    lines += ["", f"gap (with impact, v_cr = {base.v_cr:g}):", "",
              "| gap [m] | frequency | stick fraction | impacts/cycle | striker swing | regime | score |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {g:g} | {s.frequency:.3f} | {s.stick_fraction:.3f} | {s.impacts_per_cycle:.2f} | "
              f"{s.striker_velocity_swing:.2f} | {s.regime} | {gap_score(s):.3f} |" for g, s in gap_rows]
    lines += ["", "## Figures", ""] + [f"- [{p.name}]({p.name})" for p in written]
    return "\n".join(lines) + "\n"
