"""The package's shape: a curated top level, lazy heavy imports, one fan-out, one axis rule with ``hold`` everywhere,
one impulse, one classifier, one regime-map figure, the CLI's ``--set`` parsing and ``--hold``."""

from __future__ import annotations

import csv
import importlib
import subprocess
import sys
import types
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill._support.optional import optional_import
from vibrodrill._support.parallel import Progress, parallel_map
from vibrodrill.analysis import classify
from vibrodrill.cli import build_parser, main
from vibrodrill.cli._assign import parse_assignments
from vibrodrill.studies.sweep import sweep

KICK = [0.0, -0.06, 0.0, 0.0]

# ------------------------------------------------------------------------------------------------- top level


def test_import_loads_no_plotting_dataframe_or_cluster_library():
    code = (
        "import sys, vibrodrill as vd; vd.simulate(vd.Params(), t_end=0.1); "
        "print(sorted(m for m in ('matplotlib', 'pandas', 'dask', 'distributed') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_all_holds_entry_points_types_and_errors_only():
    expected = {
        "simulate", "sweep", "summarize", "impacts", "natural_frequencies", "find_periodic_orbit", "continue_orbit",
        "design", "reproduce", "Params", "SolverOptions", "Result", "Events", "Summary", "Impacts",
        "NaturalFrequencies", "SweepResult", "PeriodicOrbit", "Branch", "Design", "IntegrationError", "Interrupted",
        "SolverError", "ZenoError", "BudgetError", "plotting", "__version__", "lyapunov_exponents",
        "LyapunovSpectrum", "atlas", "basins", "Atlas", "Attractor", "Basins",
        "BifurcationPoint", "boundaries", "continue_boundary", "BoundaryCurve", "orbit_census", "Census",
        "CensusOptions", "save", "load",
    }
    assert set(vd.__all__) <= expected and expected - set(vd.__all__) <= {"SolverOptions"}
    for name in vd.__all__:
        assert getattr(vd, name) is not None
    assert isinstance(vd.plotting, types.ModuleType) and callable(vd.reproduce)
    for helper in ("detect_period", "fft_frequency", "STICK", "EVENT_KINDS", "REGIMES", "poincare_map"):
        assert not hasattr(vd, helper), helper


def test_no_module_is_shadowed_by_a_function_of_its_name():
    for module in ("studies.sweep", "studies.design", "analysis", "plotting", "paper", "cli", "studies.orbits",
                   "studies.atlas", "studies.basins", "studies.boundaries", "studies.lyapunov", "core.simulation",
                   "studies.census"):
        assert isinstance(importlib.import_module(f"vibrodrill.{module}"), types.ModuleType)
    assert callable(vd.sweep) and callable(vd.design) and callable(vd.atlas) and callable(vd.basins)


def test_optional_import_names_the_feature_and_the_install_command():
    with pytest.raises(ImportError, match=r"^a figure needs not_a_module_xyz, which is not installed: pip install"):
        optional_import("not_a_module_xyz.sub", "a figure")


# --------------------------------------------------------------------------------------------------- fan-out


def _square(x: int) -> int:
    return x * x


class _StopAt:
    def __init__(self, at: int) -> None:
        self.at = at

    def __call__(self, x: int) -> int:
        if x == self.at:
            raise KeyboardInterrupt
        return x


def test_parallel_map_stores_results_by_index_on_any_executor():
    items = list(range(20))
    for kw in ({"workers": 1}, {"workers": 3}):
        m = parallel_map(_square, items, progress=False, **kw)
        assert m.results == [x * x for x in items] and not m.interrupted
    assert parallel_map(_square, items, progress=False, workers=1).executor == "serial"
    with ThreadPoolExecutor(2) as ex:
        m = parallel_map(_square, items, executor=ex, progress=False)
    assert m.results == [x * x for x in items] and m.executor == "ThreadPoolExecutor" and m.workers is None


def test_parallel_map_reports_progress_to_a_callable_and_keeps_what_finished_on_ctrl_c():
    seen: list[tuple[int, int]] = []
    parallel_map(_square, list(range(5)), workers=2, progress=lambda done, total: seen.append((done, total)))
    assert [d for d, _ in seen] == [1, 2, 3, 4, 5] and {t for _, t in seen} == {5}
    m = parallel_map(_StopAt(3), list(range(6)), workers=1, progress=False)
    assert m.interrupted and m.results == [0, 1, 2, None, None, None]
    with pytest.raises(ZeroDivisionError):
        parallel_map(lambda x: 1 // (x - 2), list(range(4)), workers=2, progress=False)
    with pytest.raises(ValueError, match="workers = 0 is out of range"):
        parallel_map(_square, [1], workers=0)
    with pytest.raises(ValueError, match="progress = 'yes' is out of range"):
        Progress(3, "yes")  # type: ignore[arg-type]


def test_sweep_progress_takes_a_callable():
    seen: list[int] = []
    r = sweep(vd.Params(), grid={"m2": [90.0, 110.0]}, t_end=1.0, progress=lambda done, total: seen.append(done))
    assert r.ok.all() and seen[-1] == 2


# ------------------------------------------------------------------------------------- the beta / ratio rule


def test_sweep_hold_decides_what_a_beta_axis_keeps():
    base = vd.Params()
    k2_kept = sweep(base, grid={"beta": [0.3]}, t_end=0.5, progress=False)
    ratio_kept = sweep(base, grid={"beta": [0.3]}, t_end=0.5, progress=False, hold="frequency_ratio")
    assert k2_kept.params[0].k2 == base.k2 and k2_kept.settings["hold"] == "k2"
    assert ratio_kept.params[0].frequency_ratio == pytest.approx(base.frequency_ratio, rel=1e-12)
    assert ratio_kept.params[0] == base.with_ratios(beta=0.3, hold="frequency_ratio")
    with pytest.raises(ValueError, match="hold = 'm2' is out of range"):
        sweep(base, grid={"beta": [0.3]}, t_end=0.5, progress=False, hold="m2")  # type: ignore[arg-type]


def test_continue_orbit_holds_k2_by_default_and_the_ratio_on_request():
    p = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
    k2 = vd.continue_orbit(p, "beta", [0.6])
    ratio = vd.continue_orbit(p, "beta", [0.6], hold="frequency_ratio")
    assert k2.hold == "k2" and ratio.hold == "frequency_ratio"
    assert k2.orbits[0] is not None and k2.orbits[0].params == p.with_axes({"beta": 0.6})
    assert ratio.orbits[0] is not None and ratio.orbits[0].params == p.with_axes({"beta": 0.6}, "frequency_ratio")
    with pytest.raises(ValueError, match="continuation axis 'm3' is out of range"):
        vd.continue_orbit(p, "m3", [1.0])


def test_cli_hold_reaches_the_sweep(tmp_path):
    args = build_parser().parse_args(["sweep", "beta", "0.3", "0.4", "--hold", "frequency_ratio"])
    assert args.hold == "frequency_ratio"
    assert build_parser().parse_args(["continue", "beta", "0.3", "0.4"]).hold == "k2"
    out = tmp_path / "s.csv"
    assert main(["sweep", "beta", "0.3", "0.4", "--n", "2", "--t-end", "2", "--hold", "frequency_ratio",
                 "--csv", str(out), "--no-progress"]) == 0
    with open(out, newline="") as fh:
        freq = [float(row["frequency"]) for row in csv.DictReader(fh)]
    ref = sweep(vd.Params(), grid={"beta": [0.3, 0.4]}, t_end=2.0, progress=False, hold="frequency_ratio")
    np.testing.assert_array_equal(freq, ref.column("frequency"))


def test_set_assignments_parse_numbers_flags_and_names():
    assert parse_assignments(["m2=75", "impact=false", "added_friction=literal"]) == {
        "m2": 75.0, "impact": False, "added_friction": "literal"}
    with pytest.raises(ValueError, match="expected NAME=VALUE"):
        parse_assignments(["m2"])
    with pytest.raises(ValueError, match="unknown parameter 'm3'"):
        parse_assignments(["m3=1"])
    with pytest.raises(ValueError, match="'x' is not a number"):
        parse_assignments(["gap=x"])


# ---------------------------------------------------------------------------------- one impulse, one classifier


def test_impacts_and_the_sweep_share_one_impulse():
    p = vd.Params(gap=0.01)
    s = sweep(p, grid={"c0": [p.c0]}, t_end=8.0, t_settle=4.0, y0=KICK, progress=False, settle_cap=0.0)
    t_eval = 4.0 + 2e-3 * np.arange(2001)
    r = vd.simulate(p, t_end=8.0, y0=KICK, t_eval=t_eval)
    imp = vd.impacts(r, t_from=4.0)
    ended = np.isfinite(imp.t_off)
    assert ended.sum() > 5 and np.all(np.isnan(imp.impulse[~ended]))
    assert s.column("impact_impulse")[0] == float(np.mean(imp.impulse[ended]))


def test_classify_without_a_cycle_in_the_window():
    """No full cycle in the window: steady sliding when nothing sticks or strikes, else motion not yet settled."""
    assert classify(False, False, 0, oscillating=False) == "slip_only"
    assert classify(True, False, 1, oscillating=False) == "unsettled"
    assert classify(False, True, 1, oscillating=False) == "unsettled"


# --------------------------------------------------------------------------------------------- regime map


def test_one_regime_map_for_arrays_and_sweeps(tmp_path):
    from vibrodrill.plotting import pyplot, regime_map

    x, y = [0.7, 0.8, 0.7, 0.8], [0.2, 0.2, 0.4, 0.4]
    ax = regime_map(x, y, ["slip_only", "stick_slip", "irregular", "failed"], "frequency_ratio", "beta",
                    bands={"frequency_ratio": (0.75, 0.8), "beta": (0.25, 0.5)})
    assert len(ax.collections[0].get_array().ravel()) == 4
    assert ax.get_legend().get_texts()[0].get_text() == "slip only (1)"
    pyplot().close("all")
    with pytest.raises(ValueError, match="regime 'chaos' is out of range"):
        regime_map([0.7], [0.2], ["chaos"], "frequency_ratio", "beta")


# ------------------------------------------------------------------------------------------ types at the door


def _door_cases() -> list[tuple[str, object, str]]:
    """(function, a call with a wrong type in one argument, the argument's name)."""
    from vibrodrill import plotting
    from vibrodrill.analysis import contact_impulses
    from vibrodrill.paper import reproduce
    from vibrodrill.studies.orbits import finite_difference_jacobian, poincare_map

    z = [0.0, -0.4, 0.3]
    return [
        ("summarize", lambda: vd.summarize(None), "result"),
        ("impacts", lambda: vd.impacts({"t": []}), "result"),
        ("contact_impulses", lambda: contact_impulses("run", np.zeros(0, int), np.zeros(0, int)), "result"),
        ("natural_frequencies", lambda: vd.natural_frequencies({"m1": 250.0}), "params"),
        ("sweep", lambda: vd.sweep("paper", grid={"m2": [90.0]}, progress=False), "params"),
        ("find_periodic_orbit", lambda: vd.find_periodic_orbit(None), "params"),
        ("poincare_map", lambda: poincare_map(dict(gap=0.01), z), "params"),
        ("finite_difference_jacobian", lambda: finite_difference_jacobian(None, z), "params"),
        ("continue_orbit", lambda: vd.continue_orbit(None, "gap", [0.01]), "params"),
        ("design", lambda: vd.design(None, {"gap": (0.01, 0.02)}, progress=False), "params"),
        ("reproduce", lambda: reproduce("/nonexistent/never", config={"t_run": 1.0}), "config"),
        ("plot_run", lambda: plotting.plot_run(None), "result"),
        ("plot_time_history", lambda: plotting.plot_time_history([1, 2]), "result"),
        ("plot_phase", lambda: plotting.plot_phase("r"), "result"),
        ("plot_bifurcation", lambda: plotting.plot_bifurcation({}, "m2"), "sweep_result"),
        ("bifurcation_figure", lambda: plotting.bifurcation_figure(None, "m2"), "sweep_result"),
        ("plot_regime_map", lambda: plotting.plot_regime_map(None, "beta", "frequency_ratio"), "sweep_result"),
        ("plot_branch", lambda: plotting.plot_branch(None), "branch"),
    ]


@pytest.mark.parametrize("name, call, argument", _door_cases(), ids=[c[0] for c in _door_cases()])
def test_public_functions_reject_a_wrong_type_with_a_type_error_naming_the_argument(name, call, argument):
    with pytest.raises(TypeError, match=rf"^{argument} = .* has type \w+: must be a vibrodrill\.\w+(\.\w+)*"):
        call()


def test_the_type_error_names_the_public_type():
    with pytest.raises(TypeError, match=r"^result = None has type NoneType: must be a vibrodrill\.Result$"):
        vd.summarize(None)


# --------------------------------------------------------------------------------------- strict conversions


@pytest.mark.parametrize("workers, error, message", [
    (2.5, TypeError, "has type float: must be an integer"), (True, TypeError, "has type bool: must be an integer"),
    ("2", TypeError, "has type str: must be an integer"), (0, ValueError, "is out of range: must be an integer >= 1")])
def test_workers_are_converted_strictly(workers, error, message):
    with pytest.raises(error, match=rf"^workers = {workers!r} {message}"):
        parallel_map(_square, [1, 2], workers=workers, progress=False)


def test_an_integral_float_is_a_count():
    assert parallel_map(_square, [1, 2], workers=2.0, progress=False).results == [1, 4]


# ------------------------------------------------------------------------------ Ctrl-C reaches running tasks


class _WaitForCancel:
    """A task that runs until the map's cancel event is set (like a simulate watching it), then stops as the
    core does, with a KeyboardInterrupt; item 0 raises the Ctrl-C."""

    def __init__(self, cancel) -> None:
        self.cancel = cancel
        self.started = __import__("threading").Event()

    def __call__(self, x: int) -> int:
        if x == 0:
            self.started.wait(5.0)
            raise KeyboardInterrupt
        self.started.set()
        if not self.cancel.wait(30.0):
            return -1  # never cancelled: the map waited for the whole task
        raise KeyboardInterrupt


def test_parallel_map_sets_cancel_on_ctrl_c_so_running_tasks_stop_at_once():
    import threading

    cancel = threading.Event()
    task = _WaitForCancel(cancel)
    m = parallel_map(task, [1, 0, 2, 3], workers=2, progress=False, cancel=cancel)
    assert cancel.is_set() and m.interrupted
    assert m.results == [None, None, None, None]  # the running task stopped unfinished, the rest never ran


def test_parallel_map_keeps_a_task_that_finishes_during_the_grace_period():
    import threading

    cancel = threading.Event()

    def fn(x: int) -> int:
        if x == 1:
            raise KeyboardInterrupt
        cancel.wait(5.0)
        return x * 10  # ignores cancel but is quick to finish once told

    m = parallel_map(fn, [0, 1], workers=2, progress=False, cancel=cancel)
    assert m.interrupted and m.results == [0, None]
