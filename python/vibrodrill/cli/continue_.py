"""``vibrodrill continue PARAM START STOP [--n N | --method arclength]``: follow a periodic vibro-impact orbit, with
its stability (natural or pseudo-arclength continuation)."""

from __future__ import annotations

import argparse
import csv
from typing import Any

import numpy as np

from ..studies.orbits import continue_orbit
from ..studies.sweep import sweep
from ._assign import base_params
from ._common import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    add_axis_range,
    add_hold_option,
    add_run_options,
    check_outputs,
    created,
    interrupt_reported_by_the_command,
    refuse_overridden_sets,
    say,
    written_outputs,
)


def run(args: argparse.Namespace) -> int:
    """Shoot the orbit at each of ``args.n`` values and report the branch, its bifurcations and the figure; 130
    if Ctrl-C cut it short (the orbits found so far written)."""
    if args.n < 2:
        raise ValueError(f"--n = {args.n} is out of range: must be >= 2")
    refuse_overridden_sets(args.set, [args.param])
    base = base_params(args.set, args.hold)
    check_outputs(args)
    values = np.linspace(args.start, args.stop, args.n)
    with interrupt_reported_by_the_command():
        if args.method == "arclength":
            branch = continue_orbit(base, args.param, [args.start, args.stop], progress=args.progress,
                                    hold=args.hold, method="arclength", max_points=args.max_points)
        else:
            branch = continue_orbit(base, args.param, values, progress=args.progress, hold=args.hold)
    found = sum(o is not None for o in branch.orbits)
    stable = sum(bool(o is not None and o.stable) for o in branch.orbits)
    if branch.method == "arclength":
        print(f"arclength continuation of {args.param} from {args.start:g} towards {args.stop:g}: {found} orbits "
              f"over [{np.min(branch.values):g}, {np.max(branch.values):g}], {stable} stable; stopped: "
              f"{branch.stopped}")
        for pt in branch.points:
            what = f" ({pt.detail})" if pt.detail else ""
            print(f"  {pt.kind} at {args.param} = {pt.value:.8g}{what}")
    else:
        print(f"continuation of {args.param} over [{args.start:g}, {args.stop:g}]: {found}/{args.n} orbits found, "
              f"{stable} stable")
        for v, kind in branch.bifurcations:
            print(f"  {kind} near {args.param} = {v:.6g}")
        for v, why in zip(branch.values, branch.failures):
            if why:
                print(f"  no orbit at {args.param} = {v:.6g}: {why}")
    if args.csv:
        with open(created(args.csv), "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow([args.param, "period", "stable", "max_multiplier", "x1", "v1", "v2"])
            for v, o in zip(branch.values, branch.orbits):
                w.writerow([v] + ([o.period, o.stable, float(np.max(np.abs(o.multipliers))), *o.z] if o else
                                  ["", "", "", "", "", ""]))
        print(f"table: {args.csv}")
    interrupted = branch.interrupted
    if args.plot and not found:
        say(f"figure not written: no orbit was found, so {args.plot} would show nothing")
    elif args.plot:
        from ..plotting import plot_branch, save_figure

        sw = None
        if args.with_sweep and not interrupted:  # the same axis and the same hold: one family of parameters
            with interrupt_reported_by_the_command():
                sw = sweep(base, grid={args.param: values}, t_end=args.t_end, workers=args.workers,
                           progress=args.progress, hold=args.hold)
            interrupted = sw.interrupted
        ax = plot_branch(branch, sweep_result=sw)
        ax.set_title(f"periodic vibro-impact orbit continued in {args.param}", fontsize=10)
        print(f"figure: {save_figure(ax.figure, args.plot, dpi=120)}")
    if interrupted:
        what = "continuation" if branch.interrupted else "sweep under the branch"
        say(f"interrupted: the {what} was cut short; wrote what was computed to {written_outputs(args)}")
        return EXIT_INTERRUPTED
    return EXIT_OK


def register(subparsers: Any) -> None:
    """Add ``continue`` to ``vibrodrill``'s sub-commands."""
    co = subparsers.add_parser(
        "continue",
        help="follow a periodic vibro-impact orbit in one parameter, with its Floquet stability",
        description="Shoot the periodic orbit through the contact section at START (from a simulated approach) "
        "and follow it to STOP, marking stable and unstable parts and bifurcations.",
    )
    add_axis_range(co, "parameter", 50)
    co.add_argument("--method", choices=("natural", "arclength"), default="natural",
                    help="natural: shoot at each of --n values (default); arclength: pseudo-arclength from START "
                    "towards STOP, through folds, with the bifurcations located (--n only sets --with-sweep's grid)")
    co.add_argument("--max-points", type=int, default=200, metavar="N",
                    help="arclength: the most points on the branch (default 200)")
    co.add_argument("--with-sweep", action="store_true", help="draw a brute-force sweep underneath")
    add_hold_option(co)
    add_run_options(co)
    co.set_defaults(func=run)
