"""Options and output shared by the sweep-type commands (``sweep``, ``regime-map``, ``continue``)."""

from __future__ import annotations

import argparse
from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np

from ..params import DEFAULT_HOLD, HOLDS
from ..sweeps import SweepResult


def add_run_options(p: argparse.ArgumentParser) -> None:
    """``--t-end``, ``--t-settle``, ``--workers``, ``--set``, ``--csv``, ``--plot``, ``--no-progress``."""
    p.add_argument(
        "--t-end", type=float, default=60.0, metavar="T", help="simulated time per point [s] (default 60)"
    )
    p.add_argument(
        "--t-settle",
        type=float,
        default=None,
        metavar="T",
        help="start of the measured tail [s] (default t_end / 2)",
    )
    p.add_argument("--workers", type=int, default=None, metavar="W", help="threads (default: all cores)")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a base parameter, e.g. --set gap=0.02 --set impact=false",
    )
    p.add_argument("--csv", default=None, metavar="FILE", help="write the table as CSV")
    p.add_argument("--plot", default=None, metavar="FILE", help="write the figure (PNG, PDF, ...)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")


def add_hold_option(p: argparse.ArgumentParser) -> None:
    """``--hold``: what a ``beta`` axis keeps besides ``m1`` (``Params.with_ratios``)."""
    p.add_argument(
        "--hold",
        choices=HOLDS,
        default=DEFAULT_HOLD,
        help=f"what PARAM = beta keeps: the spring k2 or omega2/omega1 (default {DEFAULT_HOLD})",
    )


def print_sweep_report(result: SweepResult, what: str) -> None:
    """Points, failures, wall time and the count of each regime."""
    ok = int(np.sum(result.ok))
    regimes = Counter(str(r) for r, good in zip(result.column("regime"), result.ok) if good)
    print(
        f"{what}: {len(result)} points, {ok} ok, {len(result) - ok} failed, "
        f"{result.wall_time:.1f} s wall ({len(result) / max(result.wall_time, 1e-9):.1f} points/s)"
    )
    if regimes:
        print("regimes: " + ", ".join(f"{k} {v}" for k, v in sorted(regimes.items())))
    errors = Counter(str(e).split(":", 1)[0] for e in result.column("error") if e)
    if errors:
        print("failures: " + ", ".join(f"{k} {v}" for k, v in sorted(errors.items())))
    if result.interrupted:
        print("interrupted: the unfinished points are marked ok = false, error = interrupted")


def write_sweep_outputs(result: SweepResult, args: argparse.Namespace, figure: Callable[[], Any]) -> None:
    """The table to ``--csv`` and ``figure()`` to ``--plot``, when asked for."""
    if args.csv:
        result.to_csv(args.csv)
        print(f"table: {args.csv}")
    if args.plot:
        from ..plotting import save_figure

        save_figure(figure(), args.plot, dpi=130)
        print(f"figure: {args.plot}")
