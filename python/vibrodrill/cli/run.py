"""``vibrodrill run``: simulate the paper's case; write summary.txt, summary.json and run.png.

A run that stops early (Ctrl-C, a solver error, a budget) still writes what it computed: the error or the
interrupt carries the ``Result`` up to where it stopped (``.result``), and the summary says it is partial.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from .._core import IntegrationError
from .._support.jsonio import write_json
from .._version import __version__
from ..analysis import Summary, natural_frequencies, summarize
from ..analysis.measures import section_trend, settled
from ..core.options import METHODS
from ..core.params import Params
from ..core.simulation import Result, simulate
from ._assign import base_params
from ._common import (
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    add_hold_option,
    created,
    finite_number,
    output_dir,
    say,
)


def _reached(r: Result) -> float:
    """The last time the run settled [s]: its last sample or event."""
    times = [float(a[-1]) for a in (r.t, r.events.t) if a.size]
    return max(times) if times else 0.0


def regime_line(s: Summary, r: Result) -> str:
    """The summary's regime line: the period of the Poincare section (the bit's velocity maxima) when it repeats,
    what was looked for when it does not, and whether the run has settled. A section that still trends over the
    measured window (``analysis.measures.section_trend``: the build-up from rest) has not: the reading may be the
    transient's, and the line names the least ``--t-end`` that could settle it (twice this run's: its whole window
    is still inside the transient)."""
    if s.period_n > 0:
        head = f"regime: {s.regime} (the Poincare section repeats with period {s.period_n})"
    else:
        head = f"regime: {s.regime} (no repeating Poincare section over t >= {s.t_from:g} s)"
    need = f"run at least --t-end {2 * float(r.t[-1]):g}"
    if s.regime == "unsettled":  # summarize's own reading: the sections have not settled
        return f"{head}; the sections have not settled over the window, so there is no reading yet: {need}"
    trend = section_trend(r, s.t_from)
    if trend.drifting:
        way = "grows" if trend.rho > 0 else "decays"
        return (f"{head}; unsettled: the section still {way} through the measured window "
                f"(by {100 * trend.spread:.0f} %), so this may be the transient's reading: {need}")
    return f"{head}; settled over the window (the section does not trend)"


def _settled(s: Summary, r: Result) -> dict[str, Any]:
    """What ``regime_line`` decided, as data: the tail section's spread and rank correlation with time, and
    whether the run settled (else the least ``t_end`` that could)."""
    trend = section_trend(r, s.t_from)
    done = settled(s, r)
    return {"settled": done, "section_spread": trend.spread, "section_rank_correlation": trend.rho,
            "t_end_at_least": None if done else 2 * float(r.t[-1])}


def _write(r: Result, p: Params, out: Path, args: argparse.Namespace, wall: float, stopped: str | None,
           figure: bool = True) -> list[str]:
    """summary.json, summary.txt and (if ``figure``, unless ``--no-plot``) run.png of ``r``; ``stopped`` says why
    a partial run ended (None for a complete one). The names written."""
    nf = natural_frequencies(p)
    try:
        s = summarize(r)
    except ValueError:  # too few samples for a steady window (a run stopped at once)
        s = None
    t_reached = _reached(r)
    summary: dict[str, Any] = {
        "params": asdict(p),
        "natural_frequencies_rad_s": {"undamped": nf.undamped, "damped": nf.damped},
        "partial_frequencies_rad_s": {"omega1": nf.omega1, "omega2": nf.omega2, "ratio": nf.ratio},
        "steady": asdict(s) if s is not None else None,
        "settled": _settled(s, r) if s is not None else None,
        "stats": r.stats,
        "settings": r.settings,
        "wall_time_s": wall,
    }
    summary.update({"complete": stopped is None, "stopped": stopped, "t_reached": t_reached, "t_end": args.t_end})
    lines = []
    if stopped is not None:
        head = "INTERRUPTED" if stopped == "interrupted" else f"STOPPED by {stopped}"
        lines.append(f"{head} at t = {t_reached:g} s of {args.t_end:g} s: the measures below are of the partial run")
    lines += [
        (f"natural frequencies (eq 5, undamped): {nf.undamped[0]:.2f}, {nf.undamped[1]:.2f} rad/s "
         "(paper: 29.34, 15.97)"),
        (f"partial frequencies: omega1 = {nf.omega1:.2f}, omega2 = {nf.omega2:.2f} rad/s, "
         f"ratio {nf.ratio:.3f} (paper's rule 0.75-0.8)"),
    ]
    if s is not None:
        lines += [
            f"steady cycle frequency (t >= {s.t_from:g} s, {s.cycles} cycles): {s.frequency:.2f} rad/s",
            regime_line(s, r),
            f"stick fraction: {s.stick_fraction:.3f}",
            f"impacts per cycle: {s.impacts_per_cycle:.2f}",
            f"striker velocity swing: {s.striker_velocity_swing:.2f} m/s",
        ]
    else:
        lines.append(f"no steady measures: {r.t.size} samples are too few")
    choice = r.settings.get("method_choice")
    lines += [
        f"events: {r.stats['events']}, steps: {r.stats['steps']}, wall time {wall * 1e3:.0f} ms",
        f"method: {r.settings['method']}" + (f" (auto: {choice})" if choice else ""),
    ]
    write_json(created(out, folder=True) / "summary.json", summary)
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    written = ["summary.txt", "summary.json"]
    if figure and not args.no_plot and r.t.size >= 2:
        from ..plotting import plot_run

        title = f"paper case, {'with' if p.impact else 'without'} impact"
        plot_run(r, out / "run.png", title=title if stopped is None else f"{title} (partial: {stopped})")
        print(f"figure: {out / 'run.png'}")
        written.append("run.png")
    print(f"summary: {out / 'summary.txt'}, {out / 'summary.json'}")
    return written


def run(args: argparse.Namespace) -> int:
    """Simulate, summarise, and write the summary and (unless ``--no-plot``) the figure; after Ctrl-C or a run
    failure, write the partial run and return 130 or 1."""
    p = base_params(args.set, args.hold)
    if args.no_impact:
        p = p.replace(impact=False)
    out = output_dir(args.out, "--out")
    budget = {} if args.max_steps is None else {"max_steps": args.max_steps}
    print(f"vibrodrill {__version__}: simulating {args.t_end:g} s of the paper's case "
          f"({'with' if p.impact else 'without'} impact, {args.method}, rtol {args.rtol:g}) ...", flush=True)
    t0 = time.perf_counter()
    try:
        r = simulate(p, t_end=args.t_end, method=args.method, rtol=args.rtol, atol=args.atol, **budget)
    except KeyboardInterrupt as e:  # vibrodrill.Interrupted carries the run so far
        partial = getattr(e, "result", None)
        if partial is None:
            if getattr(args, "debug", False):
                raise
            say("interrupted: nothing computed to write")
        else:
            # no figure: drawing a long run takes seconds (19 s for 600 s of samples), and Ctrl-C means stop now
            written = _write(partial, p, out, args, time.perf_counter() - t0, "interrupted", figure=False)
            if getattr(args, "debug", False):
                raise
            skipped = "" if args.no_plot else "; no figure"
            say(f"interrupted at t = {_reached(partial):g} s of {args.t_end:g} s: wrote the partial run to "
                f"{out} ({', '.join(written)}{skipped})")
        return EXIT_INTERRUPTED
    except IntegrationError as e:
        partial = getattr(e, "result", None)
        kept = ""
        if partial is not None:
            written = _write(partial, p, out, args, time.perf_counter() - t0, type(e).__name__)
            kept = f"; wrote the run up to t = {_reached(partial):g} s to {out} ({', '.join(written)})"
        if getattr(args, "debug", False):
            raise
        say(f"run failed: {type(e).__name__}: {e}{kept}")
        return EXIT_FAILURE
    _write(r, p, out, args, time.perf_counter() - t0, None)
    return EXIT_OK


def register(subparsers: Any) -> None:
    """Add ``run`` to ``vibrodrill``'s sub-commands."""
    run_ = subparsers.add_parser(
        "run",
        help="simulate the paper's case; write summary.txt/json and run.png",
        description="Simulate the paper's case (section 4.2.1, or with --set overrides) from rest, print the "
        "natural and partial frequencies, the steady cycle's frequency, stick fraction, impacts per cycle and "
        "striker swing over the run's second half, and write summary.txt, summary.json and run.png (time "
        "history and phase portraits) into --out.",
    )
    run_.add_argument("--t-end", type=finite_number, default=60.0, help="simulated time [s] (default 60)")
    run_.add_argument("--out", default="results", help="output folder (default ./results)")
    run_.add_argument("--method", choices=("auto", *METHODS), default="auto",
                      help="integration method (default auto: the cheapest for the scene, recorded in the summary)")
    run_.add_argument("--rtol", type=finite_number, default=1e-8, help="relative tolerance (default 1e-8)")
    run_.add_argument("--atol", type=finite_number, default=1e-10,
                      help="absolute tolerance [m, m/s] (default 1e-10)")
    run_.add_argument("--max-steps", type=int, default=None, metavar="N",
                      help="step budget of the run (default: the solver's)")
    run_.add_argument("--no-impact", action="store_true", help="the no-impact system of eq 5")
    run_.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                      help="override a parameter, e.g. --set m2=75 --set gap=0.02")
    add_hold_option(run_)
    run_.add_argument("--no-plot", action="store_true", help="skip the figure")
    run_.set_defaults(func=run)
