"""The command line as a user meets it when something is wrong: every user error one line on stderr and exit 2,
every run failure one line and exit 1, no traceback unless ``--debug``; output paths checked before any
computation; ``--set`` strict; Ctrl-C exits 130 and keeps what was computed."""

from __future__ import annotations

import json
import os
import re
import select
import signal
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

import vibrodrill as vd
from vibrodrill.cli import main

#: A sweep that takes several seconds if it runs: a path check that comes after it would be noticed.
SLOW_SWEEP = ["m2", "90", "110", "--n", "6", "--t-end", "200", "--no-progress", "--workers", "1"]


def _one_line_error(capsys: pytest.CaptureFixture[str], *needles: str) -> str:
    """The one line on stderr (checked to name every needle)."""
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("vibrodrill"), err
    for needle in needles:
        assert needle in lines[0], err
    return lines[0]


def _exit_code(argv: list[str]) -> int:
    """``main(argv)``'s exit status, whether it returns it or argparse raises SystemExit."""
    try:
        return main(argv)
    except SystemExit as e:
        return int(e.code or 0)


@pytest.fixture
def no_computation(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The commands' sweeps and continuations replaced by a recorder: a check that comes after them fails."""
    calls: list[str] = []

    def computed(*args: object, **kwargs: object) -> None:
        calls.append("computed")
        raise AssertionError("the command computed before checking its output paths")

    for target in ("vibrodrill.cli.sweep.sweep", "vibrodrill.cli.regime_map.sweep",
                   "vibrodrill.cli.continue_.continue_orbit", "vibrodrill.cli.run.simulate",
                   "vibrodrill.paper.reproduce"):
        monkeypatch.setattr(target, computed)
    return calls


@pytest.fixture
def a_file(tmp_path: Path) -> Path:
    f = tmp_path / "afile"
    f.write_text("not a directory\n")
    return f


# ------------------------------------------------------------------------------------------- output paths


@pytest.mark.parametrize("command", [["run", "--t-end", "1", "--no-plot"], ["paper", "--quick", "--quiet"]])
def test_out_naming_an_existing_file_is_a_one_line_user_error(command, a_file, capsys, no_computation):
    assert main([*command, "--out", str(a_file)]) == 2
    _one_line_error(capsys, "--out", str(a_file), "file")
    assert a_file.read_text() == "not a directory\n" and no_computation == []


@pytest.mark.parametrize("command", [["run", "--t-end", "1", "--no-plot"], ["paper", "--quick", "--quiet"]])
def test_out_under_a_file_cannot_be_created_and_is_a_one_line_user_error(command, a_file, capsys,
                                                                         no_computation):
    assert main([*command, "--out", str(a_file / "sub")]) == 2
    _one_line_error(capsys, "--out", str(a_file / "sub"))
    assert no_computation == []


@pytest.mark.parametrize("option", ["--csv", "--plot"])
@pytest.mark.parametrize("command", [["sweep", *SLOW_SWEEP],
                                     ["regime-map", "--n", "3", "2", "--t-end", "200", "--no-progress"],
                                     ["continue", "gap", "0.01", "0.02", "--n", "2", "--no-progress"]])
def test_unwritable_csv_or_plot_path_is_refused_before_the_computation(command, option, a_file, capsys,
                                                                       no_computation):
    assert main([*command, option, str(a_file / "out.png")]) == 2
    _one_line_error(capsys, option, str(a_file / "out.png"))
    assert no_computation == []


def test_csv_naming_a_directory_is_refused(tmp_path, capsys):
    assert main(["sweep", *SLOW_SWEEP, "--csv", str(tmp_path)]) == 2
    _one_line_error(capsys, "--csv", "directory")


def test_plot_with_an_unknown_figure_format_is_refused_before_the_sweep(tmp_path, capsys, no_computation):
    assert main(["sweep", *SLOW_SWEEP, "--plot", str(tmp_path / "x.badext")]) == 2
    line = _one_line_error(capsys, "--plot", "badext", "png")
    assert "out of range" in line
    assert not (tmp_path / "x.badext").exists() and no_computation == []


def test_a_checked_output_file_that_did_not_exist_is_not_left_behind(tmp_path, capsys):
    csv = tmp_path / "t.csv"
    assert main(["sweep", *SLOW_SWEEP, "--csv", str(csv), "--t-settle", "-1"]) == 2  # a later check fails
    assert not csv.exists()


# ---------------------------------------------------------------------------------------------- bad values


def test_set_refuses_a_misspelt_boolean_with_the_valid_spellings(tmp_path, capsys):
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(tmp_path), "--set", "impact=ture"]) == 2
    _one_line_error(capsys, "impact=ture", "true", "false")
    assert not (tmp_path / "summary.json").exists()


@pytest.mark.parametrize("text, value", [("true", True), ("False", False), ("1", True), ("off", False)])
def test_set_takes_the_usual_spellings_of_a_boolean(text, value):
    from vibrodrill.cli._assign import parse_assignments

    assert parse_assignments([f"impact={text}"]) == {"impact": value}


def test_set_refuses_an_unknown_name_listing_the_valid_ones(tmp_path, capsys):
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(tmp_path), "--set", "mass=3"]) == 2
    _one_line_error(capsys, "'mass'", "'m1'", "'added_friction'", "'impact'")


def test_set_refuses_a_number_that_overflows_naming_what_was_typed(tmp_path, capsys):
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(tmp_path), "--set", "m1=1e400"]) == 2
    _one_line_error(capsys, "m1=1e400", "overflow")


@pytest.mark.parametrize("value", ["abc", "1e400", "nan", "inf"])
def test_a_numeric_option_that_is_not_a_finite_number_is_one_line(value, tmp_path, capsys):
    assert _exit_code(["run", "--t-end", value, "--out", str(tmp_path)]) == 2
    _one_line_error(capsys, "--t-end", repr(value))


def test_an_unknown_command_or_option_is_one_line(capsys):
    assert _exit_code(["run", "--t-ned", "1"]) == 2
    _one_line_error(capsys, "--t-ned")


@pytest.mark.parametrize("argv, needles", [
    (["sweep", "m2", "-10", "120", "--n", "4"], ["grid['m2'][0] = -10.0", "m2 = -10"]),
    (["regime-map", "--ratio", "0", "0", "--n", "2", "2"], ["grid['frequency_ratio'][0] = 0.0"]),
])
def test_an_out_of_range_axis_value_is_a_user_error_before_the_sweep(argv, needles, capsys):
    # FINDINGS N10: it used to run as a "failed point" with exit 0.
    assert main([*argv, "--t-end", "4", "--no-progress"]) == 2
    _one_line_error(capsys, *needles)


@pytest.mark.parametrize("argv, item, axis", [
    (["sweep", "beta", "0.2", "0.6", "--n", "2"], "m2=50", "'beta'"),
    (["sweep", "frequency_ratio", "0.7", "0.8", "--n", "2"], "k2=1e6", "'frequency_ratio'"),
    (["sweep", "gap", "0.01", "0.02", "--n", "2"], "gap=0.03", "swept axis"),
    (["regime-map", "--n", "2", "2"], "k2=1e6", "'frequency_ratio'"),
    (["continue", "beta", "0.3", "0.4", "--n", "2"], "m2=50", "'beta'"),
])
def test_set_of_a_field_the_axis_writes_is_refused(argv, item, axis, capsys, no_computation):
    # FINDINGS N16: the axis overwrote the --set value at every point, silently.
    assert main([*argv, "--set", item, "--no-progress"]) == 2
    _one_line_error(capsys, item, axis, "ignored")
    assert no_computation == []


def test_set_of_a_field_the_axis_only_reads_is_kept(capsys, no_computation):
    # beta sets m2 = beta m1: m1 is the base it scales, so --set m1 is meaningful and reaches the sweep.
    main(["sweep", "beta", "0.2", "0.6", "--n", "2", "--set", "m1=300", "--no-progress"])
    assert no_computation == ["computed"]  # the recorder stood in for the sweep: the --set was not refused


def test_sweep_warm_start_both_writes_both_walks_and_says_where_they_differ(tmp_path, capsys):
    csv_path = tmp_path / "w.csv"
    assert main(["sweep", "beta", "0.6", "0.9", "--n", "4", "--t-end", "20", "--warm-start", "--direction", "both",
                 "--workers", "2", "--no-progress", "--csv", str(csv_path)]) == 0
    out = capsys.readouterr().out
    assert "up and down walks differ at" in out
    header = csv_path.read_text().splitlines()[0].split(",")
    assert {"regime", "regime_down", "ok_down", "directions_differ"} <= set(header)


def test_sweep_direction_without_warm_start_is_a_user_error(capsys, no_computation):
    assert main(["sweep", "beta", "0.6", "0.9", "--n", "4", "--direction", "both", "--no-progress"]) == 2
    _one_line_error(capsys, "--direction", "--warm-start")
    assert no_computation == []


# ------------------------------------------------------------------------------------------- run failures


def test_a_run_failure_is_one_line_and_exit_1_and_keeps_the_partial_run(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["run", "--t-end", "5", "--no-plot", "--out", str(out), "--max-steps", "200"]) == 1
    _one_line_error(capsys, "BudgetError", "max_steps = 200")
    s = json.loads((out / "summary.json").read_text())  # errors carry .result: the partial run is written
    assert s["complete"] is False and "BudgetError" in s["stopped"]
    assert 0 < s["t_reached"] < 5


class _InterruptedWithResult(KeyboardInterrupt):
    """What the core's interrupt is: a KeyboardInterrupt carrying the run so far (vibrodrill.Interrupted)."""

    def __init__(self, result: vd.Result) -> None:
        super().__init__("interrupted")
        self.result = result


def _stopping_simulate(make_error):
    """A stand-in for simulate: runs 3 s of the asked-for scene, then raises ``make_error(result)``."""
    real = vd.simulate

    def simulate(params, t_end, **options):
        raise make_error(real(params, t_end=3.0, **options))

    return simulate


def test_run_writes_the_partial_run_an_interrupt_carries(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("vibrodrill.cli.run.simulate", _stopping_simulate(_InterruptedWithResult))
    out = tmp_path / "res"
    assert main(["run", "--t-end", "60", "--out", str(out)]) == 130
    line = _one_line_error(capsys, "interrupted at t = 3 s of 60 s", str(out), "summary.json", "no figure")
    assert "Traceback" not in line
    s = json.loads((out / "summary.json").read_text())
    assert s["complete"] is False and s["stopped"] == "interrupted" and s["t_reached"] == 3.0
    assert s["steady"]["cycles"] > 0  # 3 s hold a steady window to measure
    assert (out / "summary.txt").read_text().startswith("INTERRUPTED at t = 3 s of 60 s")
    assert not (out / "run.png").exists()  # Ctrl-C means stop now: no seconds spent drawing


def test_run_writes_the_partial_run_a_failure_carries(tmp_path, capsys, monkeypatch):
    def budget_error(result: vd.Result) -> vd.BudgetError:
        e = vd.BudgetError("step budget max_steps = 10 exhausted at t = 3 s in mode stick/free")
        e.result = result  # type: ignore[attr-defined]
        return e

    monkeypatch.setattr("vibrodrill.cli.run.simulate", _stopping_simulate(budget_error))
    out = tmp_path / "res"
    assert main(["run", "--t-end", "60", "--no-plot", "--out", str(out)]) == 1
    _one_line_error(capsys, "run failed: BudgetError: step budget", "wrote the run up to t = 3 s", str(out))
    s = json.loads((out / "summary.json").read_text())
    assert s["complete"] is False and s["stopped"] == "BudgetError" and s["t_reached"] == 3.0
    assert not (out / "run.png").exists()


def test_a_complete_run_says_so_in_its_summary(tmp_path):
    assert main(["run", "--t-end", "2", "--no-plot", "--out", str(tmp_path)]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["complete"] is True and s["stopped"] is None and s["t_reached"] == 2.0


def test_debug_shows_the_traceback_of_a_run_failure(tmp_path):
    r = subprocess.run([sys.executable, "-m", "vibrodrill", "--debug", "run", "--t-end", "5", "--no-plot",
                        "--out", str(tmp_path), "--max-steps", "200"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1
    assert "Traceback (most recent call last)" in r.stderr and "BudgetError" in r.stderr


def test_without_debug_a_run_failure_has_no_traceback(tmp_path):
    r = subprocess.run([sys.executable, "-m", "vibrodrill", "run", "--t-end", "5", "--no-plot",
                        "--out", str(tmp_path), "--max-steps", "200"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_warning_is_one_line_on_stderr(tmp_path, capsys):
    # BDF on a narrow regularisation warns (simulation.py); the CLI shows it as one line, not file:line + source
    import warnings

    from vibrodrill.cli import _one_line_warnings

    with _one_line_warnings():
        warnings.simplefilter("always")  # also under python -W error
        warnings.warn("something to know", RuntimeWarning, stacklevel=1)
    assert capsys.readouterr().err == "vibrodrill: warning: something to know\n"


# ------------------------------------------------------------------------------------------------- Ctrl-C


#: About 4 s of integration (4.2M Dormand-Prince steps): long enough that the signal, sent once the run is inside
#: simulate, arrives long before it would end.
LONG_RUN = ["run", "--t-end", "1200", "--rtol", "1e-12", "--atol", "1e-14", "--no-plot", "--out", "res"]

#: ``vibrodrill ARGS`` whose run says "ready" on stdout from its own second cancellation poll. The signal sent
#: after it is taken at that poll (its handler runs in ``is_set``'s Python frame) or a later one: always inside
#: simulate, never during start-up, the import or the command's Python code, and after at least 16 solver
#: returns (a poll reads the clock every 8), which at rtol 1e-12 from the paper's launch reach t = 6 ms, past
#: the first 1-ms sample, so the partial run has something in it.
_RUN_SAYING_READY = """
import sys
import vibrodrill.cli.run as command
from vibrodrill.cli import main

class Ready:
    polls = 0
    def is_set(self):
        self.polls += 1
        if self.polls == 2:
            print("ready", flush=True)
        return False

real = command.simulate
command.simulate = lambda *args, **kwargs: real(*args, cancel=Ready(), **kwargs)
sys.exit(main(sys.argv[1:]))
"""

#: A progress line of a sweep of 40 points: ``sweep 3/40 [###...`` (tqdm redraws it after ``\r``).
_SWEEP_DONE = re.compile(r"sweep (\d+)/40 ")


def _interrupt_when(command: list[str], ready: Callable[[str], bool], stream: str, cwd: Path
                    ) -> subprocess.CompletedProcess[str]:
    """Run ``command`` in a subprocess, read its ``stream`` ("stdout" or "stderr") until ``ready(text so far)``,
    then send it SIGINT; the result, with everything it wrote. No sleep: the signal follows what the child says
    it has done, however loaded the machine."""
    # The child gets SIGINT's default disposition even where the test runner ignores SIGINT (CI may): a process
    # that starts with SIGINT ignored keeps ignoring it, as a shell's background jobs do.
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    pipe = proc.stdout if stream == "stdout" else proc.stderr
    assert pipe is not None
    seen = b""
    try:
        while not ready(seen.decode(errors="replace")):
            if not select.select([pipe], [], [], 120.0)[0]:  # a hang guard only
                raise AssertionError(f"no {stream} from the child for 120 s; so far {seen!r}")
            chunk = os.read(pipe.fileno(), 4096)
            if not chunk:
                raise AssertionError(f"the child ended before it was ready: {seen.decode(errors='replace')}")
            seen += chunk
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    out, err = (seen + out, err) if stream == "stdout" else (out, seen + err)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out.decode(), err.decode())


def _interrupted_run(tmp_path: Path) -> subprocess.CompletedProcess[str]:
    return _interrupt_when([sys.executable, "-c", _RUN_SAYING_READY, *LONG_RUN], lambda out: "ready\n" in out,
                           "stdout", tmp_path)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
def test_run_on_ctrl_c_exits_130_with_one_line_and_no_traceback(tmp_path):
    r = _interrupted_run(tmp_path)
    assert r.returncode == 130, r.stderr
    assert "Traceback" not in r.stderr and "interrupted" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
def test_run_on_ctrl_c_writes_the_partial_run_and_says_so(tmp_path):
    r = _interrupted_run(tmp_path)
    assert r.returncode == 130, r.stderr
    assert "interrupted at t = " in r.stderr and "res" in r.stderr
    s = json.loads((tmp_path / "res" / "summary.json").read_text())
    assert s["complete"] is False and s["stopped"] == "interrupted" and 0 < s["t_reached"] < 1200
    assert (tmp_path / "res" / "summary.txt").read_text().startswith("INTERRUPTED")


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
def test_sweep_on_ctrl_c_writes_the_finished_points_and_exits_130(tmp_path):
    # The signal goes once the progress bar (asked for: stderr is a pipe) shows a finished point: there is always
    # one to write, and (40
    # points of 1000 s on two workers) many still to run.
    def one_done(err: str) -> bool:
        return any(int(n) >= 1 for n in _SWEEP_DONE.findall(err))

    r = _interrupt_when([sys.executable, "-m", "vibrodrill", "sweep", "m2", "90", "110", "--n", "40", "--t-end",
                         "1000", "--workers", "2", "--csv", "s.csv", "--progress"], one_done, "stderr", tmp_path)
    assert r.returncode == 130, r.stderr
    # besides the progress bar (its redraws end with \r), one line: what was interrupted and where it went
    said = [line for line in r.stderr.strip().splitlines() if not _SWEEP_DONE.search(line)]
    assert "Traceback" not in r.stderr and len(said) == 1, r.stderr
    assert "interrupted" in said[0] and "s.csv" in said[0]
    rows = (tmp_path / "s.csv").read_text().splitlines()
    assert len(rows) == 41  # a header and every point, the unfinished ones marked
    assert any(",true," in row for row in rows[1:]) and any("interrupted" in row for row in rows[1:])


def test_a_value_of_the_wrong_type_is_a_one_line_user_error_and_any_other_type_error_an_internal_one(
        tmp_path, capsys, monkeypatch):
    """The CLI's exit statuses under the one rule: an argument of the wrong type (ArgumentTypeError, the strict
    conversion's TypeError) is a user error like a ValueError, one line and status 2; a TypeError of a bug is not."""
    from vibrodrill._support import checks
    from vibrodrill.cli import run as run_command

    def wrong_type(*args, **kwargs):
        raise checks.wrong_type("rtol", "1e-8", "a real number")

    monkeypatch.setattr(run_command, "simulate", wrong_type)
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(tmp_path)]) == 2
    _one_line_error(capsys, "rtol = '1e-8' has type str: must be a real number")

    def bug(*args, **kwargs):
        raise TypeError("unsupported operand")

    monkeypatch.setattr(run_command, "simulate", bug)
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(tmp_path)]) == 1
    assert "internal error" in _one_line_error(capsys, "unsupported operand")
