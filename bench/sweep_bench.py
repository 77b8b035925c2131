"""Throughput of ``vibrodrill.sweep`` (not a test): points per second with 1 and 2 threads.

1. A 1000-point grid (striker mass m2 x gap) of 60-s runs of the paper's case, swept with one thread and
   with two, side by side, and the speed-up ratio (the two tables are also checked to be identical). The
   grid is cut into chunks run alternately with 1 and 2 threads, so that load from other users of the
   machine, which drifts over minutes, falls on both alike.
2. A 400-point bifurcation over the mass ratio beta = m2/m1 at the paper's frequency ratio 0.75, with all
   cores, drawn to ``OUT/bifurcation_beta.png``.
3. Warm start against cold: the 1000-point grid beta [0.3, 0.6] x gap [10, 40] mm, 60-s
   runs, 2 threads, swept cold and with ``warm_start=True`` (lines along gap), side by side: wall times, the
   speed-up, and the share of points whose regime agrees, with every disagreement listed by its pair of
   regimes. With ``--both`` also the warm sweep in both directions and the points where the walks differ,
   drawn to ``OUT/warm_both_gap.png`` for the line with the most of them. With ``--truth N`` also N random
   points of the grid run cold over 5 t_end (300 s) and read over their last t_end / 2 (30 s): how often the
   cold 60-s reading and the warm one each agree with that longer one.

    .venv/bin/python bench/sweep_bench.py [--out DIR] [--points-m2 40 --points-gap 25] [--t-end 60]
    .venv/bin/python bench/sweep_bench.py --only warm [--both]

The machine may be shared: the load average at the start and the CPU time this process got ("cores busy"
= CPU time / wall time; 2.0 would be both cores all the time) are printed next to the timings.
"""

from __future__ import annotations

import argparse
import itertools
import os
import time
from collections import Counter
from pathlib import Path

import numpy as np

import vibrodrill as vd
from vibrodrill.analysis import REGIMES
from vibrodrill.studies.sweep import DIRECTIONS_DIFFER, SweepResult, sweep


def _same(a: SweepResult, b: SweepResult) -> bool:
    return all(
        np.array_equal(a.table[k], b.table[k], equal_nan=a.table[k].dtype.kind == "f") for k in a.table
    ) and all(np.array_equal(x, y) for name in a.sections for x, y in zip(a.sections[name], b.sections[name]))


def _line(label: str, n: int, wall: float, cpu: float, ok: int) -> str:
    return (
        f"{label:<14} {n:>5} points  {wall:8.2f} s wall  {n / wall:7.2f} points/s  "
        f"CPU {cpu:7.1f} s = {cpu / wall:4.2f} cores busy  ({ok} ok, {n - ok} failed)"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="/tmp/vibrodrill_sweep_bench", help="folder for the figure")
    ap.add_argument("--t-end", type=float, default=60.0, help="simulated time per point [s]")
    ap.add_argument("--points-m2", type=int, default=40, help="m2 values of the grid (default 40)")
    ap.add_argument("--points-gap", type=int, default=25, help="gap values of the grid (default 25)")
    ap.add_argument("--chunks", type=int, default=10, help="alternating 1/2-thread chunks (default 10)")
    ap.add_argument("--points-beta", type=int, default=400, help="beta values of the bifurcation")
    ap.add_argument("--progress", action="store_true", help="show the progress bars")
    ap.add_argument("--only", choices=("threads", "warm"), default=None, help="run one part (default all)")
    ap.add_argument("--both", action="store_true", help="part 3: also the warm sweep in both directions")
    ap.add_argument("--truth", type=int, default=0, metavar="N",
                    help="part 3: also N random points (seed 0) run cold over 5 t_end, read over the last t_end/2, "
                         "as the truth both cold and warm are scored against")
    ap.add_argument("--truth-lyapunov", action="store_true",
                    help="with --truth: also every reading with the Lyapunov exponent (chaotic / quasi_periodic)")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.only == "warm":
        return _warm_vs_cold(args, out)

    base = vd.Params()
    m2s = np.linspace(75.0, 150.0, args.points_m2)
    gaps = np.linspace(0.010, 0.040, args.points_gap)
    points = [{"m2": m2, "gap": gap} for m2, gap in itertools.product(m2s, gaps)]
    n = len(points)
    print(
        f"vibrodrill {vd.__version__}: {os.cpu_count()} cores, load average at start "
        f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    print(
        f"1) grid m2 [75, 150] kg x gap [10, 40] mm, {n} points of {args.t_end:g}-s runs (tail from "
        f"{args.t_end / 2:g} s sampled every 2 ms), {args.chunks} chunks alternating 1 and 2 threads"
    )
    t0 = time.perf_counter()
    wall = {1: 0.0, 2: 0.0}
    cpu = {1: 0.0, 2: 0.0}
    ok = {1: 0, 2: 0}
    identical = True
    regimes = dict.fromkeys(REGIMES, 0)
    for chunk in np.array_split(np.arange(n), args.chunks):
        results = {}
        for workers in (1, 2):
            c0 = time.process_time()  # user + system time of every thread of this process [s]
            r = sweep(
                base,
                points=[points[i] for i in chunk],
                t_end=args.t_end,
                workers=workers,
                progress=args.progress,
            )
            cpu[workers] += time.process_time() - c0
            wall[workers] += r.wall_time
            ok[workers] += int(np.sum(r.ok))
            results[workers] = r
        identical &= _same(results[1], results[2])
        for k in regimes:
            regimes[k] += int(np.sum(results[1].column("regime") == k))
    print(_line("   1 thread", n, wall[1], cpu[1], ok[1]))
    print(_line("   2 threads", n, wall[2], cpu[2], ok[2]))
    print(f"   speed-up 2 vs 1 thread: {wall[1] / wall[2]:.2f}x; tables identical: {identical}")
    print(f"   regimes: {regimes}")

    betas = np.linspace(0.1, 1.5, args.points_beta)
    print(
        f"2) bifurcation over beta [0.1, 1.5] at frequency ratio 0.75, {args.points_beta} points, all cores"
    )
    c0 = time.process_time()
    bif = sweep(
        base, grid={"beta": betas, "frequency_ratio": [0.75]}, t_end=args.t_end, progress=args.progress
    )
    print(
        _line(
            f"   {bif.settings['workers']} threads",
            len(bif),
            bif.wall_time,
            time.process_time() - c0,
            int(np.sum(bif.ok)),
        )
    )
    from vibrodrill.plotting import plot_bifurcation, pyplot

    plt = pyplot()
    fig, axs = plt.subplots(2, 1, figsize=(9, 7.6), sharex=True, constrained_layout=True)
    plot_bifurcation(bif, "beta", "impact_velocity", ax=axs[0])
    plot_bifurcation(bif, "beta", "stick_x1", ax=axs[1])
    axs[0].set_xlabel("")
    fig.suptitle("paper's case, frequency ratio 0.75: bifurcation over the mass ratio", fontsize=11)
    path = out / "bifurcation_beta.png"
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"   figure: {path}")
    print(
        f"total {time.perf_counter() - t0:.1f} s, load average at the end "
        f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    return 0 if args.only == "threads" else _warm_vs_cold(args, out)


def _warm_vs_cold(args: argparse.Namespace, out: Path) -> int:
    """Part 3: the beta x gap grid cold and warm-started, 2 threads each, side by side."""
    base = vd.Params()
    grid = {
        "beta": np.linspace(0.3, 0.6, args.points_m2),
        "gap": np.linspace(0.010, 0.040, args.points_gap),
    }
    n = args.points_m2 * args.points_gap
    print(
        f"3) warm start against cold: beta [0.3, 0.6] x gap [10, 40] mm, {n} points of {args.t_end:g}-s runs, "
        f"2 threads; load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    runs: dict[str, SweepResult] = {}
    for label, kw in (("cold", {}), ("warm", {"warm_start": True})):
        c0 = time.process_time()
        r = sweep(base, grid=grid, t_end=args.t_end, workers=2, progress=args.progress, **kw)
        runs[label] = r
        print(_line(f"   {label}", n, r.wall_time, time.process_time() - c0, int(np.sum(r.ok))))
    cold, warm = runs["cold"], runs["warm"]
    s = warm.settings
    print(
        f"   warm settings: settle at most t_warm = {s['t_warm']:g} s (stopping once the section repeats: "
        f"{s['stop_when_periodic']}), then a {s['warm_tail']:g}-s tail; confirm_irregular {s['confirm_irregular']}"
    )
    rc, rw = cold.column("regime"), warm.column("regime")
    agree = rc == rw
    print(
        f"   speed-up warm vs cold: {cold.wall_time / warm.wall_time:.2f}x; regimes agree at "
        f"{int(np.sum(agree))}/{n} points ({100 * np.mean(agree):.1f} %)"
    )
    pairs = Counter(f"{a} -> {b}" for a, b in zip(rc[~agree], rw[~agree]))
    for pair, count in pairs.most_common():
        print(f"      cold {pair} (warm): {count}")
    print(f"   cold regimes: {dict(Counter(str(x) for x in rc))}")
    periodic = (rc != "irregular") & (rw != "irregular")
    close = np.isclose(cold.column("frequency"), warm.column("frequency"), rtol=1e-3)
    print(
        f"   where both read a periodic regime: agree at {int(np.sum(agree & periodic))}/{int(np.sum(periodic))}; "
        f"frequency within 1e-3 at {int(np.sum(close & periodic))}"
    )
    if args.both:
        c0 = time.process_time()
        both = sweep(base, grid=grid, t_end=args.t_end, workers=2, progress=args.progress, warm_start=True,
                     direction="both")
        print(_line("   warm both", n, both.wall_time, time.process_time() - c0, int(np.sum(both.ok))))
        differ = both.as_grid(DIRECTIONS_DIFFER)
        print(f"   up and down walks differ at {int(differ.sum())}/{n} points")
        i = int(np.argmax(differ.sum(axis=1)))
        line = sweep(base.with_axes({"beta": grid["beta"][i]}), grid={"gap": grid["gap"]}, t_end=args.t_end,
                     workers=2, progress=False, warm_start=True, direction="both")
        from vibrodrill.plotting import bifurcation_figure, save_figure

        fig = bifurcation_figure(line, "gap")
        fig.suptitle(f"warm sweep over the gap both ways, beta = {grid['beta'][i]:.3f}", fontsize=11)
        print(f"   figure: {save_figure(fig, out / 'warm_both_gap.png', dpi=130)}")
    if args.truth:
        _against_truth(args, base, grid, cold, warm)
    return 0


def _against_truth(args: argparse.Namespace, base: vd.Params, grid: dict[str, np.ndarray], cold: SweepResult,
                   warm: SweepResult) -> None:
    """Cold and warm readings scored against cold runs 5x as long read over their last t_end / 2, on a subset."""
    n = len(cold)
    pick = np.sort(np.random.default_rng(0).choice(n, size=min(args.truth, n), replace=False))
    points = [{"beta": float(cold.table["beta"][i]), "gap": float(cold.table["gap"][i])} for i in pick]
    t_long = 5 * args.t_end
    labels = [("plain", False)] + ([("lyapunov", True)] if args.truth_lyapunov else [])
    for label, lyap in labels:
        c0 = time.process_time()
        truth = sweep(base, points=points, t_end=t_long, t_settle=t_long - args.t_end / 2, workers=2,
                      progress=args.progress, lyapunov=lyap)
        print(_line(f"   truth {label}", len(pick), truth.wall_time, time.process_time() - c0, int(np.sum(truth.ok))))
        if lyap:
            cold_l = sweep(base, points=points, t_end=args.t_end, workers=2, progress=args.progress, lyapunov=True)
            warm_l = sweep(base, grid=grid, t_end=args.t_end, workers=2, progress=args.progress, warm_start=True,
                           lyapunov=True)
            rc, rw = cold_l.column("regime"), warm_l.column("regime")[pick]
        else:
            rc, rw = cold.column("regime")[pick], warm.column("regime")[pick]
        rt = truth.column("regime")
        print(
            f"   against {t_long:g}-s cold runs read over their last {args.t_end / 2:g} s ({label}, {len(pick)} "
            f"points): cold {t_long / 5:g} s agrees at {int(np.sum(rc == rt))}, warm at {int(np.sum(rw == rt))}, "
            f"cold and warm with each other at {int(np.sum(rc == rw))}"
        )
        print(f"      truth regimes: {dict(Counter(str(x) for x in rt))}")
        for who, r in (("cold", rc), ("warm", rw)):
            miss = Counter(f"{a} -> {b}" for a, b in zip(rt[r != rt], r[r != rt]))
            print(f"      truth -> {who}: {dict(miss.most_common())}")
        both_wrong = (rc != rt) & (rw != rt)
        print(f"      both differ from the truth at {int(np.sum(both_wrong))}; only cold at "
              f"{int(np.sum((rc != rt) & (rw == rt)))}; only warm at {int(np.sum((rw != rt) & (rc == rt)))}")


if __name__ == "__main__":
    raise SystemExit(main())
