"""Command line: ``vibrodrill run`` simulates the paper's case and writes a summary and a figure."""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

from . import __version__
from .analysis import natural_frequencies, summarize
from .params import Params, parse_assignments
from .simulate import simulate
from .sweep_cli import register as register_sweep


def cmd_run(args: argparse.Namespace) -> int:
    p = Params().replace(**parse_assignments(args.set))
    if args.no_impact:
        p = p.replace(impact=False)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"vibrodrill {__version__}: simulating {args.t_end:g} s of the paper's case "
          f"({'with' if p.impact else 'without'} impact, {args.method}, rtol {args.rtol:g}) ...", flush=True)
    t0 = time.perf_counter()
    r = simulate(p, t_end=args.t_end, method=args.method, rtol=args.rtol, atol=args.atol)
    wall = time.perf_counter() - t0
    s = summarize(r)
    nf = natural_frequencies(p)
    summary = {
        "params": asdict(p),
        "natural_frequencies_rad_s": {"undamped": nf.undamped, "damped": nf.damped},
        "partial_frequencies_rad_s": {"omega1": nf.omega1, "omega2": nf.omega2, "ratio": nf.ratio},
        "steady": asdict(s),
        "stats": r.stats,
        "settings": r.settings,
        "wall_time_s": wall,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    lines = [
        f"natural frequencies (eq 5, undamped): {nf.undamped[0]:.2f}, {nf.undamped[1]:.2f} rad/s "
        "(paper: 29.34, 15.97)",
        f"partial frequencies: omega1 = {nf.omega1:.2f}, omega2 = {nf.omega2:.2f} rad/s, "
        f"ratio {nf.ratio:.3f} (paper's rule 0.75-0.8)",
        f"steady cycle frequency (t >= {s.t_from:g} s, {s.cycles} cycles): {s.frequency:.2f} rad/s",
        f"regime: {s.regime} (Poincare section period {s.period_n}; 0 = none found)",
        f"stick fraction: {s.stick_fraction:.3f}",
        f"impacts per cycle: {s.impacts_per_cycle:.2f}",
        f"striker velocity swing: {s.striker_velocity_swing:.2f} m/s",
        f"events: {r.stats['events']}, steps: {r.stats['steps']}, wall time {wall * 1e3:.0f} ms",
        f"method: {r.settings['method']}"
        + (f" (auto: {r.settings['method_choice']})" if r.settings.get("method_choice") else ""),
    ]
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    if not args.no_plot:
        from .plotting import plot_run

        fig_path = out / "run.png"
        plot_run(r, fig_path, title=f"paper case, {'with' if p.impact else 'without'} impact")
        print(f"figure: {fig_path}")
    print(f"summary: {out / 'summary.txt'}, {out / 'summary.json'}")
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    from .paper import reproduce

    t0 = time.perf_counter()
    res = reproduce(args.out, progress=not args.quiet, quick=args.quick)
    verdicts = [row[3] for row in res["rows"]]
    print(f"{len(res['figures'])} figures and {res['report']} written in {time.perf_counter() - t0:.0f} s: "
          f"{verdicts.count('reproduced')} reproduced, {verdicts.count('not reproduced')} not reproduced, "
          f"{verdicts.count('ambiguous')} ambiguous")
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="vibrodrill", description=__doc__)
    ap.add_argument("--version", action="version", version=f"vibrodrill {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="simulate the paper's case; write summary.txt/json and run.png")
    run.add_argument("--t-end", type=float, default=60.0, help="simulated time [s] (default 60)")
    run.add_argument("--out", default="results", help="output folder (default ./results)")
    run.add_argument("--method", choices=("auto", "bdf", "adams", "dopri5", "verner"), default="auto",
                     help="integration method (default auto: the cheapest for the scene, recorded in the summary)")
    run.add_argument("--rtol", type=float, default=1e-8, help="relative tolerance (default 1e-8)")
    run.add_argument("--atol", type=float, default=1e-10, help="absolute tolerance [m, m/s] (default 1e-10)")
    run.add_argument("--no-impact", action="store_true", help="the no-impact system of eq 5")
    run.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="override a parameter, e.g. --set m2=75 --set gap=0.02")
    run.add_argument("--no-plot", action="store_true", help="skip the figure")
    run.set_defaults(func=cmd_run)
    paper = sub.add_parser("paper", help="reproduce the paper's section 4: Figs 6-27, calibration, REPRODUCTION.md")
    paper.add_argument("--out", default="paper", help="output folder (default ./paper)")
    paper.add_argument("--quick", action="store_true", help="12-s scenes and coarse sweeps (a smoke test)")
    paper.add_argument("--quiet", action="store_true", help="no progress lines")
    paper.set_defaults(func=cmd_paper)
    register_sweep(sub)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as e:
        print(f"vibrodrill: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
