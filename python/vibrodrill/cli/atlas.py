"""``vibrodrill atlas``: the design atlas of the (beta, omega2/omega1) plane; writes atlas.png, atlas.json and
atlas.csv (the sweep's table) to ``--out``."""

from __future__ import annotations

import argparse
import math
import time
import warnings
from typing import Any

from ..studies.atlas import DEFAULT_AXES, DEFAULT_CENSUS, atlas
from ._assign import base_params
from ._common import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    add_progress_option,
    created,
    finite_number,
    interrupt_reported_by_the_command,
    output_dir,
    print_sweep_report,
    refuse_overridden_sets,
    say,
)

_FILES = ("atlas.png", "atlas.json", "atlas.csv")


def run(args: argparse.Namespace) -> int:
    """Compute the atlas and write its three files; 130 if Ctrl-C cut it short (the finished cells written)."""
    nb, nr = args.n
    if nb < 2 or nr < 2:
        raise ValueError(f"--n = {nb} {nr} is out of range: both must be >= 2")
    refuse_overridden_sets(args.set, ["beta", "frequency_ratio"])
    base = base_params(args.set)
    out = output_dir(args.out, "--out")
    t0 = time.perf_counter()
    with interrupt_reported_by_the_command(), warnings.catch_warnings():
        # the command says it was interrupted itself, in one line naming what it wrote
        warnings.filterwarnings("ignore", message=r"(atlas|boundaries) interrupted", category=RuntimeWarning)
        a = atlas(
            base,
            axes={"beta": tuple(args.beta), "frequency_ratio": tuple(args.ratio)},
            resolution=(nb, nr),
            t_end=args.t_end,
            t_settle=args.t_settle,
            lyapunov=not args.no_lyapunov,
            boundaries=not args.no_boundaries,
            census=not args.no_census,
            census_options={"launches": args.census_launches, "max_period": args.census_period},
            workers=args.workers,
            progress=args.progress,
        )
    wall = time.perf_counter() - t0
    print_sweep_report(a.sweep, f"atlas over beta [{args.beta[0]:g}, {args.beta[1]:g}] x ratio "
                                f"[{args.ratio[0]:g}, {args.ratio[1]:g}]")
    n = a.numbers
    share = n["box_share_stable"]
    inside = f"{100 * share:.0f} % stable" if math.isfinite(share) else "the box lies outside the plane"
    by = "a stable orbit exists (census)" if a.settings["stable_by"] == "existence" else "stable from rest"
    print(f"stable periodic vibro-impact ({by}): {int(n['stable_cells'])} of {int(n['cells'])} cells; paper's box "
          f"beta {a.box['beta'][0]:g}-{a.box['beta'][1]:g}, ratio {a.box['frequency_ratio'][0]:g}-"
          f"{a.box['frequency_ratio'][1]:g}: {inside}, distance to the stable "
          f"region {n['box_distance_to_stable']:.3g}, to the nearest non-stable cell "
          f"{n['box_distance_to_unstable']:.3g}")
    if a.census is not None:
        cost = a.settings["census_cost"]
        census_wall = cost["first_pass"] + cost["continuation"]
        rest = n["reached_box_share_stable"]
        rest_box = f"box {100 * rest:.0f} %" if math.isfinite(rest) else "the box lies outside the plane"
        print(f"reached from rest: {int(n['reached_stable_cells'])} cells ({rest_box}); the sweep from rest reads "
              f"{int(n['sweep_stable_cells'])} cells periodic vibro-impact; attractors coexist in "
              f"{int(n['coexisting_cells'])} cells "
              f"({int(n['box_cells_coexisting'])} in the box); census {census_wall:.1f} s "
              f"wall; CPU per cell {cost['runs_cpu'] / n['cells']:.2f} s of runs and "
              f"{cost['shooting_cpu'] / n['cells']:.2f} s of shooting; continuation gained "
              f"{a.settings['census_rounds']} orbits)")
    for key, value in n.items():
        if key.startswith("box_distance_to_") and key not in ("box_distance_to_stable", "box_distance_to_unstable"):
            print(f"{key}: {value:.3g}")
    a.to_csv(created(out, folder=True) / "atlas.csv")
    a.to_json(out / "atlas.json")
    from ..plotting import plot_atlas, save_figure

    save_figure(plot_atlas(a), out / "atlas.png", dpi=130)
    print(f"wrote {', '.join(str(out / f) for f in _FILES)} ({wall:.1f} s)")
    if a.interrupted:
        done = int(n["cells"])
        say(f"interrupted: {done} of {len(a.sweep)} cells finished; wrote them to {out} ({', '.join(_FILES)})")
        return EXIT_INTERRUPTED
    return EXIT_OK


def _pair(values: Any) -> str:
    """``0.1 1`` for a range's default in --help, spelt as it is typed (not as a Python tuple)."""
    return " ".join(f"{v:g}" for v in values)


def register(subparsers: Any) -> None:
    """Add ``atlas`` to ``vibrodrill``'s sub-commands (no ``--hold``: both ratios are axes)."""
    ap = subparsers.add_parser(
        "atlas",
        help="design atlas: stable region of (beta, omega2/omega1), boundaries, Lyapunov, the paper's box",
        description="Map the regimes of the mass ratio beta = m2/m1 x frequency ratio omega2/omega1 plane, shade the "
        "region of stable periodic vibro-impact operation, draw the boundary curves, the largest Lyapunov exponent "
        "and the paper's claimed box, and say how far the box is from the stable region.",
    )
    ap.add_argument("--out", default="atlas", help="output folder (default ./atlas)")
    ap.add_argument("--beta", type=finite_number, nargs=2, default=DEFAULT_AXES["beta"], metavar=("LO", "HI"),
                    help=f"mass ratio range (default {_pair(DEFAULT_AXES['beta'])})")
    ap.add_argument("--ratio", type=finite_number, nargs=2, default=DEFAULT_AXES["frequency_ratio"],
                    metavar=("LO", "HI"),
                    help=f"frequency ratio range (default {_pair(DEFAULT_AXES['frequency_ratio'])})")
    ap.add_argument("--n", type=int, nargs=2, default=(19, 17), metavar=("NB", "NR"),
                    help="values of beta and of the ratio (default 19 17)")
    ap.add_argument("--t-end", type=finite_number, default=60.0, metavar="T",
                    help="simulated time per cell [s] (default 60)")
    ap.add_argument("--t-settle", type=finite_number, default=None, metavar="T",
                    help="start of the measured tail [s] (default t_end / 2)")
    ap.add_argument("--workers", type=int, default=None, metavar="W", help="threads (default: all cores)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="override a base parameter, e.g. --set gap=0.02 --set v_cr=3")
    ap.add_argument("--no-lyapunov", action="store_true", help="skip the Lyapunov-exponent panel")
    ap.add_argument("--no-boundaries", action="store_true", help="skip the boundary curves")
    ap.add_argument("--no-census", action="store_true",
                    help="no orbit census: the stable region is what the launch from rest reaches")
    ap.add_argument("--census-launches", type=int, default=DEFAULT_CENSUS["launches"], metavar="N",
                    help="launches over the state space per cell (default %(default)s)")
    ap.add_argument("--census-period", type=int, default=DEFAULT_CENSUS["max_period"], metavar="Q",
                    help="longest orbit looked for, in impacts per period (default %(default)s)")
    add_progress_option(ap)
    ap.set_defaults(func=run)
