"""Debian's -O0 SUNDIALS against its source package built at -O2, side by side on one binary (not a test).

Run as ``.venv/bin/python bench/sundials_build.py [--rounds 5]`` with an extension built against the Debian-source
build (``scripts/build_sundials.sh``; ``settings["sundials_build"]`` says ``debian-source ...``). The same binary
runs on both libraries: a child process with ``LD_LIBRARY_PATH`` at the system's library folder loads Debian's
-O0 build under it (same version, same soname). Each round runs one child per library, in alternating order, so
that the load of the shared machine falls on both alike; a child times every case (``time.process_time``, best of
``--repeats``). The table gives the median over rounds and the ratios. Every case must give bitwise the same run
(final state, event times, counters) in every configuration; the script stops if not.

The cases: 60 s of the paper's case from rest, with and without impact, rtol 1e-8, atol 1e-10, events only,
for each method. (docs/performance.md, section 13, has the table, and the one measured at 8498b83 with the
project's recompiled kernels on and off, since removed.)
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import vibrodrill as vd
from vibrodrill import _core

METHODS = ("dopri5", "verner", "adams", "bdf")
SCENES = {"impact": True, "no_impact": False}
T_END, RTOL, ATOL = 60.0, 1e-8, 1e-10


def system_library_dir() -> str:
    """The folder of Debian's libsundials_arkode (the -O0 build)."""
    out = subprocess.run(["dpkg", "-L", "libsundials-arkode5"], capture_output=True, text=True, check=True)
    return next(str(Path(f).parent) for f in out.stdout.split() if Path(f).name.startswith("libsundials_arkode.so"))


def child(repeats: int) -> None:
    """Time every case in this process; print one JSON line: the build, and per case the best time and a digest."""
    results = {}
    for scene, impact in SCENES.items():
        p = vd.Params(impact=impact)
        for method in METHODS:
            o = vd.SolverOptions(method=method, rtol=RTOL, atol=ATOL).to_core()
            best = float("inf")
            for _ in range(repeats):
                t0 = time.process_time()
                sol = _core.simulate(p.to_core(), o, T_END, [0.0] * 4, np.empty(0))
                best = min(best, time.process_time() - t0)
            h = hashlib.sha256(np.asarray(sol.y_end).tobytes() + np.asarray(sol.event_t).tobytes())
            stats = dict(sol.stats)
            h.update(json.dumps({k: v for k, v in stats.items() if not k.startswith("time_")}).encode())
            results[f"{method}/{scene}"] = {
                "seconds": best, "digest": h.hexdigest(), "steps": stats["steps"], "rhs": stats["rhs_evals"],
                "roots": stats["root_evals"], "error_test_failures": stats["error_test_failures"]}
    print(json.dumps({"build": _core.SUNDIALS_BUILD, "results": results}))


def run_child(env: dict[str, str], repeats: int) -> dict:
    out = subprocess.run([sys.executable, __file__, "--child", "--repeats", str(repeats)], env=env, check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout.splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        child(a.repeats)
        return
    if not _core.SUNDIALS_BUILD.startswith("debian-source "):
        sys.exit(f"this extension runs {_core.SUNDIALS_BUILD!r}: build it against scripts/build_sundials.sh's")
    envs = {"O0": {**os.environ, "LD_LIBRARY_PATH": system_library_dir()},
            "O2": {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}}
    times: dict[str, dict[str, list[float]]] = {"O0": {}, "O2": {}}
    first: dict[str, dict] = {}
    for r in range(a.rounds):
        for lib in (("O0", "O2") if r % 2 == 0 else ("O2", "O0")):
            out = run_child(envs[lib], a.repeats)
            assert out["build"].startswith("system " if lib == "O0" else "debian-source "), out["build"]
            for case, res in out["results"].items():
                times[lib].setdefault(case, []).append(res["seconds"])
                ref = first.setdefault(case, res)
                if res["digest"] != ref["digest"]:
                    sys.exit(f"{case}: the {lib} run differs from the first one: not bitwise equal")
    print(f"{a.rounds} rounds, best of {a.repeats}; median [ms]; SUNDIALS: {_core.SUNDIALS_BUILD} against "
          f"system (Debian's -O0); every configuration bitwise the same run")
    print("| method | scene | steps | rhs | roots | err. fails | -O0 [ms] | -O2 [ms] | -O0 / -O2 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for method in METHODS:
        for scene in SCENES:
            key = f"{method}/{scene}"
            o0, o2 = (statistics.median(times[lib][key]) * 1e3 for lib in ("O0", "O2"))
            s = first[key]
            print(f"| {method} | {scene} | {s['steps']} | {s['rhs']} | {s['roots']} | {s['error_test_failures']} | "
                  f"{o0:.1f} | {o2:.1f} | {o0 / o2:.2f} |")

if __name__ == "__main__":
    main()
