"""The verdicts of the reproduction: the calibration of ``v_cr`` and the gap, one row per claim of the paper
(the paper's value, ours, a verdict and the evidence) and REPRODUCTION.md."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis.linear import natural_frequencies
from ..analysis.measures import Summary
from ..core.params import Params
from .ensemble import merge_table_line, merge_texts, merge_verdict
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


@dataclass(frozen=True)
class Launch:
    """Everything the verdicts read from one launch of the ensemble: its scenes by name, the calibration picked
    from its sweeps and its regime map (``regimes[i, j]`` at ``config.map_betas[i]``, ``config.map_ratios[j]``)."""

    launch: int
    scenes: dict[str, Scene]
    cal: Calibration
    regimes: np.ndarray


class _Rows:
    """The rows of one launch's claims table, one ``add`` per claim."""

    def __init__(self) -> None:
        self.rows: list[Row] = []

    def add(self, claim: str, paper: str, ours: str, ok: bool | str | None, why: str) -> None:
        self.rows.append((claim, paper, ours, _verdict(ok), why))


def claims(config: Config, base: Params, run: Launch) -> list[Row]:
    """One row per number or claim of the paper, from one launch's scenes, calibration and regime map, in
    the order of the paper: the linear frequencies, the motion without impact, with impact, the mass ratios,
    the design rules, the Simulink-style test and the two calibrated parameters."""
    out = _Rows()
    _linear_claims(out, base)
    _no_impact_claims(out, run)
    _impact_claims(out, base, run)
    _beta_claims(out, config, run)
    _design_rule_claims(out, config, run.regimes)
    _conclusion_claims(out, base, run)
    if any(k.startswith("simulink_") for k in run.scenes):
        _simulink_claims(out, run)
    _calibration_claims(out, base, run.cal)
    return out.rows


def no_impact_claims(base: Params, run: Launch) -> list[Row]:
    """The claims that need only the scenes without impact (``no_impact`` and the ``v_cr`` sweep, in
    ``run.cal.vcr_rows``): the first five rows of :func:`claims`, cheap enough for the suite's staleness test."""
    out = _Rows()
    _linear_claims(out, base)
    _no_impact_claims(out, run)
    return out.rows


def _linear_claims(out: _Rows, base: Params) -> None:
    """The normal and partial frequencies of eq 5 (section 4.2.1): no simulation."""
    nf = natural_frequencies(base)
    out.add("normal frequencies of eq 5 (section 4.2.1)", "29.34, 15.97 rad/s",
            f"{nf.undamped[0]:.2f}, {nf.undamped[1]:.2f} rad/s (with c2: {nf.damped[0]:.2f}, {nf.damped[1]:.2f})",
            abs(nf.undamped[0] - 29.34) < 0.05 and abs(nf.undamped[1] - 15.97) < 0.05,
            "eigenvalues of the undamped eq 5; the small offset is the rounding of k2 = 35156 N/m in the paper")
    out.add("partial frequencies omega1, omega2", "25, 18.75 rad/s", f"{nf.omega1:.2f}, {nf.omega2:.2f} rad/s",
            abs(nf.omega1 - 25) < 1e-9 and abs(nf.omega2 - 18.75) < 1e-3, "sqrt(k1/m1), sqrt(k2/m2)")


def _no_impact_claims(out: _Rows, run: Launch) -> None:
    """Section 4.2.1, Figs 6-11: the self-excited stick-slip cycle without impact."""
    s0 = run.scenes["no_impact"].summary
    nf = natural_frequencies(run.scenes["no_impact"].params)
    out.add("steady stick-slip frequency without impact", "29.29 rad/s (the upper normal frequency)",
            f"{s0.frequency:.2f} rad/s (FFT {s0.fft_frequency:.2f}), stick {100 * s0.stick_fraction:.1f} % of the "
            "cycle", abs(s0.frequency - PAPER["f_no_impact"]) < 0.15,
            "the self-excited cycle locks at the upper coupled mode, as the paper says; insensitive to v_cr (see "
            "the v_cr calibration)")
    out.add("self-excitation from zero, relative velocity grows until it reaches v (Fig 8), one attractor (Fig 9)",
            "build-up, then stick-slip limit cycle", f"settles by t = {s0.settling_time:.1f} s, "
            f"period-{s0.period_n}, {s0.regime}", s0.regime == "stick_slip" and s0.period_n == 1,
            "linear growth rate of steady sliding "
            f"{nf.sliding_growth_rate[0]:.3f} 1/s from the friction slope {nf.friction_slope:.0f} N s/m at u = v")
    backward = ", ".join(f"{v:g}" for v, s in run.cal.vcr_rows if s.reversals_per_cycle > 0) or "none"
    out.add("no backward motion of the bit without impact (Fig 10 discussion)", "only the positive friction branch",
            f"{s0.reversals_per_cycle:.2f} reversals per cycle", s0.reversals_per_cycle == 0,
            f"over the v_cr sweep, backward slides each cycle for v_cr = {backward} m/s")


def _impact_claims(out: _Rows, base: Params, run: Launch) -> None:
    """Section 4.2.2, Figs 12-18: the vibro-impact regime at the defaults, the gap sweep and the readings."""
    sc = run.scenes
    s0, s1 = sc["no_impact"].summary, sc["impact"].summary
    nf = natural_frequencies(base)
    f_gap = [s.frequency for _, s in run.cal.gap_rows if s.impacts_per_cycle > 0]
    f_all = [*f_gap, sc["impact_literal"].summary.frequency, sc["impact_c0_ratio"].summary.frequency]
    contact_ms = 1e3 * sc["impact"].contact_time
    out.add("frequency in the impact regime lower than without impact", "27.45 rad/s",
            f"{s1.frequency:.2f} rad/s at the defaults; {min(f_all):.2f}-{max(f_all):.2f} over the gap sweep and "
            "the literal and damping-ratio readings", bool(min(f_all) < s0.frequency - 1.0) if f_all else False,
            f"not reproduced under any reading tried: each blow adds friction for {contact_ms:.1f} ms only and the "
            "striker rebounds, so the cycle stays near the coupled mode; 27.45 rad/s is close to "
            f"sqrt((k1+k2)/m1) = {nf.omega_bit_partial:.2f} rad/s, the bit's frequency with the striker held still, "
            "which suggests a striker resting on the bit for most of the cycle in the paper's model")
    out.add("settling is shorter with impact (Fig 12 vs Fig 8), 'few cycles'", "few cycles",
            f"{s1.settling_time:.1f} s with impact vs {s0.settling_time:.1f} s without ({s1.regime})",
            None if s1.regime in ("irregular", "unsettled") else s1.settling_time < s0.settling_time,
            "the settling time of the Poincare section (velocity maximum per cycle) within 1 % of its final range")
    out.add("striker velocity change 'about 4 m/s' (Fig 15)", "~4 m/s",
            f"{s1.striker_velocity_swing:.2f} m/s at the defaults; up to "
            f"{max(s.striker_velocity_swing for _, s in run.cal.gap_rows):.2f} m/s over the gap sweep",
            abs(s1.striker_velocity_swing - 4.0) < 0.5, "max minus min of x2' over the steady window")
    out.add("impact at or just after the bit's velocity maximum (section 4.2.2)", "phase ~0",
            f"{s1.impact_phase:.2f} cycles after the maximum" if math.isfinite(s1.impact_phase) else "no impacts",
            math.isfinite(s1.impact_phase) and (s1.impact_phase < 0.15 or s1.impact_phase > 0.95),
            "above resonance (29 vs 18.75 rad/s) the striker moves in antiphase with the bit, so its peak, and the "
            "blow, falls while the bit accelerates")


#: The motion the paper shows for each mass ratio of Figs 19-27, how it words it, and the figures. The beta = 0.1
#: case is a period-1 vibro-impact cycle whose striker oscillates once more per cycle: the regime and its
#: descriptor beside it.
_BETA_EXPECTED: dict[float, Callable[[Summary], bool]] = {
    0.1: lambda s: s.regime == "periodic_vibro_impact" and s.striker_extra_oscillation,
    0.3: lambda s: s.regime == "periodic_vibro_impact",
    0.6: lambda s: s.regime == "slip_only",
    1.3: lambda s: s.regime == "multi_cycle",
}
_BETA_TEXT = {0.1: "weak impact, extra striker oscillation", 0.3: "stable periodic vibro-impact",
              0.6: "periodic, no sticking (slip only)", 1.3: "bifurcation, three cycles"}
_BETA_FIGS = {0.1: "19-20", 0.3: "21-22", 0.6: "23-25", 1.3: "26-27"}


def _beta_claims(out: _Rows, config: Config, run: Launch) -> None:
    """Figs 19-27: the regime at each mass ratio, under both readings of what a change of beta keeps."""
    for b in config.betas:
        sr = run.scenes[beta_scene_name(b, "frequency_ratio")].summary
        sk = run.scenes[beta_scene_name(b, "k2")].summary
        hit = [h for h, s in (("frequency_ratio", sr), ("k2", sk)) if _BETA_EXPECTED[b](s)]
        out.add(f"mass ratio beta = {b} (Figs {_BETA_FIGS[b]})", _BETA_TEXT[b],
                f"omega2/omega1 kept: {_regime_text(sr)} (period-{sr.period_n}, {sr.impacts_per_cycle:.2f} "
                f"impacts/cycle); k2 kept: {_regime_text(sk)} (period-{sk.period_n}, {sk.impacts_per_cycle:.2f})",
                True if len(hit) == 2 else (None if hit else False),
                "reproduced under: " + (", ".join(hit) if hit else "neither reading of what is held fixed"))


def _design_rule_claims(out: _Rows, config: Config, regimes: np.ndarray) -> None:
    """The design rules of section 3.2.4 and the conclusions, read off the regime map."""
    periodic = regimes == "periodic_vibro_impact"
    ratios, betas = np.array(config.map_ratios), np.array(config.map_betas)
    lo, hi = PAPER["ratio_rule"]
    band = (ratios >= lo) & (ratios <= hi)
    frac_in = float(periodic[:, band].mean()) if band.any() else math.nan
    frac_out = float(periodic[:, ~band].mean()) if (~band).any() else math.nan
    out.add("frequency-ratio rule omega2/omega1 in 0.75-0.8", "stable vibro-impact only there",
            f"periodic vibro-impact in {100 * frac_in:.0f} % of the map cells inside the band, "
            f"{100 * frac_out:.0f} % outside", bool(frac_in > frac_out + 0.2) if periodic.any() else False,
            "design_map.png: regimes over beta x omega2/omega1 at the default gap and v_cr")
    lo, hi = PAPER["beta_stable"]
    bstab = (betas >= lo) & (betas <= hi)
    fb_in = float(periodic[bstab].mean()) if bstab.any() else math.nan
    fb_out = float(periodic[~bstab].mean()) if (~bstab).any() else math.nan
    out.add("mass ratio beta in 0.25-0.5 (0.25-0.4 in the conclusions) gives stable operation",
            "stable vibro-impact there", f"periodic vibro-impact in {100 * fb_in:.0f} % of cells inside, "
            f"{100 * fb_out:.0f} % outside", bool(fb_in > fb_out + 0.2) if periodic.any() else False,
            "design_map.png")


def _conclusion_claims(out: _Rows, base: Params, run: Launch) -> None:
    """The conclusions' limit-cycle frequency."""
    nf = natural_frequencies(base)
    s0, s1 = run.scenes["no_impact"].summary, run.scenes["impact"].summary
    out.add("conclusion: limit-cycle frequency sqrt((k1+k2)/m1)", f"{nf.omega_bit_partial:.2f} rad/s",
            f"{s0.frequency:.2f} rad/s without impact, {s1.frequency:.2f} with",
            abs(s1.frequency - nf.omega_bit_partial) < 0.3 or abs(s0.frequency - nf.omega_bit_partial) < 0.3,
            "the paper's own section 4.2.1 reports 29.29 rad/s, the coupled mode, not 27.67 rad/s")


def _simulink_claims(out: _Rows, run: Launch) -> None:
    """Section 4.1: the paper's per-step zero-velocity test, run Simulink-style."""
    sc = run.scenes
    s0 = sc["no_impact"].summary
    si3, si6 = sc["simulink_impact_0.001"].summary, sc["simulink_impact_1e-06"].summary
    sn3 = sc["simulink_no_impact_0.001"].summary
    lowered = [x.frequency for x in (si3, si6) if math.isfinite(x.frequency) and x.frequency < s0.frequency - 1]

    def at(name: str, s: Summary, rtol: str) -> str:
        if sc[name].failure:  # the late blows pumped energy until the state overflowed
            return f"the run fails at rtol {rtol} ({sc[name].failure})"
        return f"{s.frequency:.2f} rad/s, swing {s.striker_velocity_swing:.3g} m/s at rtol {rtol}"

    out.add("could the paper's per-step 'velocity equals zero' test (section 4.1) produce its impact numbers?",
            "27.45 rad/s, swing ~4 m/s",
            f"Simulink-style (dopri5, guards checked at step ends): without impact {sn3.frequency:.2f} rad/s at rtol "
            f"1e-3; with impact {at('simulink_impact_0.001', si3, '1e-3')} and "
            f"{at('simulink_impact_1e-06', si6, '1e-6')}",
            None if lowered else False,
            "a contact noticed only at a step end has already penetrated deep into the 9e6 N/m contact, so each "
            "late blow injects energy: the impact regime's frequency moves and the striker swing grows without "
            "bound, an artefact of the step-end test, not physics; without impact the test is harmless")


def _calibration_claims(out: _Rows, base: Params, cal: Calibration) -> None:
    """The two parameters the paper does not give (README, "Modelling decisions", 6 and 7)."""
    out.add("calibrated v_cr", "not given", f"{cal.v_cr:g} m/s (package default {base.v_cr:g})",
            "calibrated" if cal.v_cr == base.v_cr else "default differs from calibration", cal.v_cr_why)
    out.add("calibrated gap", "not given", f"{cal.gap:g} m (package default {base.gap:g})",
            "calibrated" if cal.gap == base.gap else "default differs from calibration",
            "minimum of gap_score over the gap sweep: relative mismatch of the striker swing (4 m/s) and the "
            "impact frequency (27.45 rad/s), +0.5 unless periodic vibro-impact")


def ensemble_claims(config: Config, base: Params, runs: Sequence[Launch]) -> list[Row]:
    """The claims of every launch, merged (:func:`merge_rows`)."""
    return merge_rows([claims(config, base, r) for r in runs], [r.launch for r in runs], config.perturbation)


def merge_rows(per_launch: Sequence[Sequence[Row]], launches: Sequence[int], perturbation: float) -> list[Row]:
    """One claims table from each launch's (``per_launch[i]`` from launch ``launches[i]``): each number with its
    spread over the launches, and a verdict only when every launch gives it (else ``"sensitive"``, and why, in
    the evidence)."""
    rows: list[Row] = []
    for same in zip(*per_launch):
        verdict, why = merge_verdict([r[3] for r in same], launches, perturbation)
        evidence = merge_texts([r[4] for r in same], launches)
        rows.append((same[0][0], same[0][1], merge_texts([r[2] for r in same], launches), verdict,
                     f"{evidence}; {why}" if why else evidence))
    return rows


def table_row(row: Row) -> str:
    """A row of the claims table as REPRODUCTION.md writes it."""
    return "| " + " | ".join(row) + " |"


#: The command that writes the committed docs/paper (scripts/regenerate.py runs it; the staleness test names it).
COMMAND = "vibrodrill paper --out docs/paper"


def markdown(config: Config, base: Params, rows: list[Row], runs: Sequence[Launch], written: list[Path]) -> str:
    """REPRODUCTION.md: the claims (``rows``, from :func:`ensemble_claims`), then the readings of the printed
    equations, the Simulink-style runs and the calibration sweeps of every launch, merged, and the list of
    figures."""
    ids = [r.launch for r in runs]
    launches = ", ".join(str(k) for k in ids)
    lines = [
        "# Reproduction of the paper's section 4",
        "",
        (f"Generated by `vibrodrill paper` (the committed copy in docs/paper by `{COMMAND}`). Every number below "
         "was computed by this run; nothing is typed in."),
        (f"Package defaults: v_cr = {base.v_cr:g} m/s, gap = {base.gap:g} m, added_friction = "
         f"{base.added_friction!r}, c0 = {base.c0:g} N s/m; runs of {config.t_run:g} s, steady measures over "
         f"t = {config.t_tail:g}-{config.t_run:g} s."),
        (f"Every scene is run from {len(ids)} launches (numbers {launches}): launch 0 is the paper's, from rest; "
         f"launch k > 0 moves rest by {config.perturbation:g} along one state component (x1, x2, x1', x2' in "
         "turn). A number that the launches print differently is given as `mean [min, max]` over them; a "
         "verdict is given only when every launch gives it, else it is `sensitive` and the evidence says which "
         "launch gave what. The figures draw the first launch."),
        "",
        "| claim | paper | vibrodrill | verdict | reason / evidence |",
        "|---|---|---|---|---|",
    ]
    lines += [table_row(row) for row in rows]
    tables = [_tables(base, r) for r in runs]
    lines += [merge_table_line(same, ids) for same in zip(*tables)]
    lines += ["", "## Figures", ""] + [f"- [{p.name}]({p.name})" for p in written]
    return "\n".join(lines) + "\n"


def _tables(base: Params, run: Launch) -> list[str]:
    """The tables of one launch: the readings of the printed equations, the Simulink-style runs and the two
    calibration sweeps."""
    scenes, cal = run.scenes, run.cal
    lines = ["", "## Readings of the printed equations, side by side (impact scene)", "",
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
              f"{s.striker_velocity_swing:.2f} |" for v, s in cal.vcr_rows]
    lines += ["", f"gap (with impact, v_cr = {base.v_cr:g}):", "",
              "| gap [m] | frequency | stick fraction | impacts/cycle | striker swing | regime | score |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {g:g} | {s.frequency:.3f} | {s.stick_fraction:.3f} | {s.impacts_per_cycle:.2f} | "
              f"{s.striker_velocity_swing:.2f} | {s.regime} | {gap_score(s):.3f} |" for g, s in cal.gap_rows]
    return lines
