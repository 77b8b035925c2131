"""vibrodrill against the Python baselines, side by side (a benchmark, not a test).

Run as ``.venv/bin/python bench/baselines.py --out bench/results`` (about a minute); it prints the table and
writes ``baselines.csv`` and ``baselines.md`` to ``--out``.

The case: 60 s of the paper's case from rest (``vd.Params()``, ``y0 = 0``), with impact and without, rtol 1e-8
and atol 1e-10 for every run, events only (``t_eval=[]``) unless said. The runs:

* ``vibrodrill default``: ``vd.simulate(p, t_end=60, t_eval=[])`` (method ``"auto"``);
* ``vibrodrill default, 1-ms samples``: the same with the default ``t_eval`` (60 001 samples);
* ``scipy LSODA (event-driven)``: ``tests/reference/scipy_model.py``, each smooth piece by ``solve_ivp``;
* ``CVODE from Python (pycvodes, Adams)``: ``tests/reference/cvode_model.py``, the same hybrid logic with each
  piece by CVODE through pycvodes, a Python right-hand side (left out, with a message, where pycvodes is not
  installed: ``PYCVODES_NO_LAPACK=1 PYCVODES_NO_KLU=1 pip install -e ".[bench]"``).
* ``diffrax peer (dopri5, compiled)``: ``bench/peer_diffrax.py``, the model in diffrax with the pieces, guards
  and mode switches in one ``jax.jit`` loop (left out, with a message, where jax and diffrax are not installed:
  ``pip install ".[peer]"`` in a venv of its own). Its compile is done before the rounds and printed apart; its
  right-hand-side count is the Dormand-Prince count per attempted step (6, FSAL), as diffrax does not count them.
  ``--peer-sweep N`` adds ``peer_diffrax.sweep``: an N-point m2 sweep, ``vd.sweep`` on 2 workers against the
  peer as a loop over two XLA host devices and as vmap.

CPU time is ``time.process_time``, best of ``--repeats``; the runs are timed in rounds (each run once per round,
all in this process), so that load from other users of the machine, which drifts over minutes, falls on all of
them alike. Accuracy against a tight reference (Dormand-Prince at rtol 1e-14, checked against Adams at 1e-14,
as the work-precision study): the event count and whether the sequence of event kinds is the reference's, the
final-state error (per component, relative to its amplitude over the run), and the event-time and state error
over a check window: the whole run without impact; on the impact scene the first 26 s (the first contact is at
24.3 s, and the impact motion is irregular: errors grow like e^(1.4 t), so at rtol 1e-8 no solution stays within
1e-6 s of the reference much past 27 s, and past about 35 s even the two references part).

The timed runs of the baselines are checked against vibrodrill (``check``) before the table is written: the
reference's event sequence, and event times within 1e-6 s of it, over the check window on both scenes (and the
whole sequence without impact); a failure stops the script.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import work_precision as wp  # also puts tests/ on sys.path and counts solve_ivp's evaluations
from reference import cvode_model, hybrid_model, scipy_model

import vibrodrill as vd

try:
    import peer_diffrax
except ImportError:  # the peer extra (jax, diffrax) is not installed
    peer_diffrax = None

T_END = 60.0  # [s]
RTOL, ATOL = 1e-8, 1e-10
REF = dict(method="dopri5", rtol=1e-14, atol=1e-16)  # the work-precision study's reference
REF_CHECK = dict(method="adams", rtol=1e-14, atol=1e-16)
SCENES = {"no_impact": (vd.Params(impact=False), T_END), "impact": (vd.Params(), 26.0)}  # (params, check window)
EVENT_TIME_TOL = 1e-6  # [s], the check's bound on event-time differences inside the window

DEFAULT = "vibrodrill default"
SAMPLED = "vibrodrill default, 1-ms samples"
LSODA = "scipy LSODA (event-driven)"
CVODE = wp.CVODE_FROM_PYTHON
PEER = "diffrax peer (dopri5, compiled)"


def log(msg: str) -> None:
    print(msg, flush=True)


@dataclass
class Run:
    """One row of the table: the timed run, a run that samples one time, and what the timed run answered."""

    name: str
    timed: Callable[[], wp.Outcome]
    # an untimed run with one sample: the state then [s], and counters the Outcome does not carry
    state_at: Callable[[float], tuple[np.ndarray, dict[str, int]]]
    cpu: float = math.inf
    outcome: wp.Outcome | None = None


def vd_outcome(r: vd.Result) -> wp.Outcome:
    return wp.Outcome(y_end=np.asarray(r.y_end, dtype=float), event_t=np.asarray(r.events.t),
                      event_kind=[str(k) for k in r.events.kind], t=r.t, v1=r.v1, stick=None, stick_time=None,
                      rhs_evals=int(r.stats["rhs_evals"]), steps=int(r.stats["steps"]))


def runs(p: vd.Params) -> list[Run]:
    """The rows for one scene; the Python baselines through the work-precision study's runners (which count
    their right-hand sides)."""
    wp.HORIZON["t_end"] = T_END
    y0 = np.zeros(4)

    def vd_at(t: float) -> tuple[np.ndarray, dict[str, int]]:
        r = vd.simulate(p, t_end=T_END, t_eval=[t], rtol=RTOL, atol=ATOL)
        return np.asarray(r.y[0]), {"root_evals": int(r.stats["root_evals"])}

    def lsoda_at(t: float) -> tuple[np.ndarray, dict[str, int]]:
        r = scipy_model.simulate_scipy(p, T_END, t_eval=[t], method="LSODA", rtol=RTOL, atol=ATOL)
        return r["y"][0], {"segments": r["segments"]}

    def cvode_at(t: float) -> tuple[np.ndarray, dict[str, int]]:
        r = cvode_model.simulate_cvode(p, T_END, t_eval=[t], rtol=RTOL, atol=ATOL)
        return r["y"][0], {k: r[k] for k in ("root_evals", "segments", "cvode_runs", "wrong_direction_roots")}

    out = [
        Run(DEFAULT, lambda: vd_outcome(vd.simulate(p, t_end=T_END, t_eval=[], rtol=RTOL, atol=ATOL)), vd_at),
        Run(SAMPLED, lambda: vd_outcome(vd.simulate(p, t_end=T_END, rtol=RTOL, atol=ATOL)), vd_at),
        Run(LSODA, lambda: wp.scipy_runner("LSODA")(p, y0, RTOL, None), lsoda_at),
    ]
    if cvode_model.available():
        out.append(Run(CVODE, lambda: wp.cvode_runner()(p, y0, RTOL, None), cvode_at))
    if peer_diffrax is not None:
        out.append(peer_run(p))
    return out


def peer_run(p: vd.Params) -> Run:
    """The diffrax peer's row: compiled here (its compile time printed apart), then timed like the others."""
    import jax

    q = jax.numpy.asarray(peer_diffrax.param_vector(p))
    t0 = time.perf_counter()
    compiled = jax.jit(peer_diffrax.make_peer(p.impact, T_END, RTOL, ATOL)).lower(q).compile()
    log(f"   {PEER}: compiled in {time.perf_counter() - t0:.1f} s (wall; not in its timed runs)")

    def timed() -> wp.Outcome:
        r = peer_diffrax.result(jax.block_until_ready(compiled(q)))
        return wp.Outcome(y_end=r.y_end, event_t=r.event_t, event_kind=r.event_kind, t=np.empty(0), v1=np.empty(0),
                          stick=None, stick_time=None, rhs_evals=6 * (r.steps + r.rejected), steps=r.steps)

    def at(t: float) -> tuple[np.ndarray, dict[str, int]]:  # the run stopped at t: its end state
        f = jax.jit(peer_diffrax.make_peer(p.impact, t, RTOL, ATOL))
        r = peer_diffrax.result(f(q))
        return r.y_end, {"segments": r.pieces}

    return Run(PEER, timed, at)


# ---------------------------------------------------------------------------------------------------------------
# Reference, accuracy and the check


@dataclass
class Reference:
    outcome: wp.Outcome
    scale: np.ndarray  # amplitude of each component over the run
    window: float  # end of the check window [s]
    state_at_window: np.ndarray
    disagreement: dict[str, float]  # the reference against its check, in the table's metrics


def reference(p: vd.Params, window: float) -> Reference:
    a = vd.simulate(p, t_end=T_END, t_eval=np.linspace(0.0, T_END, 60001), **REF)
    b = vd.simulate(p, t_end=T_END, t_eval=[window], **REF_CHECK)
    at = np.asarray(vd.simulate(p, t_end=T_END, t_eval=[window], **REF).y[0])
    ref = Reference(vd_outcome(a), np.max(np.abs(a.y), axis=0), window, at, {})
    ref.disagreement = accuracy(ref, vd_outcome(b), np.asarray(b.y[0]))
    return ref


def accuracy(ref: Reference, o: wp.Outcome, at_window: np.ndarray) -> dict[str, Any]:
    """Events, sequence, final-state error, and the event-time and state errors over the check window."""
    rk, ok = ref.outcome.event_kind, o.event_kind
    k = next((i for i, (a, b) in enumerate(zip(ok, rk)) if a != b), min(len(ok), len(rk)))
    rt, ot = ref.outcome.event_t, o.event_t
    seq = "same" if ok == rk else f"differs from #{k} (t = {rt[k] if k < len(rt) else ot[k]:.3f} s)"
    in_window = rt[:k] <= ref.window
    n_window = int(np.count_nonzero(rt <= ref.window))
    window_same = k >= n_window and int(np.count_nonzero(ot <= ref.window)) == n_window
    return {
        "events": len(ok),
        "events_ref": len(rk),
        "sequence": seq,
        "final_state": float(np.max(np.abs(o.y_end - ref.outcome.y_end) / ref.scale)),
        "window_s": ref.window,
        "window_events": n_window,
        "window_same_sequence": window_same,
        "window_event_time": float(np.max(np.abs(ot[:k][in_window] - rt[:k][in_window]))) if in_window.any() else 0.0,
        "window_state": float(np.max(np.abs(at_window - ref.state_at_window) / ref.scale)),
    }


def check(scene: str, ref: Reference, rows: list[dict[str, Any]]) -> None:
    """The baselines (and the compiled peer) against vibrodrill: the reference's event sequence over the check window (and over
    the whole run without impact), event times within EVENT_TIME_TOL there. Raises SystemExit on a failure."""
    for r in rows:
        if r["run"] not in (LSODA, CVODE, PEER):
            continue
        bad = []
        if not r["window_same_sequence"]:
            bad.append("event sequence in the window")
        tol = peer_diffrax.EVENT_TIME_TOL if r["run"] == PEER else EVENT_TIME_TOL  # its own bound, with the reason
        if r["window_event_time"] > tol:
            bad.append(f"event times off by {r['window_event_time']:.1e} s > {tol:g} s")
        if scene == "no_impact" and r["sequence"] != "same":
            bad.append(f"event sequence {r['sequence']}")
        verdict = "ok" if not bad else "FAIL: " + "; ".join(bad)
        log(f"   check {r['run']}: {r['window_events']} events up to {ref.window:g} s, times within "
            f"{r['window_event_time']:.1e} s of the reference: {verdict}")
        if bad:
            raise SystemExit(f"{r['run']} disagrees with vibrodrill on {scene}: {verdict}")


# ---------------------------------------------------------------------------------------------------------------
# Where the Python baselines' time goes


def callback_costs(p: vd.Params, n: int = 20000) -> dict[str, float]:
    """CPU time [s] of one call of each Python callback, as the integrators call them, in forward slip (best of
    3 loops of n calls; the measurement takes the best over its rounds too): the vector field as solve_ivp calls it, and CVODE's right-hand side and root function
    (pycvodes' in-place form); with pycvodes, also what one CVODE run costs beyond its callbacks (the set-up
    and tear-down paid at every event: a run over 1e-12 s, less its callbacks)."""
    hp = hybrid_model.Params(p)
    gs = hybrid_model.guards(hp, hybrid_model.FWD, False)
    fns = [g.function() for g in gs]

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return hybrid_model.vector_field(t, y, hp, hybrid_model.FWD, False)

    rhs, roots = cvode_model.cvode_callbacks(fun, fns)
    y, out, g = np.array([0.01, 0.02, 0.3, 0.1]), np.empty(4), np.empty(len(fns))

    def per_call(call: Callable[[], Any], calls: int = n) -> float:
        best = math.inf
        for _ in range(3):
            t0 = time.process_time()
            for _ in range(calls):
                call()
            best = min(best, (time.process_time() - t0) / calls)
        return best

    cost = {"vector_field": per_call(lambda: fun(0.0, y)), "cvode_rhs": per_call(lambda: rhs(0.0, y, out)),
            "cvode_roots": per_call(lambda: roots(0.0, y, g)), "guards": len(fns), "cvode_run": math.nan}
    if cvode_model.available():
        info: dict[str, Any] = {}

        def tiny_run() -> None:
            info.update(cvode_model.pycvodes.integrate_adaptive(
                rhs, None, y, 0.0, 1e-12, ATOL, RTOL, method="adams", iter_type="functional", roots=roots,
                nroots=len(fns), return_on_root=True)[2])

        run = per_call(tiny_run, n // 10)
        cost["cvode_run"] = run - info["nfev"] * cost["cvode_rhs"] - info["n_root_evals"] * cost["cvode_roots"]
    return cost


def callback_share(row: dict[str, Any], cost: dict[str, float]) -> float:
    """Estimated CPU time [s] of the run spent in its Python callbacks (NaN for vibrodrill's runs): CVODE's
    right-hand sides and root evaluations; for LSODA its right-hand sides only (solve_ivp's event evaluations are
    not counted), a lower bound."""
    if row["run"] == CVODE:
        return row["rhs_evals"] * cost["cvode_rhs"] + row["root_evals"] * cost["cvode_roots"]
    if row["run"] == LSODA:
        return row["rhs_evals"] * cost["vector_field"]
    return math.nan


# ---------------------------------------------------------------------------------------------------------------
# The measurement


def measure(repeats: int) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    for scene, (p, window) in SCENES.items():
        log(f"== {scene}: 60 s of the paper case from rest, rtol {RTOL:g}, atol {ATOL:g}")
        ref = reference(p, window)
        d = ref.disagreement
        log(f"   reference ({REF['method']}, rtol {REF['rtol']:g}): {len(ref.outcome.event_kind)} events; "
            f"against {REF_CHECK['method']} at rtol {REF_CHECK['rtol']:g}: sequence {d['sequence']}, final state "
            f"{d['final_state']:.1e}, up to {window:g} s: event times {d['window_event_time']:.1e} s, state "
            f"{d['window_state']:.1e}")
        scene_runs = runs(p)
        cost: dict[str, float] = {}
        for _ in range(repeats):  # rounds: every run, and the callbacks' costs, once per round
            for run in scene_runs:
                t0 = time.process_time()
                run.outcome = run.timed()
                run.cpu = min(run.cpu, time.process_time() - t0)
            cost = {k: min(v, cost.get(k, math.inf)) for k, v in callback_costs(p).items()}
        by_name = {r.name: r for r in scene_runs}
        log(f"   one Python callback: vector field {cost['vector_field'] * 1e6:.2f} us, CVODE rhs "
            f"{cost['cvode_rhs'] * 1e6:.2f} us, CVODE roots ({cost['guards']} guards) {cost['cvode_roots'] * 1e6:.2f} "
            f"us; one CVODE run beyond its callbacks {cost['cvode_run'] * 1e6:.1f} us")
        scene_rows = []
        for run in scene_runs:
            assert run.outcome is not None
            row = {"scene": scene, "run": run.name, "cpu_s": run.cpu, "rhs_evals": run.outcome.rhs_evals,
                   "steps": run.outcome.steps}
            at, counters = run.state_at(window)
            row.update(accuracy(ref, run.outcome, np.asarray(at, dtype=float)))
            row.update(counters)
            for base, key in ((LSODA, "speedup_vs_lsoda"), (CVODE, "speedup_vs_cvode_from_python")):
                row[key] = by_name[base].cpu / run.cpu if base in by_name else math.nan
            row["ref_disagreement_final_state"] = d["final_state"]
            row["python_callbacks_s"] = callback_share(row, cost)
            row.update({f"cost_{k}_s": v for k, v in cost.items() if k != "guards"})
            scene_rows.append(row)
            log(f"   {run.name:38s} cpu {run.cpu * 1e3:8.1f} ms  x LSODA {row['speedup_vs_lsoda']:6.1f}  "
                f"x CVODE-Py {row['speedup_vs_cvode_from_python']:6.1f}  events {row['events']:4d} "
                f"({row['sequence']})  final {row['final_state']:.1e}  window: events {row['window_event_time']:.1e}"
                f" s, state {row['window_state']:.1e}  rhs {row['rhs_evals']}  in Python callbacks {_share(row)}")
        check(scene, ref, scene_rows)
        rows += scene_rows
    return rows


# ---------------------------------------------------------------------------------------------------------------
# Output


def versions() -> dict[str, str]:
    import scipy

    v = {"vibrodrill": vd.__version__, "numpy": np.__version__, "scipy": scipy.__version__}
    if cvode_model.available():
        v["pycvodes"] = cvode_model.pycvodes.__version__
        v["pycvodes SUNDIALS"] = ".".join(str(x) for x in cvode_model.pycvodes.sundials_version)
    return v


def table_md(rows: list[dict[str, Any]], info: dict[str, Any]) -> str:
    out = [f"Measured {info['date']} on {info['machine']['cpu']} ({info['machine']['cores']} cores; load average "
           f"{info['load_before']:.2f} before, {info['load_after']:.2f} after), Python {info['machine']['python']}, "
           + ", ".join(f"{k} {v}" for k, v in info["versions"].items())
           + f". CPU time (process time) best of {info['repeats']}, in rounds, one process.", ""]
    for scene in SCENES:
        rs = [r for r in rows if r["scene"] == scene]
        w = rs[0]["window_s"]
        out.append(f"**{scene.replace('_', ' ')}** (60 s from rest; reference {rs[0]['events_ref']} events; check "
                   f"window {w:g} s, {rs[0]['window_events']} events; the two references part by "
                   f"{rs[0]['ref_disagreement_final_state']:.0e} in the final state)")
        out.append("")
        out.append("| run | CPU [ms] | LSODA / run | CVODE-Py / run | events (sequence) | final-state error "
                   f"| event times to {w:g} s [s] | state at {w:g} s | rhs evaluations | in Python callbacks |")
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            seq = "same" if r["sequence"] == "same" else r["sequence"]
            out.append(f"| {r['run']} | {r['cpu_s'] * 1e3:.1f} | {_x(r['speedup_vs_lsoda'])} | "
                       f"{_x(r['speedup_vs_cvode_from_python'])} | {r['events']} ({seq}) | {r['final_state']:.1e} | "
                       f"{r['window_event_time']:.1e} | {r['window_state']:.1e} | {r['rhs_evals']} | "
                       f"{_share(r)} |")
        sampled = {r["run"]: r["cpu_s"] for r in rs}
        if DEFAULT in sampled and SAMPLED in sampled:
            extra = sampled[SAMPLED] / sampled[DEFAULT] - 1
            out.append("")
            out.append(f"The 60 001 default samples add {extra * 100:.0f} % to the events-only run "
                       f"({(sampled[SAMPLED] - sampled[DEFAULT]) / 60001 * 1e9:.0f} ns a sample).")
        out += [f"- {line}" for line in where_time_goes(rs)]
        out.append("")
    return "\n".join(out)


def where_time_goes(rs: list[dict[str, Any]]) -> list[str]:
    """One line per Python baseline: its steps and pieces, its callbacks' share, and what is left."""
    lines = []
    for r in rs:
        cpu, cb = r["cpu_s"], r["python_callbacks_s"]
        if r["run"] == LSODA:
            lines.append(f"{LSODA}: {r['steps']} steps in {r['segments']} solve_ivp calls (one per piece); its "
                         f"right-hand sides at {r['cost_vector_field_s'] * 1e6:.2f} us take at least "
                         f"{cb * 1e3:.0f} ms; the rest, {(cpu - cb) / r['steps'] * 1e6:.0f} us a step, is solve_ivp's "
                         f"step loop in Python (its LSODA wrapper, the event functions on every step, a dense "
                         f"output per step)")
        elif r["run"] == CVODE:
            setup = r["cvode_runs"] * r["cost_cvode_run_s"]
            lines.append(f"{CVODE}: {r['steps']} steps in {r['cvode_runs']} CVODE runs (one per piece); the Python "
                         f"callbacks ({r['rhs_evals']} right-hand sides at {r['cost_cvode_rhs_s'] * 1e6:.2f} us, "
                         f"{r['root_evals']} root evaluations at {r['cost_cvode_roots_s'] * 1e6:.2f} us) take "
                         f"{cb * 1e3:.0f} ms, a fresh CVODE at every piece {setup * 1e3:.0f} ms "
                         f"({r['cost_cvode_run_s'] * 1e6:.0f} us each); the rest, {(cpu - cb - setup) * 1e3:.0f} ms, is "
                         f"pycvodes' way into each callback (numpy views of its arguments) and its record of every "
                         f"step, CVODE's own stepping (Debian's -O0 build) and the hybrid loop in Python")
    return lines


def _share(r: dict[str, Any]) -> str:
    c = r["python_callbacks_s"]
    if not math.isfinite(c):
        return "-"
    bound = ">= " if r["run"] == LSODA else ""
    return f"{bound}{c * 1e3:.0f} ms ({bound}{c / r['cpu_s'] * 100:.0f} %)"


def _x(v: float) -> str:
    return "-" if not math.isfinite(v) else (f"{v:.1f}x" if v < 100 else f"{v:.0f}x")


def write(out: Path, rows: list[dict[str, Any]], md: str) -> None:
    cols = ["scene", "run", "cpu_s", "speedup_vs_lsoda", "speedup_vs_cvode_from_python", "events", "events_ref",
            "sequence", "final_state", "window_s", "window_events", "window_same_sequence", "window_event_time",
            "window_state", "rhs_evals", "steps", "root_evals", "segments", "cvode_runs", "wrong_direction_roots",
            "python_callbacks_s", "cost_vector_field_s", "cost_cvode_rhs_s", "cost_cvode_roots_s", "cost_cvode_run_s",
            "ref_disagreement_final_state"]
    with open(out / "baselines.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (out / "baselines.md").write_text(md + "\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=wp.ROOT / "bench" / "results")
    ap.add_argument("--repeats", type=int, default=5, help="timing rounds (best of)")
    ap.add_argument("--peer-sweep", type=int, default=0, help="points of the peer's m2 sweep (even; 0: none)")
    a = ap.parse_args(argv)
    if a.repeats < 1:
        raise ValueError(f"--repeats = {a.repeats} is out of range: must be >= 1")
    if peer_diffrax is None:
        if a.peer_sweep:
            raise SystemExit(f"--peer-sweep = {a.peer_sweep} needs the peer extra: pip install '.[peer]'")
        log("(no row for the diffrax peer: jax and diffrax are not installed; pip install '.[peer]')")
    else:
        peer_diffrax.check_points("--peer-sweep", a.peer_sweep)
    a.out.mkdir(parents=True, exist_ok=True)
    if not cvode_model.available():
        log(f"(no row for {CVODE}: pycvodes is not installed; {cvode_model.INSTALL_HINT})")
    info: dict[str, Any] = {"date": datetime.date.today().isoformat(), "machine": wp.machine(),
                            "versions": versions(), "repeats": a.repeats, "load_before": os.getloadavg()[0]}
    rows = measure(a.repeats)
    info["load_after"] = os.getloadavg()[0]
    md = table_md(rows, info)
    if a.peer_sweep:
        sw = peer_diffrax.sweep(vd, a.peer_sweep, a.repeats, "dopri5")
        md += (f"\n\n{sw['points']}-point m2 sweep (no impact, v_cr = 3 m/s), wall time, median of {a.repeats}: "
               f"the peer's time over `vd.sweep`'s on 2 workers: {sw['loop_s'] / sw['vd.sweep_s']:.2f} as a loop on "
               f"{sw['devices']} XLA host devices, {sw['vmap_s'] / sw['vd.sweep_s']:.2f} as vmap.")
    write(a.out, rows, md)
    log("")
    log(md)
    log(f"wrote {a.out}/baselines.csv and baselines.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
