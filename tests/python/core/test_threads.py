"""Solves release the GIL: threads give bitwise the same results as a serial loop, and run concurrently."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import vibrodrill as vd


def _solve(m2):
    return vd.simulate(vd.Params(m2=m2, gap=0.025), t_end=8.0, y0=[0.0, -0.06, 0.0, 0.0], t_eval=np.linspace(0, 8, 81))


def test_threads_equal_serial_bitwise():
    masses = [60.0, 75.0, 90.0, 100.0, 120.0, 140.0]
    serial = [_solve(m) for m in masses]
    with ThreadPoolExecutor(max_workers=3) as ex:
        threaded = list(ex.map(_solve, masses))
    for a, b in zip(serial, threaded):
        np.testing.assert_array_equal(a.y, b.y)
        np.testing.assert_array_equal(a.events.t, b.events.t)
        assert a.stats == b.stats


def test_gil_is_released_during_integration():
    count = 0
    stop = threading.Event()

    def spin():
        nonlocal count
        while not stop.is_set():
            count += 1

    th = threading.Thread(target=spin)
    th.start()
    try:
        time.sleep(0.01)
        before = count
        vd.simulate(vd.Params(), t_end=60.0, t_eval=[])  # pure C++ for a while
        during = count - before
    finally:
        stop.set()
        th.join()
    # With the GIL held the spinning thread could not have run at all during the solve.
    assert during > 1000
