"""Benchmark (not a test): a 400-point bifurcation diagram over beta with continuation of the periodic orbit.

Times the continuation alone and the brute-force sweep drawn under it, side by side, and writes the figure.
Run: .venv/bin/python bench/continuation_bench.py --out bench/results
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import vibrodrill as vd
from vibrodrill.plotting import plot_branch, save_figure
from vibrodrill.studies.orbits import continue_orbit


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--n", type=int, default=400)
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = vd.Params(gap=0.02, v_cr=3.0)
    betas = np.linspace(0.6, 0.45, args.n)  # from a stable period-1 stick + impact cycle at beta = 0.6
    t0 = time.perf_counter()
    branch = continue_orbit(base, "beta", betas, progress=True, hold="frequency_ratio")
    t_cont = time.perf_counter() - t0
    t0 = time.perf_counter()
    sw = vd.sweep(base, grid={"beta": betas}, t_end=60.0, hold="frequency_ratio")
    t_sweep = time.perf_counter() - t0
    found = sum(o is not None for o in branch.orbits)
    print(f"continuation: {args.n} values in {t_cont:.1f} s ({args.n / t_cont:.1f} points/s), {found} orbits found")
    print(f"brute-force sweep (60-s runs, all cores): {t_sweep:.1f} s; ratio sweep/continuation {t_sweep / t_cont:.2f}")
    for v, kind in branch.bifurcations:
        print(f"  {kind} near beta = {v:.4f}")
    ax = plot_branch(branch, sweep_result=sw)
    ax.set_title(f"beta continuation ({args.n} values, gap 20 mm, v_cr 3 m/s, omega2/omega1 kept)", fontsize=10)
    save_figure(ax.figure, out / "continuation_beta.png", dpi=120)
    print(f"figure: {out / 'continuation_beta.png'}")


if __name__ == "__main__":
    main()
