"""The result types of sweeps, limit cycles, measures and the design search pickle and deep-copy (so they come back
from a process pool or a dask worker), and the arrays they hold are read-only, also after the round trip."""

from __future__ import annotations

import copy
import dataclasses
import math
import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.studies.design import Design

KICK = [0.0, -0.06, 0.0, 0.0]
SLIP_CYCLE = vd.Params(gap=0.01, c0=60000.0)  # a period-1 vibro-impact cycle (tests/python/studies/test_orbits.py)


@pytest.fixture(scope="module")
def objects() -> dict[str, Any]:
    """One of each type, made once (a few seconds in all)."""
    sw = vd.sweep(vd.Params(), grid={"m2": [90.0, 110.0]}, t_end=4.0, y0=KICK, progress=False, workers=1)
    orbit = vd.find_periodic_orbit(SLIP_CYCLE)
    branch = vd.continue_orbit(SLIP_CYCLE, "gap", [0.01, 0.011])
    r = vd.simulate(vd.Params(gap=0.01), t_end=6.0, y0=KICK)
    summary = vd.summarize(r)
    imp = vd.impacts(r)
    assert len(imp) > 0  # a table with rows, not an empty one
    d = Design(SLIP_CYCLE, {"gap": 0.01}, 1.5, orbit, orbit.stable, [sw], 2)
    return {"SweepResult": sw, "PeriodicOrbit": orbit, "Branch": branch, "Summary": summary, "Impacts": imp,
            "Design": d}


def _arrays(obj: Any, where: str = "") -> list[tuple[str, np.ndarray]]:
    """Every ndarray reachable from ``obj`` through dataclass fields, dicts, lists and tuples, with its path."""
    if isinstance(obj, np.ndarray):
        return [(where, obj)]
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return [a for f in dataclasses.fields(obj) for a in _arrays(getattr(obj, f.name), f"{where}.{f.name}")]
    if isinstance(obj, dict):
        return [a for k, v in obj.items() for a in _arrays(v, f"{where}[{k!r}]")]
    if isinstance(obj, (list, tuple)):
        return [a for i, v in enumerate(obj) for a in _arrays(v, f"{where}[{i}]")]
    return []


def assert_equal(a: Any, b: Any, where: str = "") -> None:
    """``a`` and ``b`` hold the same values, field by field (arrays bitwise, NaN equal to NaN)."""
    assert type(a) is type(b), where
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        np.testing.assert_array_equal(a, b, err_msg=where)
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            assert_equal(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, dict):
        assert list(a) == list(b), where
        for k in a:
            assert_equal(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_equal(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and math.isnan(a):
        assert math.isnan(b), where
    else:
        assert a == b, where


def assert_read_only(obj: Any) -> None:
    arrays = _arrays(obj)
    for where, a in arrays:
        assert not a.flags.writeable, f"{type(obj).__name__}{where} is writable"
        if a.size:
            with pytest.raises(ValueError, match="read-only"):
                a.flat[0] = a.flat[0]


NAMES = ["SweepResult", "PeriodicOrbit", "Branch", "Summary", "Impacts", "Design"]


@pytest.mark.parametrize("name", NAMES)
def test_arrays_of_a_frozen_result_are_read_only(objects, name):
    obj = objects[name]
    if name != "Summary":  # a Summary holds scalars only
        assert _arrays(obj), "the test must see the arrays"
    assert_read_only(obj)


@pytest.mark.parametrize("name", NAMES)
def test_pickle_round_trip_is_equal_and_stays_read_only(objects, name):
    back = pickle.loads(pickle.dumps(objects[name]))
    assert_equal(objects[name], back)
    assert_read_only(back)


@pytest.mark.parametrize("name", NAMES)
def test_deepcopy_is_equal_independent_and_stays_read_only(objects, name):
    obj = objects[name]
    twin = copy.deepcopy(obj)
    assert_equal(obj, twin)
    assert_read_only(twin)
    for (_, a), (_, b) in zip(_arrays(obj), _arrays(twin)):
        assert not np.shares_memory(a, b)


def test_an_array_passed_in_keeps_its_own_flags():
    z = np.array([0.0, -0.4, 0.3])
    orbit = vd.PeriodicOrbit(vd.Params(), z, 1.0, 1, np.eye(3), np.ones(3, complex), True, 0.0, 1, ())
    assert z.flags.writeable and not orbit.z.flags.writeable


def test_results_come_back_from_a_process_pool(objects):
    # copy.copy runs in the worker: each object is pickled there and back
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as ex:
        futures = {name: ex.submit(copy.copy, objects[name]) for name in NAMES}
        back = {name: f.result(timeout=60) for name, f in futures.items()}
    for name in NAMES:
        assert_equal(objects[name], back[name], name)
        assert_read_only(back[name])


def test_a_sweep_point_made_in_a_process_pool_worker_comes_back_read_only():
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as ex:
        r = vd.sweep(vd.Params(), grid={"m2": [100.0]}, t_end=2.0, y0=KICK, progress=False, executor=ex)
    assert r.ok.all()
    assert_read_only(r)


def test_results_come_back_from_a_dask_worker_process(objects):
    distributed = pytest.importorskip("distributed")
    try:
        cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=50)
    except Exception as e:  # no sockets or no processes here: not what this test is about
        pytest.skip(f"a dask LocalCluster with a worker process cannot start here: {e}")
    with cluster, distributed.Client(cluster, timeout="20s") as client:
        futures = [client.submit(copy.copy, objects[name], pure=False) for name in NAMES]
        back = client.gather(futures)
    for name, obj in zip(NAMES, back):
        assert_equal(objects[name], obj, name)
        assert_read_only(obj)
