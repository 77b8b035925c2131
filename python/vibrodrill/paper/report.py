"""The verdicts of the reproduction: the calibration of ``v_cr`` and the gap, one row per claim of the paper
(the paper's value, ours, a verdict and the evidence) and REPRODUCTION.md."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis.linear import natural_frequencies
from ..analysis.measures import Summary, impacts
from ..core.params import Params
from .scenes import PAPER, Config, Scene, beta_scene_name

# One row of the report: claim, the paper's value, ours, verdict, reason / evidence (a plain comment: autodoc
# would document the alias as a class).
Row = tuple[str, str, str, str, str]


@dataclass(frozen=True)
class Calibration:
    """The calibration sweeps and the values they pick (README, "Modelling decisions", 6 and 7)."""

    vcr_rows: list[tuple[float, Summary]]
    gap_rows: list[tuple[float, Summary]]
    v_cr: float
    v_cr_why: str
    gap: float


def calibrate(config: Config, scenes: dict[str, Scene]) -> Calibration:
    """Pick ``v_cr`` (:func:`calibrate_v_cr`) and the gap (the least :func:`gap_score`) from the sweeps."""
    vcr_rows = [(v, scenes[f"vcr{v}"].summary) for v in config.vcr_grid]
    gap_rows = [(g, scenes[f"gap{g}"].summary) for g in config.gap_grid]
    v_best, v_why = calibrate_v_cr(vcr_rows)
    g_best = min(gap_rows, key=lambda gs: gap_score(gs[1]))[0]
    return Calibration(vcr_rows, gap_rows, v_best, v_why, g_best)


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


def _regime_text(s: Summary) -> str:
    """The regime with its descriptor (the striker's extra oscillation) beside it."""
    return s.regime + (" with an extra striker oscillation" if s.striker_extra_oscillation else "")


def _verdict(ok: bool | str | None) -> str:
    """True, False, None as "reproduced", "not reproduced", "ambiguous"; a string as it is."""
    if isinstance(ok, str):
        return ok
    return {True: "reproduced", False: "not reproduced", None: "ambiguous"}[ok]


def claims(config: Config, base: Params, scenes: dict[str, Scene], cal: Calibration, regimes: np.ndarray) -> list[Row]:
    """One row per number or claim of the paper, from every scene of the run (``scenes``, by name), the
    calibration and the regime map (``regimes[i, j]`` at ``config.map_betas[i]``, ``config.map_ratios[j]``)."""
    vcr_rows, gap_rows = cal.vcr_rows, cal.gap_rows
    map_b, map_r = config.map_betas, config.map_ratios
    nf = natural_frequencies(base)
    s0, s1 = scenes["no_impact"].summary, scenes["impact"].summary
    lit, c0r = scenes["impact_literal"].summary, scenes["impact_c0_ratio"].summary
    rows: list[Row] = []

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
    impact_run = scenes["impact"].result
    assert impact_run is not None  # a kept scene
    imp = impacts(impact_run, t_from=config.t_tail)
    contact_ms = 1e3 * float(np.nanmean(imp.t_off - imp.t_on)) if len(imp) else float("nan")
    f_all = [*f_gap, lit.frequency, c0r.frequency]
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
        None if s1.regime in ("irregular", "unsettled") else s1.settling_time < s0.settling_time,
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
    # The paper's beta = 0.1 case is a period-1 vibro-impact cycle whose striker oscillates once more per cycle:
    # the regime and its descriptor beside it.
    expected: dict[float, Callable[[Summary], bool]] = {
        0.1: lambda s: s.regime == "periodic_vibro_impact" and s.striker_extra_oscillation,
        0.3: lambda s: s.regime == "periodic_vibro_impact",
        0.6: lambda s: s.regime == "slip_only",
        1.3: lambda s: s.regime == "multi_cycle",
    }
    text = {0.1: "weak impact, extra striker oscillation", 0.3: "stable periodic vibro-impact",
            0.6: "periodic, no sticking (slip only)", 1.3: "bifurcation, three cycles"}
    for b in config.betas:
        sr = scenes[beta_scene_name(b, "frequency_ratio")].summary
        sk = scenes[beta_scene_name(b, "k2")].summary
        hit = [h for h, s in (("frequency_ratio", sr), ("k2", sk)) if expected[b](s)]
        add(f"mass ratio beta = {b} (Figs {({0.1: '19-20', 0.3: '21-22', 0.6: '23-25', 1.3: '26-27'})[b]})",
            text[b], f"omega2/omega1 kept: {_regime_text(sr)} (period-{sr.period_n}, {sr.impacts_per_cycle:.2f} "
            f"impacts/cycle); k2 kept: {_regime_text(sk)} (period-{sk.period_n}, {sk.impacts_per_cycle:.2f})",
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
    if any(k.startswith("simulink_") for k in scenes):
        si3, si6 = scenes["simulink_impact_0.001"].summary, scenes["simulink_impact_1e-06"].summary
        sn3 = scenes["simulink_no_impact_0.001"].summary
        lowered = [x.frequency for x in (si3, si6) if math.isfinite(x.frequency) and x.frequency < s0.frequency - 1]

        def at(name: str, s: Summary, rtol: str) -> str:
            if scenes[name].failure:  # the late blows pumped energy until the state overflowed
                return f"the run fails at rtol {rtol} ({scenes[name].failure})"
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
    add("calibrated v_cr", "not given", f"{cal.v_cr:g} m/s (package default {base.v_cr:g})",
        "calibrated" if cal.v_cr == base.v_cr else "default differs from calibration", cal.v_cr_why)
    add("calibrated gap", "not given", f"{cal.gap:g} m (package default {base.gap:g})",
        "calibrated" if cal.gap == base.gap else "default differs from calibration",
        "minimum of gap_score over the gap sweep: relative mismatch of the striker swing (4 m/s) and the impact "
        "frequency (27.45 rad/s), +0.5 unless periodic vibro-impact")
    return rows


def markdown(config: Config, base: Params, rows: list[Row], scenes: dict[str, Scene], cal: Calibration,
             written: list[Path]) -> str:
    """REPRODUCTION.md: the claims, the readings of the printed equations, the Simulink-style runs, the
    calibration sweeps and the list of figures."""
    vcr_rows, gap_rows = cal.vcr_rows, cal.gap_rows
    lines = [
        "# Reproduction of the paper's section 4",
        "",
        "Generated by `vibrodrill paper`. Every number below was computed by this run; nothing is typed in.",
        (f"Package defaults: v_cr = {base.v_cr:g} m/s, gap = {base.gap:g} m, added_friction = "
         f"{base.added_friction!r}, c0 = {base.c0:g} N s/m; runs of {config.t_run:g} s from the paper's launch, "
         f"steady measures over t = {config.t_tail:g}-{config.t_run:g} s."),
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
    for name, sc in scenes.items():
        if name.startswith("simulink_"):
            s = sc.summary
            what, rtol = name[len("simulink_"):].rsplit("_", 1)
            lines.append(f"| {what} | {rtol} | {s.frequency:.2f} | {s.stick_fraction:.3f} | "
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
