"""Parameter sweeps: same table for any executor and worker count, failures and interrupts recorded, derived
axes, input checking, the metrics against direct runs, the plots and the command line."""

from __future__ import annotations

import argparse
import csv
import io
import multiprocessing
import os
import signal
import threading
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill._support.parallel import Progress
from vibrodrill.analysis.measures import section_period
from vibrodrill.cli import main as sweep_main
from vibrodrill.cli.sweep import register
from vibrodrill.plotting import plot_bifurcation, plot_regime_map
from vibrodrill.studies.sweep import SweepResult, point_params, sweep

KICK = [0.0, -0.06, 0.0, 0.0]  # striker pulled back: oscillation and impacts within a second or two
SMALL_GRID = {"m2": [90.0, 100.0, 120.0], "gap": [0.01, 0.025]}


def _final_x1(r: vd.Result) -> float:
    """A picklable user metric: the bit's relative displacement at the last sample [m]."""
    return float(r.x1[-1])


def _small(**kw) -> SweepResult:
    args = dict(grid=SMALL_GRID, t_end=6.0, y0=KICK, progress=False, metrics={"final_x1": _final_x1})
    args.update(kw)
    return sweep(vd.Params(), **args)


def assert_same(a: SweepResult, b: SweepResult) -> None:
    assert list(a.table) == list(b.table)
    for name in a.table:
        np.testing.assert_array_equal(a.table[name], b.table[name], err_msg=name)  # NaN == NaN here
    for name in a.sections:
        assert len(a.sections[name]) == len(b.sections[name])
        for x, y in zip(a.sections[name], b.sections[name]):
            np.testing.assert_array_equal(x, y, err_msg=name)
    assert a.params == b.params
    assert a.shape == b.shape


# ------------------------------------------------------------------------------------------------ executors


def test_threads_1_2_4_workers_equal_serial_bitwise():
    serial = _small(workers=1)
    assert serial.settings["executor"] == "serial"
    assert serial.ok.all()
    for w in (2, 4):
        threaded = _small(workers=w)
        assert threaded.settings["executor"] == "ThreadPoolExecutor"
        assert_same(serial, threaded)
    assert serial.column("tail_extension").max() > 0  # the extended tails are as deterministic
    # ... and, read as they are (no extension), the points equal a plain loop of simulate + summarize over the same
    # tail grid.
    serial = _small(workers=1, settle_cap=0.0)
    t_settle, dt = 3.0, serial.settings["sample_interval"]
    t_eval = t_settle + dt * np.arange(int(np.floor(3.0 / dt + 1e-9)) + 1)
    for i, p in enumerate(serial.params):
        r = vd.simulate(p, t_end=6.0, y0=KICK, t_eval=t_eval[t_eval <= 6.0])
        s = vd.summarize(r, t_from=t_settle)
        assert serial.column("frequency")[i] == s.frequency
        np.testing.assert_array_equal(serial.column("stick_fraction")[i], s.stick_fraction)
        assert serial.column("striker_velocity_swing")[i] == s.striker_velocity_swing
        assert serial.column("cycles")[i] == s.cycles
        assert serial.column("final_x1")[i] == r.x1[-1]


def test_process_pool_gives_the_same_table():
    threaded = _small(workers=2)
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as ex:
        in_processes = _small(executor=ex)
    assert in_processes.settings["executor"] == "ProcessPoolExecutor"
    assert_same(threaded, in_processes)


def test_dask_distributed_executor_gives_the_same_table():
    distributed = pytest.importorskip("distributed")
    threaded = _small(workers=2)
    with (
        distributed.LocalCluster(
            n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        on_dask = _small(executor=client.get_executor())
    assert on_dask.settings["executor"] == "ClientExecutor"
    assert_same(threaded, on_dask)


def test_progress_bar_on_stderr_does_not_change_results(capsys):
    quiet = _small(workers=2, grid={"m2": [90.0, 100.0]})
    assert capsys.readouterr().err == ""
    loud = _small(workers=2, grid={"m2": [90.0, 100.0]}, progress=True)
    err = capsys.readouterr().err
    assert "sweep 2/2" in err and "100.0 %" in err and "points/s" in err
    assert_same(quiet, loud)


# ---------------------------------------------------------------------------------------- failures, interrupt


def test_bad_axis_value_is_refused_before_any_run():
    # An out-of-range axis value is refused up front, as a NaN is, not turned into a "failed point".
    ran = []
    with pytest.raises(ValueError, match=r"grid\['m1'\]\[1\] = -1.0 is out of range: m1 = -1"):
        sweep(vd.Params(), grid={"m1": [250.0, -1.0, 300.0]}, t_end=2.0, y0=KICK, progress=False,
              metrics={"x": lambda r: ran.append(1) or 0.0})
    assert ran == []
    with pytest.raises(ValueError, match=r"grid\['frequency_ratio'\]\[0\] = 0.0 is out of range"):
        sweep(vd.Params(), grid={"beta": [0.3, 0.4], "frequency_ratio": [0.0, 0.8]}, t_end=2.0, progress=False)
    with pytest.raises(ValueError, match=r"points\[1\]\['m2'\] = -10.0 is out of range"):
        sweep(vd.Params(), points=[{"m2": 50.0}, {"m2": -10.0}], t_end=2.0, progress=False)


def test_integration_error_is_recorded_not_raised():
    # gap 10 mm: the kicked striker hits the bit 46 times in 8 s, over a budget of 20 events; 1 m: never.
    r = sweep(
        vd.Params(),
        grid={"gap": [1.0, 0.01]},
        t_end=8.0,
        y0=KICK,
        progress=False,
        workers=1,
        solver={"max_events": 20},
        settle_cap=0.0,
    )
    np.testing.assert_array_equal(r.ok, [True, False])
    assert r.column("error")[1].startswith("BudgetError")


class _InterruptAt:
    """A metric that raises KeyboardInterrupt at one striker mass (as Ctrl-C would), else returns m2."""

    def __init__(self, m2: float) -> None:
        self.m2 = m2

    def __call__(self, r: vd.Result) -> float:
        if r.params.m2 == self.m2:
            raise KeyboardInterrupt
        return r.params.m2


def test_keyboard_interrupt_returns_finished_points_and_marks_the_rest_serial():
    masses = [80.0, 90.0, 100.0, 110.0, 120.0]
    with pytest.warns(RuntimeWarning, match="sweep interrupted: 2 of 5 points done"):
        r = sweep(
            vd.Params(),
            grid={"m2": masses},
            t_end=2.0,
            y0=KICK,
            progress=False,
            workers=1,
            metrics={"m2_seen": _InterruptAt(100.0)},
        )
    assert r.interrupted and len(r) == 5
    np.testing.assert_array_equal(r.ok, [True, True, False, False, False])
    np.testing.assert_array_equal(r.column("error"), ["", "", "interrupted", "interrupted", "interrupted"])
    np.testing.assert_array_equal(r.column("m2_seen")[:2], [80.0, 90.0])
    assert np.all(np.isnan(r.column("frequency")[2:]))


def test_keyboard_interrupt_in_a_worker_thread_stops_the_sweep_cleanly():
    masses = list(np.linspace(80.0, 120.0, 40))
    with pytest.warns(RuntimeWarning, match="sweep interrupted"):
        r = sweep(
            vd.Params(),
            grid={"m2": masses},
            t_end=2.0,
            y0=KICK,
            progress=False,
            workers=2,
            metrics={"m2_seen": _InterruptAt(masses[3])},
        )
    assert r.interrupted and len(r) == 40
    assert not r.ok[3] and r.column("error")[3] == "interrupted"
    err = r.column("error")
    assert set(err[~r.ok]) == {"interrupted"}  # nothing else failed
    assert np.all(r.column("m2_seen")[r.ok] == r.column("m2")[r.ok])  # kept points are complete
    assert not r.ok[-1]  # the pending tail was cancelled, not run
    reference = sweep(vd.Params(), grid={"m2": masses}, t_end=2.0, y0=KICK, progress=False, workers=1)
    np.testing.assert_array_equal(r.column("frequency")[r.ok], reference.column("frequency")[r.ok])


class _SigintAt:
    """A metric that sends SIGINT to this process at one striker mass: a real Ctrl-C, delivered to the
    main thread while it waits for the workers."""

    def __init__(self, m2: float) -> None:
        self.m2 = m2

    def __call__(self, r: vd.Result) -> float:
        if r.params.m2 == self.m2:
            os.kill(os.getpid(), signal.SIGINT)
        return 0.0


@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_signal_returns_a_partial_result_instead_of_raising(sigint_raises, workers):
    masses = list(np.linspace(80.0, 120.0, 60))
    with pytest.warns(RuntimeWarning, match="sweep interrupted"):
        r = sweep(
            vd.Params(),
            grid={"m2": masses},
            t_end=2.0,
            y0=KICK,
            progress=False,
            workers=workers,
            metrics={"zero": _SigintAt(masses[2])},
        )
    assert r.interrupted and len(r) == 60
    assert set(r.column("error")[~r.ok]) == {"interrupted"}
    # Point 2 starts only once a worker is free: with one worker after points 0 and 1, with two after at least
    # one of them (the other may still be running when the interrupt lands, and is then marked interrupted).
    assert (r.ok[:2].all() if workers == 1 else r.ok[:2].any()) and not r.ok[-1]


def test_progress_bar_redraws_in_place_on_a_terminal():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    out = Tty()
    bar = Progress(4, True, "sweep", "points", out)
    bar.update(0, 0)
    bar.update(4, 1, final=True)
    text = out.getvalue()
    assert text.startswith("\rsweep 0/4") and "\rsweep 4/4" in text and "(1 failed)" in text
    assert text.endswith("\n") and text.count("\n") == 1


# -------------------------------------------------------------------------------------------- axes and shapes


def test_derived_axes_set_m2_then_k2():
    base = vd.Params()
    r = sweep(base, grid={"frequency_ratio": [0.7, 0.8], "beta": [0.2, 0.4]}, t_end=0.5, progress=False)
    assert r.shape == (2, 2) and r.ok.all()
    for ratio, beta, p in zip(r.column("frequency_ratio"), r.column("beta"), r.params):
        assert p.m2 == beta * base.m1  # beta sets m2 ...
        assert p.k2 == pytest.approx(
            (ratio * base.omega1) ** 2 * p.m2, rel=1e-14
        )  # ... before the ratio sets k2
        assert p.frequency_ratio == pytest.approx(ratio, rel=1e-12)
        assert (p.k1, p.m1, p.c2) == (base.k1, base.m1, base.c2)
    # Plain fields first: with an m1 axis, beta is relative to the point's own m1.
    assert point_params(base, {"beta": 0.5, "m1": 100.0}).m2 == 50.0


def test_grid_is_the_cartesian_product_first_axis_slowest():
    r = sweep(vd.Params(), grid={"m2": [90.0, 100.0, 110.0], "gap": [0.02, 0.03]}, t_end=0.5, progress=False)
    assert len(r) == 6 and r.shape == (3, 2) and r.axes == ("m2", "gap")
    np.testing.assert_array_equal(r.column("m2"), [90, 90, 100, 100, 110, 110])
    np.testing.assert_array_equal(r.column("gap"), [0.02, 0.03] * 3)
    np.testing.assert_array_equal(r.as_grid("m2")[:, 0], [90, 100, 110])
    assert all(len(col) == 6 for col in r.table.values())
    assert all(len(s) == 6 for s in r.sections.values())
    assert [p.gap for p in r.params] == [0.02, 0.03] * 3


def test_explicit_points_keep_their_order_and_have_no_grid_shape():
    pts = [{"m2": 120.0, "gap": 0.02}, {"m2": 90.0, "gap": 0.03}, {"m2": 100.0, "gap": 0.025}]
    r = sweep(vd.Params(), points=pts, t_end=0.5, progress=False)
    assert len(r) == 3 and r.shape is None
    np.testing.assert_array_equal(r.column("m2"), [120, 90, 100])
    with pytest.raises(ValueError, match="as_grid needs a grid sweep"):
        r.as_grid("m2")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(grid={"m3": [1.0]}), "grid axis 'm3' is out of range: must be one of"),
        (dict(grid={"impact": [1.0]}), "grid axis 'impact' is out of range"),
        (dict(grid={"m2": []}), r"grid\['m2'\] = \[\] is out of range: must hold at least one value"),
        (dict(grid={"m2": [1.0, float("nan")]}), r"grid\['m2'\]\[1\] = nan is out of range: must be finite"),
        (dict(grid={"m2": ["a"]}), r"grid\['m2'\]\[0\] = 'a' has type str: must be a real number"),
        (dict(grid={"m2": [100.0], "beta": [0.4]}), "'beta' and 'm2' are out of range together"),
        (dict(grid={"m2": [100.0]}, t_end=0.0), "t_end = 0.0 is out of range: must be finite and > 0"),
        (
            dict(grid={"m2": [100.0]}, t_end=2.0, t_settle=2.0),
            r"t_settle = 2.0 is out of range: must lie in \[0",
        ),
        (dict(grid={"m2": [100.0]}, workers=0), "workers = 0 is out of range: must be an integer >= 1"),
        (dict(grid={"m2": [100.0]}, n_section=-1), "n_section = -1 is out of range"),
        (
            dict(grid={"m2": [100.0]}, metrics={"frequency": _final_x1}),
            "metrics name 'frequency' is out of range",
        ),
        (
            dict(grid={"m2": [100.0]}, metrics={"x": 3.0}),
            r"metrics\['x'\] = 3.0 is out of range: must be callable",
        ),
        (dict(grid={"m2": [100.0]}, solver={"order": 5}), "solver key 'order' is out of range"),
        (dict(grid={"m2": [100.0]}, solver={"rtol": -1.0}), "rtol = -1.0 is out of range"),
        (dict(grid={"m2": [100.0]}, sample_interval=0.0), "sample_interval = 0.0 is out of range"),
        (dict(grid={"m2": [100.0]}, points=[{"m2": 1.0}]), "give exactly one of grid and points"),
        (dict(), "give exactly one of grid and points"),
        (
            dict(points=[{"m2": 90.0}, {"gap": 0.02}]),
            r"points\[1\] = .* must be a dict with exactly the keys",
        ),
        (dict(points=[]), r"points = \[\] is out of range"),
        (dict(grid=[("m2", [100.0])]), r"grid = .* has type list: must be a non-empty dict"),
        (dict(points=[{"m2": 90.0}, 95.0]), r"points\[1\] = 95.0 has type float: must be a dict with exactly"),
        (dict(grid={"m2": [100.0]}, metrics=[len]), r"metrics = .* has type list: must be a dict"),
        (dict(grid={"m2": [100.0]}, n_section=2.7), "n_section = 2.7 has type float: must be an integer"),
        (dict(grid={"m2": [100.0]}, workers=1.5), "workers = 1.5 has type float: must be an integer"),
        (dict(grid={"m2": [100.0]}, y0=[[0.0], 0.0, 0.0, 0.0]), r"y0\[0\] = \[0.0\] has type list"),
        (dict(grid={"m2": [100.0]}, y0=["0", 0.0, 0.0, 0.0]), r"y0\[0\] = '0' has type str"),
        (dict(grid={"m2": [100.0]}, y0=np.zeros((4, 1))), r"(?s)y0 = .* is out of range: must be a 1-D sequence"),
        (dict(grid={"m2": [100.0]}, t_settle="0.5"), r"t_settle = '0.5' has type str: must be a real"),
        (dict(grid={"m2": [1 + 2j]}), r"grid\['m2'\]\[0\] = \(1\+2j\) has type complex: must be a real"),
        (dict(grid={"m2": [100.0]}, solver=[("rtol", 1e-6)]), r"solver = .* has type list: must be a dict"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(kwargs, message):
    """The one rule: of the right type out of range a ValueError, of the wrong type a TypeError, naming them."""
    kwargs.setdefault("t_end", 1.0)
    with pytest.raises(TypeError if "has type" in message else ValueError, match=message):
        sweep(vd.Params(), progress=False, **kwargs)


# ---------------------------------------------------------------------------------------------------- metrics


def test_no_impact_frequency_is_the_linear_sliding_frequency_where_stick_slip_is_established():
    base = vd.Params(impact=False)
    r = sweep(base, grid={"m2": [90.0, 100.0, 120.0, 150.0]}, t_end=24.0, y0=KICK, progress=False)
    established = r.ok & (r.column("stick_fraction") > 0)
    assert np.sum(established) >= 3
    for m2, f in zip(r.column("m2")[established], r.column("frequency")[established]):
        expected = vd.natural_frequencies(base.replace(m2=m2)).sliding_frequency[0]
        assert f == pytest.approx(expected, rel=2e-3)
    assert set(r.column("regime")[established]) == {"stick_slip"}
    assert np.all(r.column("section_period")[established] == 1)  # a period-1 limit cycle
    assert np.all(r.column("section_at_slip")[established])  # the stick_x1 section is at slip events
    assert np.all(r.column("impacts_per_cycle")[r.ok] == 0) and np.all(
        np.isnan(r.column("impact_energy")[r.ok])
    )


def test_impact_energy_and_impulse_match_the_finely_sampled_contact_force():
    p = vd.Params(gap=0.01)
    r = sweep(p, grid={"c0": [p.c0]}, t_end=8.0, t_settle=4.0, y0=KICK, progress=False, settle_cap=0.0)
    assert r.ok.all() and r.column("impacts_per_cycle")[0] > 0
    fine = vd.simulate(p, t_end=8.0, y0=KICK, t_eval=np.arange(4.0, 8.0, 1e-5))
    ev = fine.events
    on = ev.t[(ev.kind == "contact_on") & (ev.t >= 4.0)]
    off = ev.t[(ev.kind == "contact_off") & (ev.t >= 4.0)]
    impulses = []
    for t_on in on:
        later = off[off > t_on]
        if later.size:
            w = (fine.t >= t_on) & (fine.t <= later[0])
            f, t = fine.contact_force[w], fine.t[w]
            impulses.append(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t)))
    assert r.column("impact_impulse")[0] == pytest.approx(np.mean(impulses), rel=2e-3)
    v2_on = ev.state[(ev.kind == "contact_on") & (ev.t >= 4.0), 3]
    assert r.column("impact_energy")[0] == pytest.approx(np.mean(0.5 * p.m2 * v2_on**2), rel=1e-12)
    # The impact section: the bit's absolute velocity at each contact_on.
    np.testing.assert_allclose(
        r.section("impact_velocity")[0],
        ev.state[(ev.kind == "contact_on") & (ev.t >= 4.0), 2][-100:] + p.v,
        rtol=1e-12,
    )


def test_sections_keep_the_last_n_section_values_of_the_tail():
    r = sweep(vd.Params(impact=False), grid={"m2": [100.0]}, t_end=16.0, y0=KICK, progress=False, n_section=5,
              settle_cap=0.0)
    ref = vd.simulate(r.params[0], t_end=16.0, y0=KICK, t_eval=[])
    slips = ref.events.state[(ref.events.kind == "slip") & (ref.events.t >= 8.0), 0]
    np.testing.assert_array_equal(r.section("stick_x1")[0], slips[-5:])
    assert r.section("impact_velocity")[0].size == 0


def test_section_period_finds_period_q_and_refuses_irregular_sequences():
    rng = np.random.default_rng(1)
    assert section_period(np.full(20, 0.3), 1e-6) == 1
    assert section_period(np.tile([0.1, 0.5, 0.2], 8), 1e-6) == 3
    assert section_period(np.tile([0.1, 0.5, 0.2], 8) + 1e-3 * rng.standard_normal(24), 1e-6) == 0
    assert section_period(rng.standard_normal(50), 1e-3) == 0
    assert section_period(np.full(3, 0.3), 1e-6) == 0  # too short to tell


def test_table_accessors_and_to_pandas():
    r = _small(grid={"m2": [100.0]}, t_end=1.0)
    assert len(r) == 1 and r.column("ok").dtype == bool and r.column("cycles").dtype == np.int64
    assert (
        r.metric_names[:3] == ("frequency", "stick_fraction", "impacts_per_cycle")
        and "final_x1" in r.metric_names
    )
    with pytest.raises(ValueError, match="name = 'nope' is out of range"):
        r.column("nope")
    with pytest.raises(ValueError, match="section = 'nope' is out of range"):
        r.section("nope")
    assert not r.column("frequency").flags.writeable
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match=r"pip install .vibrodrill\[pandas\]."):
            r.to_pandas()
    else:
        df = r.to_pandas()
        assert list(df.columns) == list(r.table) and len(df) == 1


# ------------------------------------------------------------------------------------------------ plots, CLI


def test_plots_draw_sections_and_regime_cells(tmp_path):
    import matplotlib.pyplot as plt

    r = _small(workers=2)
    ax = plot_bifurcation(r, "m2", "stick_x1")
    assert "[kg]" in ax.get_xlabel() and "[mm]" in ax.get_ylabel()
    ax = plot_bifurcation(r, "m2", "impact_velocity")
    assert "[m/s]" in ax.get_ylabel()
    ax.figure.savefig(tmp_path / "b.png")
    ax = plot_regime_map(r, "m2", "gap")
    assert "[mm]" in ax.get_ylabel() and ax.get_legend() is not None
    assert len(ax.collections[0].get_array().ravel()) == 6  # one cell per point
    plt.close("all")
    with pytest.raises(ValueError, match="axis = 'k1' is out of range: must be a swept axis"):
        plot_bifurcation(r, "k1")
    with pytest.raises(ValueError, match="section = 'x2' is out of range"):
        plot_bifurcation(r, "m2", "x2")


def test_cli_sweep_and_regime_map_write_csv_and_figure(tmp_path, capsys):
    ap = argparse.ArgumentParser(prog="vibrodrill")
    register(ap.add_subparsers(dest="command", required=True))  # what cli.py does
    args = ap.parse_args(
        [
            "sweep",
            "m2",
            "90",
            "110",
            "--n",
            "3",
            "--t-end",
            "3",
            "--workers",
            "2",
            "--csv",
            str(tmp_path / "s.csv"),
            "--plot",
            str(tmp_path / "s.png"),
            "--no-progress",
            "--set",
            "gap=0.01",
        ]
    )
    assert args.func(args) == 0
    with open(tmp_path / "s.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(row["m2"]) for row in rows] == [90.0, 100.0, 110.0] and rows[0]["ok"] == "true"
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (
        sweep_main(
            [
                "regime-map",
                "--beta",
                "0.3",
                "0.4",
                "--ratio",
                "0.7",
                "0.8",
                "--n",
                "2",
                "2",
                "--t-end",
                "2",
                "--plot",
                str(tmp_path / "m.png"),
                "--no-progress",
            ]
        )
        == 0
    )
    assert "regime map over beta" in capsys.readouterr().out
    assert (tmp_path / "m.png").stat().st_size > 5000
    assert sweep_main(["sweep", "m2", "90", "110", "--n", "2", "--t-end", "-1", "--no-progress"]) == 2
    assert "t_end = -1.0 is out of range" in capsys.readouterr().err


def test_solver_options_take_the_auto_method_and_reject_a_bad_one():
    # method="auto" (the default) may also be given explicitly; it is resolved per point, as in simulate.
    r = sweep(vd.Params(), grid={"m2": [90.0, 110.0]}, t_end=2.0, y0=KICK, progress=False,
              solver={"method": "auto", "rtol": 1e-7})
    assert r.ok.all()
    with pytest.raises(ValueError, match=r"^method = 'rk4' is out of range"):
        sweep(vd.Params(), grid={"m2": [90.0]}, t_end=2.0, progress=False, solver={"method": "rk4"})


# --------------------------------------------------------------------------- Ctrl-C inside running points


def _sigint_when(started: threading.Event) -> dict[str, float]:
    """Send SIGINT to this process from a thread once ``started`` is set (by the points, when they run): the
    signal always lands inside the sweep, however loaded the machine. The dict gets the time it was sent."""
    import time

    sent: dict[str, float] = {}

    def fire() -> None:
        if started.wait(60.0):  # a hang guard only
            sent["t"] = time.perf_counter()
            os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=fire, daemon=True).start()
    return sent


def _seconds_until_the_workers_stop(since: float, limit: float = 30.0) -> float:
    """Seconds from ``since`` until no thread of the sweep's pool runs: a sweep's own pool does not wait for its
    running points when interrupted, so a point that was not stopped keeps a core busy (and holds the exit)."""
    import time

    while any(t.name.startswith("vibrodrill") for t in threading.enumerate()):
        if time.perf_counter() - since > limit:
            break
        time.sleep(0.005)
    return time.perf_counter() - since


@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_stops_the_running_points_instead_of_waiting_for_them(sigint_raises, workers, monkeypatch):

    # each point runs ~10 s (events only over a long span, a short sampled tail): far longer than the latency;
    # the signal goes once the first point has started its run
    import vibrodrill.studies.sweep as sweeps_module

    grid = {"m2": [90.0, 100.0, 110.0, 120.0]}
    started, real = threading.Event(), sweeps_module.simulate

    def simulate(*args, **kwargs):
        started.set()
        return real(*args, **kwargs)

    monkeypatch.setattr(sweeps_module, "simulate", simulate)
    sent = _sigint_when(started)
    with pytest.warns(RuntimeWarning, match="sweep interrupted: 0 of 4 points done"):
        r = sweep(vd.Params(), grid=grid, t_end=20000.0, t_settle=19999.0, progress=False, workers=workers)
    _seconds_until_the_workers_stop(sent["t"])  # no thread left behind for the next test
    # Each point would run ~10 s: "interrupted" on every one says the running points were stopped, not waited
    # for (the latency itself is measured by bench/interrupt_latency.py, not asserted on a shared machine).
    assert r.interrupted and not r.ok.any()
    assert set(r.column("error")) == {"interrupted"}


def test_ctrl_c_sets_the_cancel_event_every_running_point_watches(sigint_raises, monkeypatch):
    # The sweep's side of the cancellation, with a stand-in simulate that runs until its cancel event is set and
    # then stops as the core's does (a KeyboardInterrupt): the sweep returns at once, nothing finished.

    import vibrodrill.studies.sweep as sweeps_module

    events: list[threading.Event] = []
    both = threading.Event()  # the signal goes once both workers run a point

    def simulate(params, t_end, y0=None, t_eval=None, cancel=None, **options):
        events.append(cancel)
        if len(events) == 2:
            both.set()
        if cancel.wait(30.0):
            raise KeyboardInterrupt
        raise AssertionError("never cancelled")

    monkeypatch.setattr(sweeps_module, "simulate", simulate)
    sent = _sigint_when(both)
    with pytest.warns(RuntimeWarning, match="sweep interrupted: 0 of 6 points done"):
        r = sweep(vd.Params(), grid={"m2": np.linspace(90.0, 120.0, 6)}, t_end=2.0, progress=False, workers=2)
    _seconds_until_the_workers_stop(sent["t"])
    assert r.interrupted and set(r.column("error")) == {"interrupted"}
    assert len(events) == 2 and events[0] is events[1] and events[0].is_set()  # one event, two running points


def test_a_process_pool_sweep_gets_no_cancel_event(monkeypatch):
    # an event cannot be pickled to another process: the points there run the plain point function
    import vibrodrill.studies.sweep as sweeps_module

    seen = []
    real = sweeps_module.parallel_map

    def spy(fn, items, **kw):
        seen.append((fn, kw.get("cancel")))
        return real(fn, items, **kw)

    monkeypatch.setattr(sweeps_module, "parallel_map", spy)
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as ex:
        r = sweep(vd.Params(), grid={"m2": [100.0]}, t_end=1.0, progress=False, executor=ex)
    assert r.ok.all()
    assert seen == [(sweeps_module._evaluate_point, None)]


def test_a_tail_of_more_samples_than_max_samples_is_refused_before_any_point_runs():
    with pytest.raises(ValueError, match=r"sample_interval = 1e-09 is out of range: .* samples per point"):
        sweep(vd.Params(), grid={"m2": [90.0, 100.0]}, t_end=100.0, sample_interval=1e-9, progress=False)


def test_a_point_that_does_not_settle_within_the_cap_is_unsettled_and_a_longer_cap_reads_it_settled():
    """At beta 1.15, gap 11 mm the oscillation from rest takes about 20 s to settle on a stick-slip cycle. A 2-s
    tail from t = 2 s cannot hold two windows of section points: with no extension, or 4 s of it, the point reads
    'unsettled' (not 'irregular'); with a cap of 40 s its tail is extended until the sections repeat and it reads
    the stick-slip of a 60-s cold run."""
    pt = [{"beta": 1.15, "gap": 0.011}]
    for cap in (0.0, 4.0):
        s = sweep(vd.Params(), points=pt, t_end=4.0, progress=False, settle_cap=cap)
        assert s.column("regime")[0] == "unsettled" and s.column("tail_extension")[0] == cap
        assert s.column("section_period")[0] == 0
    long = sweep(vd.Params(), points=pt, t_end=4.0, progress=False, settle_cap=40.0)
    cold = sweep(vd.Params(), points=pt, t_end=60.0, progress=False)
    assert 0.0 < long.column("tail_extension")[0] <= 40.0 and cold.column("tail_extension")[0] == 0.0
    assert long.column("regime")[0] == cold.column("regime")[0] == "stick_slip"
    assert long.settings["settle_cap"] == 40.0 and cold.settings["settle_cap"] == 60.0


def test_summarize_and_sweep_read_one_regime_from_the_same_run():
    """One regime reading: a cold sweep point and summarize of the same run (same samples, same window) give the
    same regime, section period and frequency, bit for bit, over stick-slip, vibro-impact and irregular points."""
    pts = [{"beta": b, "gap": g} for b, g in ((0.1, 0.03), (0.6, 0.03), (1.3, 0.02), (0.45, 0.011))]
    base = vd.Params()
    s = sweep(base, points=pts, t_end=30.0, progress=False, settle_cap=0.0)
    for i, pt in enumerate(pts):
        p = point_params(base, pt)
        r = vd.simulate(p, t_end=30.0, t_eval=15.0 + s.settings["sample_interval"] * np.arange(7501))
        summary = vd.summarize(r, t_from=15.0)
        assert summary.regime == s.column("regime")[i]
        assert summary.frequency == s.column("frequency")[i] or np.isnan(summary.frequency)
        assert summary.striker_extra_oscillation == s.column("extra_oscillation")[i]
    assert len(set(s.column("regime"))) >= 2
