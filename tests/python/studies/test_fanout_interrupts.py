"""Ctrl-C in every entry point that fans work out, at several depths of nesting: the process stops its workers,
returns (or raises) with what it had, and exits.

Each case runs in its own process: a progress callback sends the process a real SIGINT after a given number of
finished units (never after a sleep), the child prints a marker then, and the parent checks that the child exits
within ``EXIT_BOUND`` seconds of the marker with its partial result, and that no thread of the fan-out is alive
when the call has returned (every level stops and joins its workers before it returns). The bound is generous
(the runs stop within milliseconds; a process that waits for its workers at exit waits for minutes): the
assertion is that it exits, not how fast.
"""

from __future__ import annotations

import json
import queue
import signal
import subprocess
import sys
import textwrap
import threading
import time
from typing import Any

import pytest

#: Seconds from the SIGINT to the child's exit that count as "it exits" (a hang guard, not a speed test).
EXIT_BOUND = 10.0
#: Seconds the child may take to reach its interrupt.
REACH_BOUND = 300.0

#: What every child starts with: the interrupt sent from the progress callback at its ``at``-th call.
_PRELUDE = """
import json, os, signal, sys, threading, warnings
import numpy as np
import vibrodrill as vd
warnings.simplefilter("ignore")
calls = [0]
def stop_at(at):
    def progress(done, total):
        calls[0] += 1
        if calls[0] == at:
            print("SIGINT", flush=True)
            os.kill(os.getpid(), signal.SIGINT)
    return progress
def report(**out):
    # the threads still alive as the call has returned: a fan-out that did not stop and join its workers
    out["threads"] = [t.name for t in threading.enumerate() if t is not threading.main_thread()]
    print(json.dumps(out), flush=True)
STICK = vd.Params(gap=0.0235, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
BOX = {"beta": (0.55, 0.65), "frequency_ratio": (0.72, 0.78)}
"""


def _reader(stream: Any, lines: queue.Queue[str | None]) -> None:
    for line in iter(stream.readline, ""):
        lines.put(line)
    lines.put(None)


def _interrupted_child(body: str, argv: list[str] | None = None, marker: str = "SIGINT",
                       from_stderr: bool = False) -> tuple[dict[str, Any] | None, int, str]:
    """Run ``body`` (or the CLI with ``argv``) in a child; once it prints ``marker`` (on stdout, or on stderr with
    ``from_stderr``: then the parent sends the SIGINT), require it to exit within ``EXIT_BOUND``. Returns the
    last JSON line it printed, its exit status and its stderr."""
    cmd = [sys.executable, "-c", _PRELUDE + textwrap.dedent(body)] if argv is None else \
        [sys.executable, "-m", "vibrodrill", *argv]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
    out_lines: queue.Queue[str | None] = queue.Queue()
    err_lines: queue.Queue[str | None] = queue.Queue()
    readers = [threading.Thread(target=_reader, args=(proc.stdout, out_lines), daemon=True),
               threading.Thread(target=_reader, args=(proc.stderr, err_lines), daemon=True)]
    for t in readers:
        t.start()
    watched, seen = (err_lines, []) if from_stderr else (out_lines, [])
    try:
        deadline = time.monotonic() + REACH_BOUND
        while True:
            line = watched.get(timeout=max(deadline - time.monotonic(), 0.01))
            assert line is not None, f"the child ended before its interrupt: {''.join(seen)[-2000:]}"
            seen.append(line)
            if marker in line.replace("\r", "\n").splitlines()[-1] or marker in line:
                break
        if from_stderr:
            proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=EXIT_BOUND)
        except subprocess.TimeoutExpired:
            pytest.fail(f"the child was still alive {EXIT_BOUND:g} s after the SIGINT: its workers kept it running")
    finally:
        proc.kill()
        proc.wait()
    for t in readers:
        t.join(timeout=5.0)
    out = _drain(out_lines, [] if from_stderr else seen)
    err = _drain(err_lines, seen if from_stderr else [])
    results = [json.loads(s) for s in out.splitlines() if s.startswith("{")]
    return (results[-1] if results else None), proc.returncode, err


def _drain(lines: queue.Queue[str | None], seen: list[str]) -> str:
    rest = list(seen)
    while True:
        try:
            line = lines.get_nowait()
        except queue.Empty:
            break
        if line is not None:
            rest.append(line)
    return "".join(rest)


def _check(out: dict[str, Any] | None, code: int, err: str) -> dict[str, Any]:
    """The child's report, checked: it exited cleanly and no thread of its fan-outs outlived the call."""
    assert code == 0, err[-3000:]
    assert out is not None, err[-3000:]
    assert out["threads"] == [], out
    return out


def test_a_stop_of_the_outer_map_reaches_the_tasks_of_a_map_nested_in_its_task():
    # The mechanism, in process and without a solver: task 1 of the outer map runs a map of its own, whose tasks
    # wait for the token they run under (what simulate polls); task 0 raises the interrupt once they run. The
    # outer map's stop must reach the inner tasks through the nesting, and both maps join their threads.
    from vibrodrill._support.parallel import parallel_map, watched

    running = threading.Event()

    def inner_task(_: int) -> str:
        token = watched(None)
        assert token is not None
        running.set()
        for _ in range(6000):  # a hang guard: 60 s
            if token.is_set():
                return "stopped"
            time.sleep(0.01)
        return "never stopped"

    def outer_task(i: int) -> Any:
        if i == 0:
            assert running.wait(60.0)
            raise KeyboardInterrupt
        return parallel_map(inner_task, [0, 1], workers=2, progress=False)

    before = set(threading.enumerate())
    outer = parallel_map(outer_task, [0, 1], workers=2, progress=False)
    assert outer.interrupted and outer.results[0] is None
    inner = outer.results[1]
    assert inner is not None and inner.interrupted and inner.results == ["stopped", "stopped"]
    assert set(threading.enumerate()) <= before


@pytest.mark.parametrize("warm", [False, True])
def test_a_sweep_interrupted_after_its_first_point_exits_with_the_points_done(warm):
    # Depth 1: the points (or warm lines) run in the sweep's two threads.
    out = _check(*_interrupted_child(f"""
        grid = {{"m2": np.linspace(80.0, 120.0, 4), "v_cr": np.linspace(0.6, 1.0, 6)}}
        s = vd.sweep(vd.Params(), grid=grid, t_end=30.0, workers=2, warm_start={warm}, progress=stop_at(1))
        report(interrupted=s.interrupted, ok=int(s.ok.sum()), n=len(s))
    """))
    assert out["interrupted"] and 1 <= out["ok"] < out["n"]


def test_basins_interrupted_after_its_first_cell_exits_with_the_cells_done():
    out = _check(*_interrupted_child("""
        b = vd.basins(vd.Params(), {"x1": (-0.01, 0.01), "x2": (-0.01, 0.01)}, resolution=4, t_end=30.0,
                      workers=2, progress=stop_at(1))
        report(interrupted=b.interrupted, labelled=int((b.labels >= 0).sum()), n=int(b.labels.size))
    """))
    assert out["interrupted"] and 1 <= out["labelled"] < out["n"]


@pytest.mark.parametrize("at, stage", [(1, "seeding"), (10, "the one-parameter runs")])
def test_boundaries_interrupted_in_a_threaded_stage_exits_with_the_curves_finished(at, stage):
    # Depth 1 (the seeds' shooting in two threads) and depth 2 (the arclength runs along the grid lines, each a
    # continuation of many shooting solves, in two threads): the ninth call ends the seeding, the tenth is the
    # first line done while the others run. The case: Ctrl-C there left the process unable to exit.
    out = _check(*_interrupted_child(f"""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            curves = vd.boundaries(STICK, BOX, resolution=3, max_points=10, workers=2, progress=stop_at({at}))
        report(curves=len(curves), warnings=[str(w.message) for w in caught])
    """))
    assert out["curves"] == 0
    assert any(f"boundaries interrupted during {stage}" in w for w in out["warnings"]), out


def test_continue_boundary_interrupted_after_three_points_exits_with_them():
    out = _check(*_interrupted_child("""
        b = vd.continue_orbit(STICK.replace(gap=0.02), "gap", [0.0225, 0.0245], method="arclength")
        (pd,) = [pt for pt in b.points if pt.kind == "period_doubling"]
        c = vd.continue_boundary(pd, axes=("beta", "frequency_ratio"), max_points=50, progress=stop_at(3))
        report(points=len(c.points), stopped=list(c.checks.stopped))
    """))
    assert out["points"] >= 3 and "interrupted" in out["stopped"]


@pytest.mark.parametrize("at, census, interrupted_in", [(1, False, "the map"), (5, False, "the boundary curves"),
                                                        (5, True, "the census")])
def test_an_atlas_interrupted_in_its_map_or_in_its_boundaries_exits_with_what_it_had(at, census, interrupted_in):
    # Depth 1: the map's cells in two threads; depth 2: the boundaries' seeds in two threads, inside the atlas
    # (the four cells take the first four calls); with the census, the fifth call is its first cell. A cell counts
    # once every stage that answers for it has (with the census: once its census has).
    out = _check(*_interrupted_child(f"""
        a = vd.atlas(STICK, axes=BOX, resolution=2, t_end=10.0, lyapunov=False, workers=2, census={census},
                     boundary_options={{"resolution": 3, "verify": 0}}, progress=stop_at({at}))
        report(interrupted=a.interrupted, cells=int(a.numbers["cells"]), curves=len(a.curves))
    """))
    assert out["interrupted"]
    assert (1 <= out["cells"] < 4) if interrupted_in != "the boundary curves" else out["cells"] == 4
    if interrupted_in == "the census":
        assert out["curves"] == 0


def test_a_design_search_interrupted_in_its_sweep_raises_with_the_rounds_it_ran():
    out = _check(*_interrupted_child("""
        try:
            vd.design(vd.Params(), {"m2": (80.0, 120.0), "v_cr": (0.6, 1.0)}, resolution=3, t_end=30.0, workers=2,
                      progress=stop_at(1))
        except KeyboardInterrupt as e:
            rounds = e.partial
            report(rounds=len(rounds), ok=int(rounds[-1].ok.sum()), n=len(rounds[-1]),
                   interrupted=rounds[-1].interrupted)
    """))
    assert out["rounds"] == 1 and out["interrupted"] and 1 <= out["ok"] < out["n"]


def test_the_paper_reproduction_interrupted_in_its_runs_raises_with_the_scenes_run(tmp_path):
    out = _check(*_interrupted_child(f"""
        try:
            vd.reproduce({str(tmp_path)!r}, quick=True, progress=stop_at(1))
        except KeyboardInterrupt as e:
            report(scenes=len(e.partial))
    """))
    assert out["scenes"] >= 1


def test_the_atlas_command_interrupted_in_the_boundaries_exits_130_having_written_the_map(tmp_path):
    # The issue's command: SIGINT as the boundaries' line runs start (their bar appears on stderr), inside the
    # atlas command; it must say so, write what it had and exit 130.
    argv = ["atlas", "--n", "2", "2", "--beta", "0.55", "0.65", "--ratio", "0.72", "0.78", "--set", "gap=0.0235",
            "--set", "v_cr=3", "--t-end", "10", "--no-lyapunov", "--workers", "2", "--out", str(tmp_path),
            "--progress"]  # the bar into the pipe: it is the marker (by default a pipe gets none)
    _, code, err = _interrupted_child("", argv=argv, marker="boundaries: lines", from_stderr=True)
    assert code == 130, err[-3000:]
    assert "interrupted" in err and (tmp_path / "atlas.json").exists()
    assert json.loads((tmp_path / "atlas.json").read_text())["interrupted"] is True
