"""``vibrodrill regime-map``: the regime over mass ratio x frequency ratio, with the paper's design rules."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..studies.sweep import sweep
from ._assign import base_params
from ._common import (
    add_run_options,
    check_outputs,
    finish_sweep,
    finite_number,
    interrupt_reported_by_the_command,
    print_sweep_report,
    refuse_overridden_sets,
)


def run(args: argparse.Namespace) -> int:
    """Sweep the ``beta`` x ``frequency_ratio`` grid; 130 if Ctrl-C cut it short (the finished points written)."""
    nb, nr = args.n
    if nb < 1 or nr < 1:
        raise ValueError(f"--n = {nb} {nr} is out of range: both must be >= 1")
    refuse_overridden_sets(args.set, ["beta", "frequency_ratio"])
    base = base_params(args.set)
    check_outputs(args)
    grid = {
        "beta": np.linspace(args.beta[0], args.beta[1], nb),
        "frequency_ratio": np.linspace(args.ratio[0], args.ratio[1], nr),
    }
    with interrupt_reported_by_the_command():
        r = sweep(
            base,
            grid=grid,
            t_end=args.t_end,
            t_settle=args.t_settle,
            workers=args.workers,
            progress=args.progress,
        )
    print_sweep_report(
        r,
        f"regime map over beta [{args.beta[0]:g}, {args.beta[1]:g}] x ratio "
        f"[{args.ratio[0]:g}, {args.ratio[1]:g}]",
    )

    def figure() -> Any:
        from ..analysis.grid import PAPER_BOX
        from ..plotting import plot_regime_map

        # the box the atlas measures (the conclusions' beta 0.25-0.4 and the ratio rule), beta across as there
        return plot_regime_map(r, "beta", "frequency_ratio", bands=PAPER_BOX).figure

    return finish_sweep(r, args, figure)


def register(subparsers: Any) -> None:
    """Add ``regime-map`` to ``vibrodrill``'s sub-commands.

    It has no ``--hold``: both ratios are axes, so ``beta`` sets ``m2`` and the frequency ratio ``k2`` whatever
    ``hold`` says.
    """
    rm = subparsers.add_parser(
        "regime-map",
        help="regime over mass ratio x frequency ratio",
        description="Simulate a grid of mass ratio beta = m2/m1 and frequency ratio omega2/omega1 and colour "
        "each cell by its regime.",
    )
    rm.add_argument(
        "--beta",
        type=finite_number,
        nargs=2,
        default=(0.1, 1.5),
        metavar=("LO", "HI"),
        help="mass ratio range (default 0.1 1.5)",
    )
    rm.add_argument(
        "--ratio",
        type=finite_number,
        nargs=2,
        default=(0.6, 1.0),
        metavar=("LO", "HI"),
        help="frequency ratio range (default 0.6 1.0)",
    )
    rm.add_argument(
        "--n",
        type=int,
        nargs=2,
        default=(20, 20),
        metavar=("NB", "NR"),
        help="values of beta and of the ratio (default 20 20)",
    )
    add_run_options(rm)
    rm.set_defaults(func=run)
