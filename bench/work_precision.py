"""Work-precision study of the hybrid integrator: speed against accuracy.

Run as ``.venv/bin/python bench/work_precision.py --out bench/results`` (``--quick`` for a smoke run).

Scenes: the paper's case (section 4.2.1 parameters, package defaults) with and without impact, 10 s from a state
on the attractor (40 s from the paper's zero launch, BDF at rtol 1e-8). Every method runs over a sweep of its
accuracy knob (tolerance, regularisation width or fixed step). Metrics against a reference (Fehlberg 7(8) and
Verner 6(5) at rtol 1e-14 agree; their disagreement is reported, in every metric):

* ``final_state``: max over the 4 components of |y(10 s) - y_ref(10 s)| divided by that component's amplitude
  (max |y_ref| over the run) [-];
* ``event_time``: max |t_event - t_ref| over the event log [s], only when the sequence of event kinds is the
  reference's; a missed or extra event is a failure, recorded as such (never as a small error);
* ``frequency``: |omega - omega_ref| / omega_ref of the steady cycle frequency from the upward zero crossings of
  the relative bit velocity x1' (as ``vd.summarize``), on samples every 0.1 ms;
* ``stick_fraction``: |s - s_ref| of the fraction of time in stick (the stick mode's time for switched friction;
  for the regularised and sign formulations, which have no stick mode, the time with |x'| < 1 mm/s).

CPU time is ``time.process_time`` of an events-only run (``t_eval=[]``), best of a few repeats, all methods
measured in one process, side by side; metrics come from a separate sampled run. The Python baselines, the
event-driven model of ``tests/reference/hybrid_model.py`` integrated piece by piece by scipy's ``solve_ivp``
(``scipy_model.py``) and by CVODE through pycvodes (``cvode_model.py``; the curve is left out, with a message,
where pycvodes is not installed: ``pip install -e ".[bench]"``), are timed the same way; the scipy ones' right-hand
side evaluations are counted by wrapping the ``solve_ivp`` they call, the CVODE one counts its own.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "bench"))
#: The command that makes this study's committed tables (scripts/regenerate.py runs it).
COMMAND = ".venv/bin/python bench/work_precision.py --out bench/results"

from provenance import provenance
from reference import cvode_model, hybrid_model, scipy_model

import vibrodrill as vd
from vibrodrill.analysis import upward_crossings
from vibrodrill.core.simulation import STICK

T_END = 10.0  # [s], every scene but impact_1s
DT_SAMPLE = 1e-4
STICK_BAND = 1e-3  # [m/s]: "stick" for formulations without a stick mode
FAIL_LEVEL = 1e3  # where failures are drawn on the charts
FLOOR = 1e-16  # zero errors are drawn here
METRICS = ("final_state", "event_time", "frequency", "stick_fraction")
METRIC_LABEL = {
    "final_state": "final-state error (per-component, relative to amplitude)",
    "event_time": "max event-time error [s]",
    "frequency": "relative error of the cycle frequency",
    "stick_fraction": "error of the stick fraction",
}


def log(msg: str) -> None:
    print(msg, flush=True)


# ---------------------------------------------------------------------------------------------------------------
# Runs


@dataclass
class Outcome:
    """What one run of one method at one setting gives: the end state, events, samples and counters."""

    y_end: np.ndarray
    event_t: np.ndarray
    event_kind: list[str]
    t: np.ndarray
    v1: np.ndarray
    stick: np.ndarray | None  # boolean stick mask on the samples (None: use the band on |x'|)
    stick_time: float | None  # exact time in stick when the method has a stick mode [s]
    rhs_evals: int
    steps: int
    missed: int | None = None  # samples where the run's own trajectory is past an active guard (switched only)


@dataclass
class Method:
    """One curve: a name, a family (for the chart style) and how to run it at one setting."""

    name: str
    family: str
    settings: list[Any]
    run: Callable[[vd.Params, np.ndarray, Any, np.ndarray | None], Outcome]
    knob: str = "rtol"
    results: list[dict[str, Any]] = field(default_factory=list)


HORIZON = {"t_end": T_END}  # the current scene's horizon [s] (set by study())


def vd_runner(**fixed: Any) -> Callable[[vd.Params, np.ndarray, Any, np.ndarray | None], Outcome]:
    """A runner of vd.simulate with some keyword arguments fixed; the knob is rtol unless given in fixed."""

    def run(p: vd.Params, y0: np.ndarray, knob: Any, t_eval: np.ndarray | None) -> Outcome:
        t_end = HORIZON["t_end"]
        kw = dict(fixed)
        knob_name = kw.pop("_knob", "rtol")
        if knob_name == "rtol":
            kw.update(rtol=knob, atol=1e-2 * knob)
        else:
            kw[knob_name] = knob
        r = vd.simulate(p, t_end=t_end, y0=y0, t_eval=[] if t_eval is None else t_eval, **kw)
        switched = r.settings["friction"] == "switched"
        return Outcome(
            y_end=np.asarray(r.y_end, dtype=float),
            event_t=np.asarray(r.events.t),
            event_kind=[str(k) for k in r.events.kind],
            t=r.t,
            v1=r.v1,
            stick=(r.mode == STICK) if switched else None,
            stick_time=float(r.stats["time_stick"]) if switched else None,
            rhs_evals=int(r.stats["rhs_evals"]),
            steps=int(r.stats["steps"]),
            missed=missed_crossings(r, p) if (switched and t_eval is not None) else None,
        )

    return run


def missed_crossings(r: Any, p: vd.Params) -> int:
    """Samples where the run's own trajectory lies past a guard of the mode it reports (a crossing it did not
    locate): a slide with the wrong velocity sign, a stick beyond its threshold, a free striker pressing into the
    bit, or a touching one pulling on it. Tolerances: 1e-9 m/s, 1e-9 of the threshold, 1e-12 m, 1e-6 N."""
    x1, x2, v1, v2 = r.y.T
    u = v1 + p.v
    formula = p.k0 * (x2 - p.gap) + p.c0 * v2
    touching = r.contact & p.impact
    contact = np.where(touching, formula, 0.0)
    applied = -(p.k1 + p.k2) * x1 + p.k2 * x2
    threshold = p.mu * (p.m1 * p.g + contact) if p.added_friction == "normal_force" else p.mu * p.m1 * p.g
    if p.added_friction != "normal_force":
        applied = applied + p.mu * contact
    bad = ((r.mode == 1) & (u < -1e-9)) | ((r.mode == 2) & (u > 1e-9))
    bad |= (r.mode == 0) & (np.abs(applied) > threshold * (1 + 1e-9))
    if p.impact:
        bad |= ~touching & (x2 > p.gap + 1e-12) & (formula > 1e-6)
        bad |= touching & (formula < -1e-6)
    return int(np.count_nonzero(bad))


_NFEV = [0, 0]  # right-hand sides and steps of the scipy baselines' solve_ivp calls
_ORIG_SOLVE_IVP = scipy_model.solve_ivp


def _counting_solve_ivp(*args: Any, **kwargs: Any) -> Any:
    sol = _ORIG_SOLVE_IVP(*args, **kwargs)
    _NFEV[0] += int(sol.nfev)
    _NFEV[1] += int(sol.t.size) - 1  # without t_eval, solve_ivp returns every step
    return sol


scipy_model.solve_ivp = _counting_solve_ivp  # count the baselines' rhs evaluations and steps; the model is untouched


def python_runner(simulate: Callable[..., dict[str, Any]],
                  counts: Callable[[dict[str, Any]], tuple[int, int]]) -> Callable[[vd.Params, np.ndarray, Any,
                                                                                    np.ndarray | None], Outcome]:
    """A runner of one of the Python baselines of tests/reference (their common result dict); ``counts`` reads
    the right-hand sides and steps of a run."""

    def run(p: vd.Params, y0: np.ndarray, rtol: Any, t_eval: np.ndarray | None) -> Outcome:
        t_end = HORIZON["t_end"]
        _NFEV[:] = [0, 0]
        # events only: one sample at t = 0 gives the initial mode for the stick time; the end state comes with
        # the run (a sample at t_end would cost the CVODE baseline a second pass over its last piece)
        te = np.array([0.0]) if t_eval is None else t_eval
        r = simulate(p, t_end, y0=y0, t_eval=te, rtol=rtol, atol=1e-2 * rtol)
        stick = np.array([m == hybrid_model.STICK for m in r["mode"]])
        # the time in stick from the event log (exact, as the core's own counter), not from the samples
        start = 0.0 if r["mode"] and r["mode"][0] == hybrid_model.STICK else None
        stick_time = 0.0
        for te_k, kind, _ in r["events"]:
            if kind == "stick" and start is None:
                start = te_k
            elif kind in ("slip", "reversal") and start is not None:
                stick_time, start = stick_time + te_k - start, None
        if start is not None:
            stick_time += t_end - start
        return Outcome(
            y_end=np.asarray(r["y_end"], dtype=float),
            event_t=np.array([e[0] for e in r["events"]]),
            event_kind=[e[1] for e in r["events"]],
            t=np.asarray(r["t"]),
            v1=np.asarray(r["y"])[:, 2],
            stick=stick,
            stick_time=stick_time,
            rhs_evals=counts(r)[0],
            steps=counts(r)[1],
        )

    return run


def scipy_runner(method: str) -> Callable[[vd.Params, np.ndarray, Any, np.ndarray | None], Outcome]:
    """The event-driven solve_ivp baseline with one of scipy's methods; evaluations counted by the wrapper."""
    return python_runner(lambda *a, **kw: scipy_model.simulate_scipy(*a, method=method, **kw),
                         lambda r: (_NFEV[0], _NFEV[1]))


def cvode_runner() -> Callable[[vd.Params, np.ndarray, Any, np.ndarray | None], Outcome]:
    """The CVODE-from-Python baseline (pycvodes, Adams); it counts its own evaluations (those of the runs that
    find the events, not of the second pass that samples)."""
    return python_runner(cvode_model.simulate_cvode, lambda r: (int(r["nfev"]), int(r["steps"])))


def cpu_time(fn: Callable[[], Any], budget: float = 0.6, max_repeats: int = 3) -> tuple[float, Any]:
    """Best process time [s] of up to max_repeats calls (stopping once budget seconds are spent), and the last
    call's answer."""
    best, spent, answer = math.inf, 0.0, None
    for _ in range(max_repeats):
        t0 = time.process_time()
        answer = fn()
        dt = time.process_time() - t0
        best, spent = min(best, dt), spent + dt
        if spent > budget:
            break
    return best, answer


# ---------------------------------------------------------------------------------------------------------------
# Metrics


def cycle_frequency(t: np.ndarray, v1: np.ndarray) -> float:
    """Angular frequency [rad/s] from the upward zero crossings of x1' (first to last crossing)."""
    c = upward_crossings(t, v1)
    if c.size < 3:
        return math.nan
    return 2 * math.pi * (c.size - 1) / (c[-1] - c[0])


def stick_fraction(o: Outcome, p: vd.Params) -> float:
    if o.stick_time is not None:
        return o.stick_time / HORIZON["t_end"]
    if o.stick is not None:
        return float(np.mean(o.stick))
    return float(np.mean(np.abs(o.v1 + p.v) < STICK_BAND))


def metrics(o: Outcome, ref: Outcome, p: vd.Params, scale: np.ndarray) -> dict[str, Any]:
    m: dict[str, Any] = {}
    m["final_state"] = float(np.max(np.abs(o.y_end - ref.y_end) / scale))
    if o.event_kind == ref.event_kind:
        m["event_time"] = float(np.max(np.abs(o.event_t - ref.event_t))) if len(o.event_t) else 0.0
        m["event_sequence"] = "same"
    elif not o.event_kind and ref.event_kind and o.stick is None:
        m["event_time"] = math.nan  # a formulation without those events (regularised / sign): not applicable
        m["event_sequence"] = "n/a"
    else:
        m["event_time"] = math.nan
        # where the sequences part
        k = next((i for i, (a, b) in enumerate(zip(o.event_kind, ref.event_kind)) if a != b),
                 min(len(o.event_kind), len(ref.event_kind)))
        t_div = ref.event_t[k] if k < len(ref.event_t) else (o.event_t[k] if k < len(o.event_t) else math.nan)
        m["event_sequence"] = (f"FAIL: {len(o.event_kind)} events vs {len(ref.event_kind)}, first difference at "
                               f"#{k} (t = {t_div:.4f} s)")
    f, fr = cycle_frequency(o.t, o.v1), cycle_frequency(ref.t, ref.v1)
    m["frequency"] = abs(f - fr) / fr
    m["frequency_value"] = f
    s, sr = stick_fraction(o, p), stick_fraction(ref, p)
    m["stick_fraction"] = abs(s - sr)
    m["stick_fraction_value"] = s
    m["missed_on_own_trajectory"] = o.missed
    return m


# ---------------------------------------------------------------------------------------------------------------
# The study


CVODE_FROM_PYTHON = "CVODE from Python (pycvodes, Adams)"


def methods(quick: bool) -> list[Method]:
    tols = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12] if quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12,
                                                           1e-13]
    scipy_tols = [1e-4, 1e-6, 1e-8] if quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    eps = [1e-2, 1e-3, 1e-4] if quick else [1e-2, 1e-3, 1e-4, 1e-5]
    hs = [1e-3, 1e-4] if quick else [1e-3, 3e-4, 1e-4, 3e-5, 1e-5]
    return [
        Method("auto (default)", "vibrodrill", tols, vd_runner(method="auto")),  # dopri5 at rtol >= 1e-5, verner below
        Method("bdf", "vibrodrill", tols, vd_runner(method="bdf")),
        Method("adams", "vibrodrill", tols, vd_runner(method="adams")),
        Method("dopri5", "vibrodrill", tols, vd_runner(method="dopri5")),
        Method("verner", "vibrodrill", tols, vd_runner(method="verner")),
        Method("fehlberg8", "vibrodrill", tols, vd_runner(method="fehlberg8")),
        # the explicit pairs as before the event re-integration: event states from ARKODE's dense output
        *[Method(f"{m}, dense-output events", "dense_output", tols, vd_runner(method=m, reintegrate_events=False))
          for m in ("dopri5", "verner", "fehlberg8")],
        Method("regularised bdf (eps sweep, rtol 1e-10)", "regularised", eps,
               vd_runner(method="bdf", friction="regularised", rtol=1e-10, atol=1e-12, _knob="epsilon"),
               knob="epsilon"),
        Method("regularised dopri5 (eps sweep, rtol 1e-10)", "regularised", eps,
               vd_runner(method="dopri5", friction="regularised", rtol=1e-10, atol=1e-12, _knob="epsilon"),
               knob="epsilon"),
        Method("sign, fixed-step dopri5 (h sweep)", "fixed", hs,
               vd_runner(method="dopri5", friction="sign", _knob="fixed_step"), knob="fixed_step"),
        Method("step-end test, dopri5 (Simulink-style)", "step_end", tols,
               vd_runner(method="dopri5", event_location="step_end")),
        Method("scipy LSODA", "scipy", scipy_tols, scipy_runner("LSODA")),
        Method("scipy DOP853", "scipy", scipy_tols, scipy_runner("DOP853")),
        Method("scipy Radau", "scipy", scipy_tols[:-1] if not quick else scipy_tols, scipy_runner("Radau")),
        *([Method(CVODE_FROM_PYTHON, "python_cvode", tols, cvode_runner())] if cvode_model.available() else []),
    ]


def attractor_state(p: vd.Params) -> np.ndarray:
    return np.asarray(vd.simulate(p, t_end=40.0, t_eval=[]).y_end, dtype=float)


def reference(p: vd.Params, y0: np.ndarray, t_eval: np.ndarray) -> tuple[Outcome, Outcome, dict[str, Any]]:
    """Fehlberg 7(8) at rtol 1e-14 with its event states re-integrated (the reference), checked against Verner
    6(5) at rtol 1e-14. (Before the re-integration Dormand-Prince and Adams at 1e-14 were the pair; with it the
    two explicit high-order pairs agree to 8e-12 of the amplitude without impact, against Dormand-Prince's 5e-11.)"""
    a = vd_runner(method="fehlberg8")(p, y0, 1e-14, t_eval)
    b = vd_runner(method="verner")(p, y0, 1e-14, t_eval)
    info: dict[str, Any] = {
        "reference": "fehlberg8, rtol 1e-14, atol 1e-16",
        "check": "verner, rtol 1e-14, atol 1e-16",
        "same_event_sequence": a.event_kind == b.event_kind,
        "events": len(a.event_kind),
    }
    info["final_state_disagreement_abs"] = float(np.max(np.abs(a.y_end - b.y_end)))
    info["event_time_disagreement"] = (float(np.max(np.abs(a.event_t - b.event_t)))
                                       if a.event_kind == b.event_kind and a.event_kind else None)
    return a, b, info


def rhs_cost_ns() -> float | None:
    """One right-hand-side evaluation [ns], from the C++ benchmark (BM_Rhs) if it is built."""
    exe = ROOT / "build" / "dev" / "bench" / "vibrodrill_bench"
    if not exe.exists():
        return None
    out = subprocess.run([str(exe), "--benchmark_filter=^BM_Rhs$", "--benchmark_format=json",
                          "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
                         capture_output=True, text=True, check=True).stdout
    rows = json.loads(out)["benchmarks"]
    med = [r for r in rows if r.get("aggregate_name") == "median"] or rows
    return float(med[0]["cpu_time"])


def study(out: Path, quick: bool) -> dict[str, Any]:
    # impact_1s: the impact scene over its first second only. Its motion is irregular (chaotic): over 10 s even two
    # methods at rtol 1e-13 part by ~1e-3 in the state, so a final-state error of 1e-8 is only measurable early.
    scenes = {"impact": (vd.Params(), T_END), "impact_1s": (vd.Params(), 1.0),
              "no_impact": (vd.Params(impact=False), T_END)}
    report: dict[str, Any] = {"scenes": {}, "machine": machine()}
    rows: list[dict[str, Any]] = []
    if not cvode_model.available():
        log(f"(no CVODE-from-Python curve: pycvodes is not installed; {cvode_model.INSTALL_HINT})")
    for scene, (p, horizon) in scenes.items():
        HORIZON["t_end"] = horizon
        t_eval = np.arange(0.0, horizon + 0.5 * DT_SAMPLE, DT_SAMPLE)
        t_eval[-1] = min(t_eval[-1], horizon)
        log(f"== scene {scene}, {horizon:g} s from the attractor state (40 s from the paper's launch)")
        y0 = attractor_state(p)
        ref, check, info = reference(p, y0, t_eval)
        sampled = vd.simulate(p, t_end=horizon, y0=y0, t_eval=t_eval, method="fehlberg8", rtol=1e-14, atol=1e-16)
        scale = np.max(np.abs(sampled.y), axis=0)
        info["scale"] = scale.tolist()
        info["disagreement"] = metrics(check, ref, p, scale)  # the reference's own uncertainty, every metric
        info["params"] = {k: getattr(p, k) for k in ("m1", "m2", "k1", "k2", "c2", "v", "mu", "v_cr", "gap", "k0",
                                                     "c0", "impact", "added_friction")}
        info["frequency"] = cycle_frequency(ref.t, ref.v1)
        info["stick_fraction"] = stick_fraction(ref, p)
        info["y0"] = y0.tolist()
        dis = info["disagreement"]
        log(f"   reference: {info['events']} events, same sequence as the check: {info['same_event_sequence']}, "
            f"disagreement: final state {dis['final_state']:.2e}, event times {dis['event_time']:.2e} s, "
            f"frequency {dis['frequency']:.1e}, stick fraction {dis['stick_fraction']:.1e}")
        log(f"   steady frequency {info['frequency']:.4f} rad/s, stick fraction {info['stick_fraction']:.4f}")
        scene_methods = methods(quick)
        for m in scene_methods:
            for knob in m.settings:
                try:
                    o = m.run(p, y0, knob, t_eval)
                    cpu, timed = cpu_time(lambda m=m, p=p, y0=y0, knob=knob: m.run(p, y0, knob, None))
                    res = metrics(o, ref, p, scale)
                    # counters of the timed, events-only run (dense output costs ARKODE extra rhs evaluations)
                    res.update(cpu=cpu, rhs_evals=timed.rhs_evals, steps=timed.steps, status="ok")
                except Exception as e:
                    res = {k: math.nan for k in METRICS}
                    res.update(cpu=math.nan, rhs_evals=-1, steps=-1, status=f"{type(e).__name__}: {e}"[:200],
                               event_sequence="FAIL: error")
                res.update(scene=scene, method=m.name, family=m.family, knob=m.knob, value=knob)
                m.results.append(res)
                rows.append(res)
                log(f"   {m.name:45s} {m.knob}={knob:<8.0e} cpu {res['cpu']*1e3:9.2f} ms  rhs {res['rhs_evals']:>9d}"
                    f"  final {res['final_state']:.1e}  events {res['event_sequence'][:60]}"
                    f"  freq {res['frequency']:.1e}  stick {res['stick_fraction']:.1e}"
                    f"  missed {res.get('missed_on_own_trajectory')}")
        report["scenes"][scene] = {"reference": info, "t_end": horizon, "methods": [m.name for m in scene_methods]}
        for metric in METRICS:
            chart(out / f"wp_{scene}_{metric}.png", scene, metric, scene_methods)
    report["rows"] = rows
    report["rhs_cost_ns"] = rhs_cost_ns()
    report["targets"] = targets(rows, report["rhs_cost_ns"])
    write_tables(out, rows)
    (out / "crossovers.md").write_text(crossovers_md(rows))
    (out / "work_precision.json").write_text(json.dumps(report, indent=1, default=float))
    return report


def machine() -> dict[str, Any]:
    import os
    import platform

    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__}


# ---------------------------------------------------------------------------------------------------------------
# Targets


def interp_cpu_at(rows: list[dict[str, Any]], scene: str, method: str, target: float) -> float | None:
    """CPU time [s] at final-state error `target`, log-log interpolated along the method's sweep."""
    pts = sorted((r["final_state"], r["cpu"]) for r in rows
                 if r["scene"] == scene and r["method"] == method and r["status"] == "ok"
                 and r["final_state"] > 0 and math.isfinite(r["final_state"]) and math.isfinite(r["cpu"]))
    if not pts:
        return None
    # the cheapest run that reaches the target, and the interpolated cost on the segment crossing it
    best = None
    for (e1, c1), (e2, c2) in zip(pts, pts[1:]):
        if e1 <= target <= e2:
            w = (math.log(target) - math.log(e1)) / (math.log(e2) - math.log(e1))
            c = math.exp(math.log(c1) + w * (math.log(c2) - math.log(c1)))
            best = c if best is None else min(best, c)
    reach = [c for e, c in pts if e <= target]
    if reach:
        best = min(reach) if best is None else min(best, min(reach))
    return best


def targets(rows: list[dict[str, Any]], rhs_ns: float | None) -> dict[str, Any]:
    t: dict[str, Any] = {"a_default_vs_best_scipy_at_1e-8": {}, "a2_default_vs_cvode_from_python_at_1e-8": {},
                         "b_overhead_over_rhs": {}, "c_default_events": {}}
    for scene in ("impact", "impact_1s", "no_impact"):
        d = interp_cpu_at(rows, scene, "auto (default)", 1e-8)
        sc = {m: interp_cpu_at(rows, scene, m, 1e-8) for m in ("scipy LSODA", "scipy DOP853", "scipy Radau")}
        ok = {m: c for m, c in sc.items() if c is not None}
        best = min(ok, key=ok.get) if ok else None
        t["a_default_vs_best_scipy_at_1e-8"][scene] = {
            "default_cpu_s": d, "scipy_cpu_s": sc, "best_scipy": best,
            "speedup": (ok[best] / d) if (best and d) else None,
            "best_vibrodrill": min(((m, interp_cpu_at(rows, scene, m, 1e-8)) for m in
                                    ("auto (default)", "bdf", "adams", "dopri5", "verner", "fehlberg8")),
                                   key=lambda mc: mc[1] if mc[1] is not None else math.inf),
        }
        cv = interp_cpu_at(rows, scene, CVODE_FROM_PYTHON, 1e-8)
        t["a2_default_vs_cvode_from_python_at_1e-8"][scene] = {
            "default_cpu_s": d, "cvode_from_python_cpu_s": cv, "speedup": (cv / d) if (cv and d) else None}
        if rhs_ns:
            over = {}
            for r in rows:
                if r["scene"] == scene and r["family"] == "vibrodrill" and r["value"] == 1e-8 and r["status"] == "ok":
                    over[r["method"]] = r["cpu"] / (r["rhs_evals"] * rhs_ns * 1e-9)
            t["b_overhead_over_rhs"][scene] = over
        ev = [(r["value"], r["event_sequence"], r.get("missed_on_own_trajectory")) for r in rows
              if r["scene"] == scene and r["method"] == "auto (default)"]
        t["c_default_events"][scene] = {
            "all_same_sequence": all(s == "same" for _, s, _ in ev),
            "none_missed_on_own_trajectory": all(m == 0 for _, _, m in ev),
            "per_rtol": {f"{v:.0e}": f"{s}; missed on own trajectory: {m}" for v, s, m in ev},
        }
    return t


# ---------------------------------------------------------------------------------------------------------------
# Output


STYLE = {
    "auto (default)": dict(color="k", marker="o", lw=2.2, mfc="none"),
    "bdf": dict(color="tab:gray", marker="o"),
    "adams": dict(color="tab:blue", marker="s"),
    "dopri5": dict(color="tab:orange", marker="^"),
    "verner": dict(color="tab:green", marker="v"),
    "fehlberg8": dict(color="darkgreen", marker="*", ls="-."),
    "dopri5, dense-output events": dict(color="tab:orange", marker="^", ls=":", mfc="none", alpha=0.7),
    "verner, dense-output events": dict(color="tab:green", marker="v", ls=":", mfc="none", alpha=0.7),
    "fehlberg8, dense-output events": dict(color="darkgreen", marker="*", ls=":", mfc="none", alpha=0.7),
    "regularised bdf (eps sweep, rtol 1e-10)": dict(color="tab:purple", marker="D", ls="--"),
    "regularised dopri5 (eps sweep, rtol 1e-10)": dict(color="tab:pink", marker="D", ls="--"),
    "sign, fixed-step dopri5 (h sweep)": dict(color="tab:brown", marker="P", ls=":"),
    "step-end test, dopri5 (Simulink-style)": dict(color="tab:olive", marker="X", ls="-."),
    "scipy LSODA": dict(color="tab:gray", marker="o", ls="--", mfc="none"),
    "scipy DOP853": dict(color="tab:cyan", marker="^", ls="--", mfc="none"),
    "scipy Radau": dict(color="tab:red", marker="s", ls="--", mfc="none"),
    CVODE_FROM_PYTHON: dict(color="navy", marker="s", ls="--", mfc="none"),
}


def chart(path: Path, scene: str, metric: str, ms: list[Method]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(14, 6.2), sharey=True)
    for ax, xkey, xlabel in ((axes[0], "cpu", "CPU time [s] (process time, best of repeats)"),
                             (axes[1], "rhs_evals", "right-hand-side evaluations")):
        for m in ms:
            rs = [r for r in m.results if r["status"] == "ok" and r[xkey] and r[xkey] > 0]
            na = [r for r in rs if r.get("event_sequence") == "n/a" and metric == "event_time"]
            if metric == "event_time" and na and len(na) == len(rs):
                continue  # the formulation has none of these events
            good = [r for r in rs if math.isfinite(r[metric])]
            fail = [r for r in m.results if (r["status"] != "ok" or
                                             (metric == "event_time" and r["event_sequence"].startswith("FAIL")))
                    and r[xkey] and r[xkey] > 0 and math.isfinite(r[xkey])]
            st = dict(STYLE.get(m.name, {}))
            if good:
                ax.plot([r[xkey] for r in good], [max(r[metric], FLOOR) for r in good], label=m.name, ms=5, **st)
            if fail:
                ax.scatter([r[xkey] for r in fail], [FAIL_LEVEL] * len(fail), marker="x", s=60,
                           color=st.get("color", "r"), zorder=5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.grid(True, which="major", alpha=0.4)
        if metric == "event_time":
            ax.axhline(FAIL_LEVEL, color="r", lw=0.6, alpha=0.5)
            ax.text(ax.get_xlim()[0], FAIL_LEVEL * 1.6, " x = event sequence differs (failure)", color="r",
                    fontsize=8, va="bottom")
    axes[0].set_ylabel(METRIC_LABEL[metric])
    axes[0].text(0.01, 0.01, f"errors of exactly 0 are drawn at {FLOOR:g}", transform=axes[0].transAxes, fontsize=7,
                 color="0.4")
    title = {"impact": "paper case with impact, 10 s", "impact_1s": "paper case with impact, first 1 s",
             "no_impact": "paper case without impact, 10 s"}[scene]
    fig.suptitle(f"Work-precision, {title} from the attractor: {metric.replace('_', ' ')}", y=0.995)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=4, fontsize=8, bbox_to_anchor=(0.5, 0.955), frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.86))
    fig.savefig(path, dpi=110)
    plt.close(fig)


CROSSOVER_METHODS = ("bdf", "adams", "dopri5", "verner", "fehlberg8")
CROSSOVER_SCENES = ("impact_1s", "no_impact")  # the scenes whose final state is predictable (section 2)
CROSSOVER_TARGETS = (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11)


def interp_at(rows: list[dict[str, Any]], scene: str, method: str, target: float, key: str) -> float | None:
    """`key` (cpu or rhs_evals) at final-state error `target`, log-log along the sweep; None if out of reach."""
    keyed = [dict(r, cpu=r[key]) for r in rows if r["scene"] == scene and r["method"] == method]
    return interp_cpu_at(keyed, scene, method, target)


def crossovers_md(rows: list[dict[str, Any]], provenance: str = "") -> str:
    """Two tables per predictable scene: the cost of each method to reach a final-state error (CPU ms and
    right-hand sides, interpolated along its sweep), with the cheapest; and each method at the same rtol (CPU ms
    and the error it delivers), with the cheapest at equal or better accuracy than Dormand-Prince's.
    ``provenance`` (the command and commit that measured them) heads the tables."""
    out = [provenance, ""] if provenance else []
    for scene in CROSSOVER_SCENES:
        if not any(r["scene"] == scene for r in rows):
            continue
        out.append(f"### {scene}: cost to reach a final-state error (CPU ms / rhs evaluations)\n")
        out.append("| error | " + " | ".join(CROSSOVER_METHODS) + " | cheapest (CPU) | cheapest (rhs) |")
        out.append("|---" * (len(CROSSOVER_METHODS) + 3) + "|")
        for target in CROSSOVER_TARGETS:
            cpu = {m: interp_at(rows, scene, m, target, "cpu") for m in CROSSOVER_METHODS}
            rhs = {m: interp_at(rows, scene, m, target, "rhs_evals") for m in CROSSOVER_METHODS}
            cells = [f"{cpu[m] * 1e3:.2f} / {rhs[m]:.0f}" if cpu[m] and rhs[m] else "-" for m in CROSSOVER_METHODS]
            best_cpu = min((m for m in CROSSOVER_METHODS if cpu[m]), key=lambda m: cpu[m], default="-")
            best_rhs = min((m for m in CROSSOVER_METHODS if rhs[m]), key=lambda m: rhs[m], default="-")
            out.append(f"| {target:.0e} | " + " | ".join(cells) + f" | {best_cpu} | {best_rhs} |")
        out.append("")
        out.append(f"### {scene}: at the same rtol (CPU ms / final-state error)\n")
        out.append("| rtol | " + " | ".join(CROSSOVER_METHODS) + " | cheapest at <= dopri5's error |")
        out.append("|---" * (len(CROSSOVER_METHODS) + 2) + "|")
        rtols = sorted({r["value"] for r in rows if r["scene"] == scene and r["method"] == "dopri5"}, reverse=True)
        for rtol in rtols:
            at = {r["method"]: r for r in rows if r["scene"] == scene and r["value"] == rtol
                  and r["method"] in CROSSOVER_METHODS and r["status"] == "ok"}
            cells = [f"{at[m]['cpu'] * 1e3:.2f} / {at[m]['final_state']:.1e}" if m in at else "-"
                     for m in CROSSOVER_METHODS]
            ref_err = at["dopri5"]["final_state"] if "dopri5" in at else math.inf
            ok = [m for m in at if at[m]["final_state"] <= ref_err and at[m]["event_sequence"] == "same"]
            best = min(ok, key=lambda m: at[m]["cpu"], default="-")
            out.append(f"| {rtol:.0e} | " + " | ".join(cells) + f" | {best} |")
        out.append("")
    return "\n".join(out)


def write_tables(out: Path, rows: list[dict[str, Any]]) -> None:
    cols = ["scene", "method", "knob", "value", "status", "cpu", "rhs_evals", "steps", "final_state", "event_time",
            "event_sequence", "missed_on_own_trajectory", "frequency", "frequency_value", "stick_fraction",
            "stick_fraction_value"]
    with open(out / "work_precision.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def cost_at(rows: list[dict[str, Any]], scene: str, method: str, metric: str, target: float) -> str:
    """The cheapest measured run of a method whose `metric` is <= target: 'cpu ms (knob)', or '-'."""
    ok = [r for r in rows if r["scene"] == scene and r["method"] == method and r["status"] == "ok"
          and math.isfinite(r[metric]) and r[metric] <= target
          and (metric != "event_time" or r["event_sequence"] == "same")]
    if not ok:
        return "-"
    r = min(ok, key=lambda r: r["cpu"])
    return f"{r['cpu'] * 1e3:.1f} ms ({r['knob']} {r['value']:.0e})"


def summary_md(report: dict[str, Any]) -> str:
    """Markdown tables: per scene, each method's cheapest CPU time to reach 1e-4/1e-6/1e-8 final-state error and
    1e-6 s event-time error, and its event-sequence record over its sweep."""
    rows = report["rows"]
    out = [report["provenance"], ""] if "provenance" in report else []
    for scene, info in report["scenes"].items():
        out.append(f"### {scene} ({info['t_end']:g} s)\n")
        out.append("| method | final state 1e-4 | 1e-6 | 1e-8 | event time 1e-6 s | event sequence over the sweep |")
        out.append("|---|---|---|---|---|---|")
        for m in info["methods"]:
            seq = [r for r in rows if r["scene"] == scene and r["method"] == m]
            n_same = sum(r["event_sequence"] == "same" for r in seq)
            n_na = sum(r["event_sequence"] == "n/a" for r in seq)
            rec = "n/a (no such events)" if n_na == len(seq) else f"{n_same}/{len(seq)} same"
            out.append(f"| {m} | {cost_at(rows, scene, m, 'final_state', 1e-4)} | "
                       f"{cost_at(rows, scene, m, 'final_state', 1e-6)} | {cost_at(rows, scene, m, 'final_state', 1e-8)}"
                       f" | {cost_at(rows, scene, m, 'event_time', 1e-6)} | {rec} |")
        out.append("")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results")
    ap.add_argument("--quick", action="store_true", help="fewer settings (a smoke run)")
    ap.add_argument("--table-only", action="store_true", help="rewrite the summary tables and charts from the JSON")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    if a.table_only:  # tables and charts again from the JSON, without re-running
        rep = json.loads((a.out / "work_precision.json").read_text())
        (a.out / "work_precision_summary.md").write_text(summary_md(rep))
        (a.out / "crossovers.md").write_text(crossovers_md(rep["rows"], rep.get("provenance", "")))
        for scene, info in rep["scenes"].items():
            ms = [Method(n, "", [], vd_runner()) for n in info["methods"]]
            for m in ms:
                m.results = [r for r in rep["rows"] if r["scene"] == scene and r["method"] == m.name]
            for metric in METRICS:
                chart(a.out / f"wp_{scene}_{metric}.png", scene, metric, ms)
        log(summary_md(rep))
        return 0
    t0 = time.time()
    rep = study(a.out, a.quick)
    rep["provenance"] = provenance(COMMAND + (" --quick" if a.quick else ""))
    (a.out / "work_precision.json").write_text(json.dumps(rep, indent=1, default=float))
    (a.out / "work_precision_summary.md").write_text(summary_md(rep))
    (a.out / "crossovers.md").write_text(crossovers_md(rep["rows"], rep["provenance"]))
    log(summary_md(rep))
    log(crossovers_md(rep["rows"]))
    log(json.dumps(rep["targets"], indent=1, default=float))
    log(f"wrote {a.out}/work_precision.csv, work_precision.json and {len(METRICS) * 3} charts in "
        f"{time.time() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
