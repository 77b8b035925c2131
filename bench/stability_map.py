"""Failure modes of the methods and formulations.

Run as ``.venv/bin/python bench/stability_map.py --out bench/results``. Writes ``stability_map.json`` and
``stability_map.md`` (tables) and ``stability_k0.png``:

1. contact stiffness k0 = 1e6..1e10 N/m, the striker launched towards the gap (2 s, two blows, rtol 1e-8):
   steps, rhs evaluations and CPU time of each method (explicit methods are held to h < ~3.3 / sqrt(k0/m2) in
   contact; implicit ones are not);
2. regularisation width epsilon = 1e-2..1e-7 m/s, no-impact scene (1 s): cost (stiffness ~ mu m1 g / (m1 eps))
   and bias against the switched solution;
3. fixed step h for the plain sign function, no-impact scene (1 s): error and the chatter at stick;
4. brief events: a 1-ms stick (coulomb_block(1e-3)) and a 1-nm, 20-us grazing contact (grazing(1e-9)), for each
   method and event location over rtol 1e-3..1e-12: found, missed, and whether the solver's own trajectory
   crosses (tests/reference/problems.hpp has the closed forms; the parameters are rebuilt here).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

import vibrodrill as vd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
from provenance import provenance

#: The command that makes this map's committed tables (scripts/regenerate.py runs it).
COMMAND = ".venv/bin/python bench/stability_map.py --out bench/results"


def cpu(fn: Any, repeats: int = 3) -> tuple[float, Any]:
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
        if best > 0.5:
            break
    return best, out


def k0_map() -> list[dict[str, Any]]:
    # The striker launched towards the gap (x2 = -0.06 m at rest), gap 0.025 m: two blows in 2 s at every k0, so
    # the cost compares like with like (an attractor state would change with k0, and with it the number of blows).
    rows = []
    for k0 in (1e6, 1e7, 1e8, 1e9, 1e10):
        p = vd.Params(k0=k0, gap=0.025)
        y0 = [0.0, -0.06, 0.0, 0.0]
        for m in ("bdf", "adams", "dopri5", "verner"):
            try:
                c, r = cpu(lambda p=p, y0=y0, m=m: vd.simulate(p, t_end=2.0, y0=y0, t_eval=[], method=m, rtol=1e-8,
                                                               atol=1e-10, max_steps=2_000_000))
                row = dict(k0=k0, method=m, cpu=c, steps=r.stats["steps"], rhs=r.stats["rhs_evals"],
                           events=len(r.events), status="ok")
            except Exception as e:
                row = dict(k0=k0, method=m, cpu=math.nan, steps=-1, rhs=-1, events=-1, status=type(e).__name__)
            rows.append(row)
            print(f"k0 {k0:.0e} {m:7s} {row['status']:12s} cpu {row['cpu'] * 1e3:8.2f} ms steps {row['steps']:>8}"
                  f" rhs {row['rhs']:>9}", flush=True)
    return rows


def epsilon_map() -> list[dict[str, Any]]:
    p = vd.Params(impact=False)
    y0 = vd.simulate(p, t_end=40.0, t_eval=[]).y_end
    exact = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method="dopri5", rtol=1e-13, atol=1e-15).y_end
    rows = []
    for eps in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7):
        for m in ("bdf", "dopri5"):
            try:
                c, r = cpu(lambda m=m, eps=eps: vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method=m,
                                                            friction="regularised", epsilon=eps, rtol=1e-8,
                                                            atol=1e-10, max_steps=3_000_000), 1)
                err = float(np.max(np.abs(np.asarray(r.y_end) - exact)))
                row = dict(epsilon=eps, method=m, cpu=c, steps=r.stats["steps"], rhs=r.stats["rhs_evals"],
                           error=err, status="ok")
            except Exception as e:
                row = dict(epsilon=eps, method=m, cpu=math.nan, steps=-1, rhs=-1, error=math.nan,
                           status=type(e).__name__)
            rows.append(row)
            print(f"eps {eps:.0e} {m:7s} {row['status']:12s} cpu {row['cpu'] * 1e3:8.2f} ms steps {row['steps']:>8}"
                  f" error {row['error']:.2e}", flush=True)
    return rows


def fixed_step_map() -> list[dict[str, Any]]:
    p = vd.Params(impact=False)
    y0 = vd.simulate(p, t_end=40.0, t_eval=[]).y_end
    exact = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method="dopri5", rtol=1e-13, atol=1e-15)
    t_stick = exact.events.of_kind("stick")
    t_slip = exact.events.of_kind("slip")
    rows = []
    for h in (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5):
        t = np.arange(0.0, 1.0, 1e-5)
        try:
            r = vd.simulate(p, t_end=1.0, y0=y0, t_eval=t, method="dopri5", friction="sign", fixed_step=h)
            u = r.y[:, 2] + p.v
            # chatter: the largest |x'| inside the exact stick intervals (away from their ends by 1 ms)
            mask = np.zeros_like(t, dtype=bool)
            for a in t_stick:
                b = t_slip[t_slip > a][0] if np.any(t_slip > a) else 1.0
                mask |= (t > a + 1e-3) & (t < b - 1e-3)
            chatter = float(np.max(np.abs(u[mask]))) if mask.any() else math.nan
            err = float(np.max(np.abs(np.asarray(r.y_end) - exact.y_end)))
            row = dict(h=h, error=err, chatter=chatter, sign_changes=int(np.count_nonzero(np.diff(np.sign(u)))),
                       status="ok" if np.all(np.isfinite(r.y_end)) else "non-finite")
        except Exception as e:
            row = dict(h=h, error=math.nan, chatter=math.nan, sign_changes=-1, status=type(e).__name__)
        rows.append(row)
        print(f"h {h:.0e} {row['status']:10s} error {row['error']:.2e} chatter {row['chatter']:.2e} m/s "
              f"sign changes of x' {row['sign_changes']}", flush=True)
    return rows


def coulomb_1ms() -> tuple[vd.Params, float, float, float]:
    m1, k1, mu, g = 1.0, 100.0, 0.5, 9.81
    fs, w = mu * m1 * g, math.sqrt(k1 / m1)
    vmax = fs * w / k1
    lo, hi = 1e-9 * vmax, vmax * (1 - 1e-15)
    for _ in range(200):  # stick duration (fs/k1) cos(w t1) / v = 1 ms, as problems.hpp
        v = 0.5 * (lo + hi)
        s = v / vmax
        if (fs / k1) * math.sqrt(1 - s * s) / v > 1e-3:
            lo = v
        else:
            hi = v
    v = 0.5 * (lo + hi)
    t_stop = math.asin(v / vmax) / w
    p = vd.Params(m1=m1, k1=k1, k2=1e-9, m2=1.0, c2=0.0, mu=mu, g=g, v_cr=1e9, v=v, impact=False)
    return p, t_stop, 0.9 * (t_stop + 2 * math.pi / w), v


def grazing_1nm() -> tuple[vd.Params, list[float], float, float]:
    x_amp, depth = 0.05, 1e-9
    p = vd.Params(v=1e-12, mu=50.0, c2=0.0, k2=35156.0, m2=100.0, gap=x_amp - depth)
    t_peak = math.pi / math.sqrt(p.k2 / p.m2)
    return p, [0.0, -x_amp, -p.v, 0.0], t_peak, 1.5 * t_peak


def brief_events() -> list[dict[str, Any]]:
    rows = []
    pc, t_stop, t_end_c, v = coulomb_1ms()
    pg, y0g, t_peak, t_end_g = grazing_1nm()
    variants = [("bdf", "roots", True), ("bdf", "roots", False), ("adams", "roots", True),
                ("dopri5", "roots", True), ("dopri5", "roots", False), ("verner", "roots", True),
                ("dopri5", "step_end", False)]
    for scene in ("stick_1ms", "grazing_1nm"):
        for m, where, grazing in variants:
            for rtol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
                kw = dict(method=m, rtol=rtol, event_location=where)
                if where == "roots":
                    kw["detect_grazing"] = grazing
                if scene == "stick_1ms":
                    t = np.arange(t_stop - 0.02, t_stop + 0.02, 1e-6)
                    r = vd.simulate(pc, t_end=t_end_c, t_eval=t, atol=1e-6 * rtol, **kw)
                    found = len(r.events.of_kind("stick")) > 0
                    crosses = bool(np.min(r.y[:, 2] + v) <= 0.0)
                else:
                    t = np.arange(t_peak - 0.01, t_peak + 0.01, 1e-6)
                    r = vd.simulate(pg, t_end=t_end_g, y0=y0g, t_eval=t, atol=1e-14, **kw)
                    found = len(r.events.of_kind("contact_on")) > 0
                    crosses = bool(np.max(r.y[:, 1]) > pg.gap)
                name = f"{m}/{where}" + ("" if where != "roots" else ("" if grazing else " (no extremum guards)"))
                rows.append(dict(scene=scene, variant=name, rtol=rtol, found=found, trajectory_crosses=crosses))
    return rows


def tables(res: dict[str, Any]) -> str:
    out = [res["provenance"], ""] if "provenance" in res else []
    out += ["### Contact stiffness (striker launched at the gap, 2 s, two blows, rtol 1e-8): steps / CPU ms / events\n",
           "| k0 [N/m] | " + " | ".join(("bdf", "adams", "dopri5", "verner")) + " |", "|---|---|---|---|---|"]
    for k0 in sorted({r["k0"] for r in res["k0"]}):
        cells = []
        for m in ("bdf", "adams", "dopri5", "verner"):
            r = next(r for r in res["k0"] if r["k0"] == k0 and r["method"] == m)
            cells.append(f"{r['steps']} / {r['cpu'] * 1e3:.1f} / {r['events']}" if r["status"] == "ok" else r["status"])
        out.append(f"| {k0:.0e} | " + " | ".join(cells) + " |")
    out += ["", "### Regularisation width (no-impact scene, 1 s, rtol 1e-8): steps / CPU ms / max state error\n",
            "| epsilon [m/s] | bdf | dopri5 |", "|---|---|---|"]
    for eps in sorted({r["epsilon"] for r in res["epsilon"]}, reverse=True):
        cells = []
        for m in ("bdf", "dopri5"):
            r = next(r for r in res["epsilon"] if r["epsilon"] == eps and r["method"] == m)
            cells.append(f"{r['steps']} / {r['cpu'] * 1e3:.1f} / {r['error']:.1e}" if r["status"] == "ok"
                         else r["status"])
        out.append(f"| {eps:.0e} | " + " | ".join(cells) + " |")
    out += ["", "### Fixed step, plain sign function (no-impact scene, 1 s, dopri5)\n",
            "| h [s] | max state error | chatter max abs(x') in stick [m/s] | sign changes of x' |", "|---|---|---|---|"]
    for r in res["fixed_step"]:
        out.append(f"| {r['h']:.0e} | {r['error']:.1e} | {r['chatter']:.1e} | {r['sign_changes']} |"
                   if r["status"] == "ok" else f"| {r['h']:.0e} | {r['status']} | | |")
    out += ["", "### Brief events: found / trajectory crosses, per rtol 1e-3 ... 1e-12\n"]
    for scene in ("stick_1ms", "grazing_1nm"):
        rs = [r for r in res["brief"] if r["scene"] == scene]
        rtols = sorted({r["rtol"] for r in rs}, reverse=True)
        out.append(f"{scene}: F = found, m = missed although the solver's own trajectory crosses, "
                   "- = not found and the trajectory does not cross\n")
        out.append("| variant | " + " | ".join(f"{x:.0e}" for x in rtols) + " |")
        out.append("|---|" + "---|" * len(rtols))
        for v in dict.fromkeys(r["variant"] for r in rs):
            cells = []
            for x in rtols:
                r = next(r for r in rs if r["variant"] == v and r["rtol"] == x)
                cells.append("F" if r["found"] else ("m" if r["trajectory_crosses"] else "-"))
            out.append(f"| {v} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def chart(res: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for m, st in (("bdf", "ko-"), ("adams", "bs-"), ("dopri5", "^-"), ("verner", "v-")):
        rs = [r for r in res["k0"] if r["method"] == m and r["status"] == "ok"]
        axes[0].plot([r["k0"] for r in rs], [r["steps"] for r in rs], st, label=m)  # steps over the 2 s
        axes[1].plot([r["k0"] for r in rs], [r["cpu"] for r in rs], st, label=m)
    for ax, lab in zip(axes, ("steps in 2 s", "CPU time [s]")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("contact stiffness k0 [N/m]")
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=8)
    fig.suptitle("Two blows in 2 s (striker launched at the gap), rtol 1e-8: cost against contact stiffness")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results")
    ap.add_argument("--table-only", action="store_true", help="rewrite the tables and chart from the JSON")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    if a.table_only:
        res = json.loads((a.out / "stability_map.json").read_text())
        (a.out / "stability_map.md").write_text(tables(res))
        chart(res, a.out / "stability_k0.png")
        print(tables(res))
        return 0
    res = {"k0": k0_map(), "epsilon": epsilon_map(), "fixed_step": fixed_step_map(), "brief": brief_events(),
           "provenance": provenance(COMMAND)}
    (a.out / "stability_map.json").write_text(json.dumps(res, indent=1, default=float))
    md = tables(res)
    (a.out / "stability_map.md").write_text(md)
    chart(res, a.out / "stability_k0.png")
    print(md)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
