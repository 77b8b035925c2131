"""The figures of the reproduction: counterparts of Figs 6-27, the calibration sweeps and the regime map."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.measures import Summary
from ..analysis.signal import fft_frequency
from ..core.simulation import Result
from ..plotting import pyplot, regime_map, save_figure
from .scenes import PAPER, PAPER_BANDS, Config, Scene


def _save(fig: Any, out: Path, name: str, written: list[Path]) -> None:
    written.append(save_figure(fig, out / name, dpi=110))


def _fig(title: str, size: tuple[float, float] = (8, 4)) -> tuple[Any, Any]:
    fig, ax = pyplot().subplots(figsize=size, constrained_layout=True)
    ax.set_title(title, fontsize=10)
    return fig, ax


def _tail(r: Result, seconds: float = 1.0) -> np.ndarray:
    return r.t >= r.t[-1] - seconds


def _phase(ax: Any, x: np.ndarray, v: np.ndarray, t: np.ndarray, xl: str, yl: str) -> None:
    sc = ax.scatter(x, v, c=t, s=0.3, cmap="viridis", rasterized=True)
    pyplot().colorbar(sc, ax=ax, label="time t [s]")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)


def figures_no_impact(s: Scene, config: Config, out: Path, written: list[Path]) -> None:
    """Figs 6-11: the system without impact."""
    r = _kept(s)
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    a1.plot(r.t, 1e3 * r.x1, lw=0.5)
    a1.set_xlabel("time t [s]")
    a1.set_ylabel("bit displacement $x_1$ [mm]")
    a1.set_title("Fig 6 (left): bit relative displacement, no impact", fontsize=10)
    w = r.t >= config.t_tail
    x = r.x1[w] - r.x1[w].mean()
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size))) * 2 / x.size
    om = 2 * np.pi * np.fft.rfftfreq(x.size, d=r.t[1] - r.t[0])
    a2.plot(om, 1e3 * spec, lw=0.8)
    f = fft_frequency(r.t[w], r.x1[w])
    a2.axvline(f, color="tab:red", ls="--", lw=0.8, label=f"peak {f:.2f} rad/s (paper 29.29)")
    a2.set_xlim(0, 120)
    a2.set_xlabel("angular frequency [rad/s]")
    a2.set_ylabel("amplitude of $x_1$ [mm]")
    a2.set_title(f"Fig 6 (right): spectrum over t = {config.t_tail:g}-{config.t_run:g} s", fontsize=10)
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
    r = _kept(s)
    plt = pyplot()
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


def figures_beta(scenes: dict[float, Scene], config: Config, out: Path, written: list[Path]) -> None:
    """Figs 19-27: the mass-ratio cases beta = 0.1, 0.3, 0.6, 1.3."""
    numbers = {0.1: (19, 20), 0.3: (21, 22), 0.6: (23, 24), 1.3: (26, 27)}
    for beta, (nb, ns) in numbers.items():
        s = scenes[beta]
        r = _kept(s)
        w = r.t >= config.t_tail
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
    r = _kept(scenes[0.6])
    fig, ax = _fig("Fig 25: bit absolute velocity, beta = 0.6")
    ax.plot(r.t, r.bit_velocity, lw=0.4)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("absolute bit velocity $\\dot x$ [m/s]")
    _save(fig, out, "fig25_bit_velocity_beta0.6.png", written)


def figure_calibration(name: str, axis: str, values: np.ndarray, rows: list[Summary], chosen: float,
                       out: Path, written: list[Path]) -> None:
    """One calibration sweep (``name`` "v_cr" or "gap"): frequency, stick, striker swing and impacts against it."""
    plt = pyplot()
    fig, axs = plt.subplots(1, 4, figsize=(15, 3.6), constrained_layout=True)
    unit = "m/s" if axis == "v_cr" else "m"
    target = PAPER["f_no_impact" if name == "v_cr" else "f_impact"]
    series = [
        ("steady frequency [rad/s]", [s.frequency for s in rows], target),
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


def figure_design_map(betas: Sequence[float], ratios: Sequence[float], regimes: np.ndarray, out: Path,
                      written: list[Path]) -> None:
    """The regime map over frequency ratio x mass ratio (``regimes[i, j]`` at ``betas[i]``, ``ratios[j]``), with
    the paper's design rules marked."""
    x = [r for _ in betas for r in ratios]
    y = [b for b in betas for _ in ratios]
    ax = regime_map(x, y, np.asarray(regimes).ravel(), "frequency_ratio", "beta", bands=PAPER_BANDS)
    ax.figure.suptitle("regime of the steady motion (impact on, default gap and v_cr)", fontsize=10)
    _save(ax.figure, out, "design_map.png", written)


def _kept(s: Scene) -> Result:
    if s.result is None:
        raise ValueError(f"scene {s.name!r} is out of range: a figure needs a scene run with keep=True")
    return s.result
