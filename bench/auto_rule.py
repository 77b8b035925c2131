"""Which explicit pair ``method="auto"`` should run at which rtol: cost at the same rtol and at equal error.

The study behind ``HIGH_ORDER_RTOL`` (python/vibrodrill/core/options.py; docs/performance.md, section 13e), on the
library the core links (``vibrodrill._core.SUNDIALS_BUILD``). Scenes: the paper's case without impact and at
v_cr = 3 m/s without impact (60 s from rest: stick-slip cycles whose final state is predictable), and with impact
(the first 26 s from rest, the window in which the final state still is: docs/performance.md, section 8). Each is
run from three launches: rest, and rest moved by 1e-12 m in x1 and in x2, so that no reading is one trajectory's.

For each pair (Dormand-Prince 5(4), Verner 6(5), Fehlberg 7(8)) and rtol (atol = rtol / 100): CPU time (median of
``--repeats`` rounds, interleaved in one process), events only, and the final-state error against Fehlberg 7(8) at
rtol 1e-14 (per component, relative to the component's amplitude over the run, the largest). A run whose event
kinds differ from the reference's is marked and never counted as accurate.

    .venv/bin/python bench/auto_rule.py --out bench/results     # writes bench/results/auto_rule.md
"""

from __future__ import annotations

import argparse
import functools
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import vibrodrill as vd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from provenance import provenance

COMMAND = ".venv/bin/python bench/auto_rule.py --out bench/results"
PAIRS = ("dopri5", "verner", "fehlberg8")
RTOLS = (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10)
SCENES = {
    "no impact (paper)": (vd.Params(impact=False), 60.0),
    "no impact, v_cr = 3 m/s": (vd.Params(impact=False, v_cr=3.0), 60.0),
    "impact (paper), first 26 s": (vd.Params(), 26.0),
}
LAUNCHES = (np.zeros(4), np.array([1e-12, 0.0, 0.0, 0.0]), np.array([0.0, 1e-12, 0.0, 0.0]))


def run(p: vd.Params, t_end: float, y0: np.ndarray, method: str, rtol: float) -> vd.Result:
    return vd.simulate(p, t_end=t_end, y0=y0, t_eval=[], method=method, rtol=rtol, atol=rtol / 100)


def error(r: vd.Result, ref: vd.Result, scale: np.ndarray) -> float:
    """The final-state error, relative to each component's scale; inf where the event kinds differ."""
    if list(r.events.kind) != list(ref.events.kind):
        return float("inf")
    return float(np.max(np.abs(np.asarray(r.y_end) - np.asarray(ref.y_end)) / scale))


def cpu(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.process_time()
        fn()
        times.append(time.process_time() - t)
    return statistics.median(times)


def at_error(points: list[tuple[float, float]], target: float) -> float | None:
    """CPU time at a final-state error, interpolated log-log between the two neighbouring rtols (``points`` in
    the order of ``RTOLS``) whose errors bracket it, the tightest such pair where the error is not monotone."""
    pts = [(e, c) for e, c in points if np.isfinite(e) and e > 0]
    for (e1, c1), (e0, c0) in reversed(list(zip(pts, pts[1:]))):  # from the tight end; e0 below e1 when monotone
        if e0 > e1:
            (e0, c0), (e1, c1) = (e1, c1), (e0, c0)
        if e0 <= target <= e1:
            w = (np.log(target) - np.log(e0)) / (np.log(e1) - np.log(e0)) if e1 > e0 else 0.0
            return float(np.exp(np.log(c0) + w * (np.log(c1) - np.log(c0))))
    return None


def study(repeats: int) -> list[str]:
    lines = []
    for name, (p, t_end) in SCENES.items():
        print(f"== {name}", flush=True)
        refs = [vd.simulate(p, t_end=t_end, y0=y0, t_eval=np.linspace(0, t_end, 20001), method="fehlberg8",
                            rtol=1e-14, atol=1e-16) for y0 in LAUNCHES]
        scale = np.max(np.abs(refs[0].y), axis=0)
        rows: dict[tuple[str, float], tuple[float, float, float]] = {}
        for rtol in RTOLS:
            times: dict[str, list[float]] = {m: [] for m in PAIRS}
            for _ in range(repeats):  # rounds interleaved: each round runs every pair from every launch
                for m in PAIRS:
                    times[m].append(sum(cpu(functools.partial(run, p, t_end, y0, m, rtol), 1) for y0 in LAUNCHES)
                                    / len(LAUNCHES))
            for m in PAIRS:
                e = [error(run(p, t_end, y0, m, rtol), ref, scale) for y0, ref in zip(LAUNCHES, refs)]
                steps = run(p, t_end, LAUNCHES[0], m, rtol).stats["steps"]
                c = statistics.median(times[m])
                rows[(m, rtol)] = (c, max(e), steps)
                print(f"   {m:9s} rtol {rtol:.0e}: {1e3 * c:7.2f} ms, error {max(e):.1e}, {steps} steps", flush=True)
        lines += [(f"### {name} ({t_end:g} s from rest; CPU: median over rounds of the mean over the 3 launches; "
                  "error: the worst launch's)"), "",
                  "| rtol | " + " | ".join(f"{m}: ms / error / steps" for m in PAIRS) + " | cheapest at <= dopri5's error |",
                  "|---|" + "---|" * (len(PAIRS) + 1)]
        for rtol in RTOLS:
            cells = [f"{1e3 * rows[(m, rtol)][0]:.2f} / {rows[(m, rtol)][1]:.1e} / {rows[(m, rtol)][2]}" for m in PAIRS]
            e_dp = rows[("dopri5", rtol)][1]
            ok = [m for m in PAIRS if np.isfinite(rows[(m, rtol)][1]) and rows[(m, rtol)][1] <= e_dp]
            best = min(ok, key=lambda m: rows[(m, rtol)][0]) if ok else "-"
            lines.append(f"| {rtol:.0e} | " + " | ".join(cells) + f" | {best} |")
        lines += ["", "At equal final-state error (CPU ms, interpolated log-log):", "",
                  "| error | " + " | ".join(PAIRS) + " |", "|---|" + "---|" * len(PAIRS)]
        for target in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
            vals = [at_error([(rows[(m, r)][1], rows[(m, r)][0]) for r in RTOLS], target) for m in PAIRS]
            if all(v is None for v in vals):
                continue
            lines.append(f"| {target:.0e} | " + " | ".join("-" if v is None else f"{1e3 * v:.2f}" for v in vals)
                         + " |")
        lines.append("")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--out", type=Path, default=Path("bench/results"), help="folder of auto_rule.md")
    args = ap.parse_args()
    body = study(args.repeats)
    args.out.mkdir(parents=True, exist_ok=True)
    head = provenance(COMMAND + (f" --repeats {args.repeats}" if args.repeats != 7 else ""))
    path = args.out / "auto_rule.md"
    path.write_text("\n".join([head, "", f"SUNDIALS: {vd._core.SUNDIALS_BUILD}", "", *body]))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
