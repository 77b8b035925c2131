"""``vibrodrill run``: simulate the paper's case; write summary.txt, summary.json and run.png."""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from .. import __version__
from ..analysis import natural_frequencies, summarize
from ..simulation import simulate
from ._assign import base_params


def run(args: argparse.Namespace) -> int:
    """Simulate, summarise, and write the summary and (unless ``--no-plot``) the figure."""
    p = base_params(args.set)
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
        (f"natural frequencies (eq 5, undamped): {nf.undamped[0]:.2f}, {nf.undamped[1]:.2f} rad/s "
         "(paper: 29.34, 15.97)"),
        (f"partial frequencies: omega1 = {nf.omega1:.2f}, omega2 = {nf.omega2:.2f} rad/s, "
         f"ratio {nf.ratio:.3f} (paper's rule 0.75-0.8)"),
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
        from ..plotting import plot_run

        fig_path = out / "run.png"
        plot_run(r, fig_path, title=f"paper case, {'with' if p.impact else 'without'} impact")
        print(f"figure: {fig_path}")
    print(f"summary: {out / 'summary.txt'}, {out / 'summary.json'}")
    return 0


def register(subparsers: Any) -> None:
    """Add ``run`` to ``vibrodrill``'s sub-commands."""
    run_ = subparsers.add_parser("run", help="simulate the paper's case; write summary.txt/json and run.png")
    run_.add_argument("--t-end", type=float, default=60.0, help="simulated time [s] (default 60)")
    run_.add_argument("--out", default="results", help="output folder (default ./results)")
    run_.add_argument("--method", choices=("auto", "bdf", "adams", "dopri5", "verner"), default="auto",
                      help="integration method (default auto: the cheapest for the scene, recorded in the summary)")
    run_.add_argument("--rtol", type=float, default=1e-8, help="relative tolerance (default 1e-8)")
    run_.add_argument("--atol", type=float, default=1e-10, help="absolute tolerance [m, m/s] (default 1e-10)")
    run_.add_argument("--no-impact", action="store_true", help="the no-impact system of eq 5")
    run_.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                      help="override a parameter, e.g. --set m2=75 --set gap=0.02")
    run_.add_argument("--no-plot", action="store_true", help="skip the figure")
    run_.set_defaults(func=run)
