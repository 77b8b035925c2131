"""Benchmark (not a test): how fast a running solve honours Ctrl-C and ``cancel``.

Run as ``.venv/bin/python bench/interrupt_latency.py``. Measures, each several times, the wall time from the
signal (or the ``cancel.set()``) to the moment the caller has the ``Interrupted`` exception in hand:

1. SIGINT to the main thread while ``simulate`` integrates, per method;
2. ``cancel.set()`` for a ``simulate`` in a worker thread;
3. SIGINT during a threaded ``sweep`` whose points run far longer than the latency;
4. SIGINT to ``vibrodrill run`` in a child process, until it has written its partial summary and exited.

The tests check the behaviour (the run stopped early, with its result); the seconds are measured here, because
the machines that run the tests are shared and noisy.
"""

from __future__ import annotations

import argparse
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import warnings

import vibrodrill as vd

ENDLESS = dict(t_end=1e5, t_eval=[])  # about a minute of wall time: only an interrupt ends it early


def _sigint_main_after(delay: float) -> list[float]:
    sent: list[float] = []
    main = threading.main_thread().ident

    def fire() -> None:
        time.sleep(delay)
        sent.append(time.perf_counter())
        signal.pthread_kill(main, signal.SIGINT)

    threading.Thread(target=fire, daemon=True).start()
    return sent


def simulate_sigint(method: str) -> float:
    sent = _sigint_main_after(0.2)
    try:
        vd.simulate(method=method, **ENDLESS)
    except vd.Interrupted:
        return time.perf_counter() - sent[0]
    raise RuntimeError("the run was not interrupted")


def worker_cancel() -> float:
    cancel, got = threading.Event(), {}

    def work() -> None:
        try:
            vd.simulate(cancel=cancel, **ENDLESS)
        except vd.Interrupted:
            got["t"] = time.perf_counter()

    th = threading.Thread(target=work)
    th.start()
    time.sleep(0.2)
    t0 = time.perf_counter()
    cancel.set()
    th.join()
    return got["t"] - t0


def sweep_sigint() -> float:
    sent = _sigint_main_after(0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = vd.sweep(vd.Params(), grid={"m2": [90.0, 100.0, 110.0, 120.0]}, t_end=20000.0, t_settle=19999.0,
                     progress=False, workers=2)
    dt = time.perf_counter() - sent[0]
    assert r.interrupted
    return dt


def cli_sigint() -> float:
    with tempfile.TemporaryDirectory() as d:
        proc = subprocess.Popen([sys.executable, "-m", "vibrodrill", "run", "--t-end", "20000", "--no-plot", "--out", d],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        time.sleep(2.0)  # past the interpreter's start-up and the import
        t0 = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=120)
        dt = time.perf_counter() - t0
        if proc.returncode != 130:
            raise RuntimeError(f"vibrodrill run exited {proc.returncode}, not 130")
        return dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    signal.signal(signal.SIGINT, signal.default_int_handler)
    rows: list[tuple[str, list[float]]] = []
    for method in ("dopri5", "bdf", "adams", "verner"):
        rows.append((f"simulate, SIGINT, {method}", [simulate_sigint(method) for _ in range(args.repeats)]))
    rows.append(("simulate in a worker thread, cancel.set()", [worker_cancel() for _ in range(args.repeats)]))
    rows.append(("sweep on 2 threads, SIGINT", [sweep_sigint() for _ in range(max(2, args.repeats // 2))]))
    rows.append(("vibrodrill run (child process), SIGINT to exit 130", [cli_sigint() for _ in range(2)]))
    print(f"{'what':<52} {'median':>9} {'max':>9}   [ms]")
    for what, xs in rows:
        print(f"{what:<52} {1e3 * statistics.median(xs):9.1f} {1e3 * max(xs):9.1f}")


if __name__ == "__main__":
    main()
