"""Command line for sweeps: ``vibrodrill sweep`` (a bifurcation diagram over one parameter) and
``vibrodrill regime-map`` (the regime over mass ratio x frequency ratio).

``register(subparsers)`` adds both to the ``vibrodrill`` parser; ``main(argv)`` runs them stand-alone
(``python -m vibrodrill.sweep_cli sweep m2 25 400 --n 40``).
"""

from __future__ import annotations

import argparse
import csv
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from .params import AXES, Params, parse_assignments
from .sweeps import SECTIONS, SweepResult, sweep


def write_csv(result: SweepResult, path: str | Path) -> None:
    """The sweep's table as CSV, one row per point (floats in full precision)."""
    names = list(result.table)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for i in range(len(result)):
            w.writerow([_cell(result.table[n][i]) for n in names])


def _cell(x: Any) -> str:
    if isinstance(x, (np.bool_, bool)):
        return "true" if x else "false"
    if isinstance(x, (np.floating, float)):
        return repr(float(x))
    return str(x)


def _report(result: SweepResult, what: str) -> None:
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


def _common(p: argparse.ArgumentParser) -> None:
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


def cmd_sweep(args: argparse.Namespace) -> int:
    """``vibrodrill sweep PARAM START STOP --n N``: one-parameter sweep and bifurcation diagram."""
    if args.n < 1:
        raise ValueError(f"--n = {args.n} is out of range: must be >= 1")
    base = Params().replace(**parse_assignments(args.set))
    values = np.linspace(args.start, args.stop, args.n)
    r = sweep(
        base,
        grid={args.param: values},
        t_end=args.t_end,
        t_settle=args.t_settle,
        workers=args.workers,
        progress=not args.no_progress,
    )
    _report(r, f"sweep of {args.param} over [{args.start:g}, {args.stop:g}]")
    _write(r, args, lambda: _bifurcation_figure(r, args.param, args.section))
    return 130 if r.interrupted else 0


def cmd_continue(args: argparse.Namespace) -> int:
    """``vibrodrill continue PARAM START STOP --n N``: follow a periodic vibro-impact orbit, with its stability."""
    from .limit_cycle import continue_orbit

    if args.n < 2:
        raise ValueError(f"--n = {args.n} is out of range: must be >= 2")
    base = Params().replace(**parse_assignments(args.set))
    values = np.linspace(args.start, args.stop, args.n)
    branch = continue_orbit(base, args.param, values, progress=not args.no_progress)
    found = sum(o is not None for o in branch.orbits)
    stable = sum(bool(o is not None and o.stable) for o in branch.orbits)
    print(f"continuation of {args.param} over [{args.start:g}, {args.stop:g}]: {found}/{args.n} orbits found, "
          f"{stable} stable")
    for v, kind in branch.bifurcations:
        print(f"  {kind} near {args.param} = {v:.6g}")
    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow([args.param, "period", "stable", "max_multiplier", "x1", "v1", "v2"])
            for v, o in zip(values, branch.orbits):
                w.writerow([v] + ([o.period, o.stable, float(np.max(np.abs(o.multipliers))), *o.z] if o else
                                  ["", "", "", "", "", ""]))
        print(f"table: {args.csv}")
    if args.plot:
        from .plotting import plot_branch, save_figure

        sw = None
        if args.with_sweep:
            sw = sweep(base, grid={args.param: values}, t_end=args.t_end, workers=args.workers,
                       progress=not args.no_progress)
        ax = plot_branch(branch, sweep_result=sw)
        ax.set_title(f"periodic vibro-impact orbit continued in {args.param}", fontsize=10)
        save_figure(ax.figure, args.plot, dpi=120)
        print(f"figure: {args.plot}")
    return 0


def cmd_regime_map(args: argparse.Namespace) -> int:
    """``vibrodrill regime-map``: regime over mass ratio x frequency ratio."""
    nb, nr = args.n
    if nb < 1 or nr < 1:
        raise ValueError(f"--n = {nb} {nr} is out of range: both must be >= 1")
    base = Params().replace(**parse_assignments(args.set))
    grid = {"beta": np.linspace(*args.beta, nb), "frequency_ratio": np.linspace(*args.ratio, nr)}
    r = sweep(
        base,
        grid=grid,
        t_end=args.t_end,
        t_settle=args.t_settle,
        workers=args.workers,
        progress=not args.no_progress,
    )
    _report(
        r,
        f"regime map over beta [{args.beta[0]:g}, {args.beta[1]:g}] x ratio "
        f"[{args.ratio[0]:g}, {args.ratio[1]:g}]",
    )
    _write(r, args, lambda: _regime_figure(r))
    return 130 if r.interrupted else 0


def _write(r: SweepResult, args: argparse.Namespace, figure: Any) -> None:
    if args.csv:
        write_csv(r, args.csv)
        print(f"table: {args.csv}")
    if args.plot:
        from .plotting import save_figure

        save_figure(figure(), args.plot, dpi=130)
        print(f"figure: {args.plot}")


def _bifurcation_figure(r: SweepResult, axis: str, section: str) -> Any:
    from .plotting import bifurcation_figure

    return bifurcation_figure(r, axis, section)


def _regime_figure(r: SweepResult) -> Any:
    from .paper.scenes import PAPER_BANDS
    from .plotting import plot_regime_map

    return plot_regime_map(r, "beta", "frequency_ratio", bands=PAPER_BANDS).figure


def register(subparsers: Any) -> None:
    """Add the ``sweep``, ``regime-map`` and ``continue`` sub-commands to ``vibrodrill``'s sub-parsers."""
    sw = subparsers.add_parser(
        "sweep",
        help="sweep one parameter; bifurcation diagram and table",
        description="Simulate the paper's case at N values of one parameter and draw its bifurcation diagram "
        "(Poincare sections over the settled tail).",
    )
    sw.add_argument("param", choices=AXES, metavar="PARAM", help=f"swept parameter, one of {', '.join(AXES)}")
    sw.add_argument("start", type=float, metavar="START", help="first value (SI units)")
    sw.add_argument("stop", type=float, metavar="STOP", help="last value (SI units)")
    sw.add_argument("--n", type=int, default=100, help="number of values (default 100)")
    sw.add_argument(
        "--section",
        choices=(*SECTIONS, "both"),
        default="both",
        help="Poincare section(s) to draw (default both)",
    )
    _common(sw)
    sw.set_defaults(func=cmd_sweep)

    rm = subparsers.add_parser(
        "regime-map",
        help="regime over mass ratio x frequency ratio",
        description="Simulate a grid of mass ratio beta = m2/m1 and frequency ratio omega2/omega1 and colour "
        "each cell by its regime.",
    )
    rm.add_argument(
        "--beta",
        type=float,
        nargs=2,
        default=(0.1, 1.5),
        metavar=("LO", "HI"),
        help="mass ratio range (default 0.1 1.5)",
    )
    rm.add_argument(
        "--ratio",
        type=float,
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
    _common(rm)
    rm.set_defaults(func=cmd_regime_map)

    co = subparsers.add_parser(
        "continue",
        help="follow a periodic vibro-impact orbit in one parameter, with its Floquet stability",
        description="Shoot the periodic orbit through the contact section at START (from a simulated approach) "
        "and follow it to STOP, marking stable and unstable parts and bifurcations.",
    )
    co.add_argument("param", choices=AXES, metavar="PARAM", help=f"parameter, one of {', '.join(AXES)}")
    co.add_argument("start", type=float, metavar="START", help="first value (SI units)")
    co.add_argument("stop", type=float, metavar="STOP", help="last value (SI units)")
    co.add_argument("--n", type=int, default=50, help="number of values (default 50)")
    co.add_argument("--with-sweep", action="store_true", help="draw a brute-force sweep underneath")
    _common(co)
    co.set_defaults(func=cmd_continue)
