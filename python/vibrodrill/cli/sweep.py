"""``vibrodrill sweep PARAM START STOP --n N``: a one-parameter sweep and its bifurcation diagram."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..studies.sweep import DIRECTIONS, SECTIONS, sweep
from ._assign import base_params
from ._common import (
    add_axis_range,
    add_hold_option,
    add_run_options,
    check_outputs,
    finish_sweep,
    finite_number,
    interrupt_reported_by_the_command,
    print_sweep_report,
    refuse_overridden_sets,
)


def run(args: argparse.Namespace) -> int:
    """Sweep ``args.param`` over ``[start, stop]``; 130 if Ctrl-C cut it short (the finished points written)."""
    if args.n < 1:
        raise ValueError(f"--n = {args.n} is out of range: must be >= 1")
    if not args.warm_start and (args.t_warm is not None or args.direction != "up"):
        raise ValueError(
            f"--t-warm = {args.t_warm}, --direction = {args.direction} are out of range without --warm-start"
        )
    refuse_overridden_sets(args.set, [args.param])
    base = base_params(args.set, args.hold)
    check_outputs(args)
    values = np.linspace(args.start, args.stop, args.n)
    with interrupt_reported_by_the_command():
        r = sweep(
            base,
            grid={args.param: values},
            t_end=args.t_end,
            t_settle=args.t_settle,
            workers=args.workers,
            progress=args.progress,
            hold=args.hold,
            warm_start=args.warm_start,
            t_warm=args.t_warm,
            direction=args.direction,
        )
    print_sweep_report(r, f"sweep of {args.param} over [{args.start:g}, {args.stop:g}]")

    def figure() -> Any:
        from ..plotting import bifurcation_figure

        return bifurcation_figure(r, args.param, args.section)

    return finish_sweep(r, args, figure)


def register(subparsers: Any) -> None:
    """Add ``sweep`` to ``vibrodrill``'s sub-commands."""
    sw = subparsers.add_parser(
        "sweep",
        help="sweep one parameter; bifurcation diagram and table",
        description="Simulate the paper's case at N values of one parameter and draw its bifurcation diagram "
        "(Poincare sections over the settled tail).",
    )
    add_axis_range(sw, "swept parameter", 100)
    sw.add_argument(
        "--section",
        choices=(*SECTIONS, "both"),
        default="both",
        help="Poincare section(s) to draw (default both)",
    )
    sw.add_argument(
        "--warm-start",
        action="store_true",
        help="start each value from the final state of the previous one (one transient from rest, then a "
        "shorter settling run per value): faster, and it follows a branch through its hysteresis",
    )
    sw.add_argument(
        "--t-warm",
        type=finite_number,
        default=None,
        metavar="T",
        help="longest settling run of each warm value before its measured tail (a sixth of the cold one) [s] "
        "(default t_end / 10); needs --warm-start",
    )
    sw.add_argument(
        "--direction",
        choices=DIRECTIONS,
        default="up",
        help="with --warm-start: walk START->STOP (up), STOP->START (down) or both, flagging where the two differ",
    )
    add_hold_option(sw)
    add_run_options(sw)
    sw.set_defaults(func=run)
