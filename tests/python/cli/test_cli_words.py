"""The CLI's words: what a refusal says (unknown name with the nearest one, not a number, out of range), beta and
the frequency ratio through ``--set`` and the one hold rule, output folders made only after every check and the
same way for every option, a sweep without outputs that prints its table, a continuation that finds nothing and
says why, an unsettled run that says so, and ``--help`` with a description and examples for every command."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.cli import COMMANDS, EXAMPLES, build_parser, main
from vibrodrill.cli._assign import base_params

STICK_CYCLE = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)


def _error_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


# ---------------------------------------------------------------------------------------------- --set words


def test_set_beta_and_frequency_ratio_give_the_scene_of_params_with_ratios():
    """``--set beta= --set frequency_ratio=`` is ``Params.with_ratios`` (the one axis rule), under either hold."""
    items = ["gap=0.02", "v_cr=3", "beta=0.6", "frequency_ratio=0.75"]
    assert base_params(items) == STICK_CYCLE
    held = base_params(["beta=0.3"], hold="frequency_ratio")
    assert held == vd.Params().with_ratios(beta=0.3, hold="frequency_ratio")
    assert held.k2 != vd.Params().k2 and base_params(["beta=0.3"]).k2 == vd.Params().k2


def test_set_beta_with_m2_is_refused_naming_both():
    with pytest.raises(ValueError, match=r"--set beta= and --set m2= are out of range together"):
        base_params(["m2=150", "beta=0.6"])


def test_run_takes_set_beta_and_hold(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(out), "--set", "beta=0.3", "--hold",
                 "frequency_ratio"]) == 0
    import json

    params = json.loads((out / "summary.json").read_text())["params"]
    assert params["m2"] == pytest.approx(75.0) and params["k2"] != vd.Params().k2


def test_an_unknown_set_name_says_unknown_and_the_nearest_name(capsys):
    assert main(["run", "--t-end", "1", "--no-plot", "--set", "mass2=75"]) == 2
    line = _error_line(capsys)
    assert "unknown parameter 'mass2'" in line and "did you mean 'm2'?" in line and "out of range" not in line


def test_a_set_value_that_is_not_a_number_says_so_and_what_the_name_takes(capsys):
    assert main(["run", "--t-end", "1", "--no-plot", "--set", "m2=7O"]) == 2
    line = _error_line(capsys)
    assert "'7O' is not a number" in line and "striker mass [kg]" in line and "out of range" not in line


def test_a_set_value_out_of_range_says_out_of_range_with_the_range(capsys):
    assert main(["run", "--t-end", "1", "--no-plot", "--set", "m2=-5"]) == 2
    line = _error_line(capsys)
    assert "m2 = -5.0 is out of range" in line and "> 0" in line


# ---------------------------------------------------------------------------------------------- output folders


def test_a_refused_run_creates_no_output_folder(tmp_path, capsys):
    """``run --rtol 2`` is refused before anything is written, so its --out folder is never made."""
    out = tmp_path / "never"
    assert main(["run", "--t-end", "1", "--rtol", "2", "--out", str(out)]) == 2
    assert "rtol" in _error_line(capsys) and not out.exists()


def test_every_output_option_makes_a_missing_folder_the_same_way(tmp_path, capsys):
    """--csv, --plot and --out all write into folders that did not exist (made when they are written)."""
    csv, png = tmp_path / "a" / "b" / "x.csv", tmp_path / "c" / "x.png"
    assert main(["sweep", "m2", "90", "110", "--n", "2", "--t-end", "2", "--no-progress", "--csv", str(csv),
                 "--plot", str(png)]) == 0
    assert csv.is_file() and png.is_file()
    out = tmp_path / "d" / "e"
    assert main(["run", "--t-end", "1", "--no-plot", "--out", str(out)]) == 0
    assert (out / "summary.json").is_file()


def test_an_output_under_a_file_is_still_refused_before_the_sweep(tmp_path, capsys):
    a_file = tmp_path / "afile"
    a_file.write_text("x")
    assert main(["sweep", "m2", "90", "110", "--n", "2", "--csv", str(a_file / "sub" / "x.csv")]) == 2
    assert "is a file, not a folder" in _error_line(capsys)


# ---------------------------------------------------------------------------------------------- nothing blank


def test_sweep_without_outputs_prints_its_table_and_how_to_keep_it(capsys):
    assert main(["sweep", "m2", "90", "110", "--n", "3", "--t-end", "2", "--no-progress"]) == 0
    out = capsys.readouterr().out.splitlines()
    header = next(i for i, line in enumerate(out) if line.startswith("m2 "))
    rows = out[header + 1: header + 4]
    assert [float(r.split()[0]) for r in rows] == [90.0, 100.0, 110.0]
    assert "--csv FILE" in out[header + 4]


def test_continue_that_finds_no_orbit_says_why_at_each_value_and_writes_no_figure(tmp_path, capsys):
    """v_cr = 3, m2 = 150 over gap 20-25 mm: the striker never reaches the gap in the approach, at any value."""
    png = tmp_path / "c.png"
    assert main(["continue", "gap", "0.02", "0.025", "--n", "3", "--set", "v_cr=3", "--set", "m2=150",
                 "--no-progress", "--plot", str(png)]) == 0
    captured = capsys.readouterr()
    reasons = [line for line in captured.out.splitlines() if line.startswith("  no orbit at gap")]
    assert len(reasons) == 3 and all("no impact" in r for r in reasons)
    assert "figure not written: no orbit was found" in captured.err and not png.exists()


def test_a_short_run_is_labelled_unsettled_with_the_time_it_would_need(tmp_path, capsys):
    """5 s of the paper's case: the section's transient reaches into the measured window (t >= 2.5 s)."""
    assert main(["run", "--t-end", "5", "--no-plot", "--out", str(tmp_path)]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("regime:"))
    assert ("unsettled" in line or "have not settled" in line) and "at least --t-end" in line
    need = float(line.split("at least --t-end ")[1].split()[0])
    import json

    settled = json.loads((tmp_path / "summary.json").read_text())["settled"]
    assert need > 5.0 and settled["settled"] is False and settled["t_end_at_least"] == need


def test_a_settled_periodic_run_says_settled_not_unsettled():
    """A period-1 vibro-impact cycle (gap 10 mm, c0 = 6e4: the orbit tests' SLIP_CYCLE) over 60 s, and the same
    launch perturbed by 1e-12 (a fact of the attractor, not of one trajectory)."""
    from vibrodrill.cli.run import regime_line

    for y0 in ([0.0, 0.0, 0.0, 0.0], [1e-12, 0.0, 0.0, 0.0]):
        r = vd.simulate(vd.Params(gap=0.01, c0=60000.0), t_end=60.0, y0=y0)
        line = regime_line(vd.summarize(r), r)
        assert "repeats with period 1" in line and "settled over the window" in line and "unsettled" not in line


def test_irregular_motion_is_not_taken_for_a_transient():
    """The paper's case over 60 s is irregular (no repeating section, the atlas's chaotic/quasi-periodic box) but
    its tail does not trend: it is read as settled, from rest and from a launch 1e-12 off; over 20 s the build-up
    from rest still fills the window and the line says so."""
    from vibrodrill.cli.run import regime_line

    for y0 in ([0.0, 0.0, 0.0, 0.0], [1e-12, 0.0, 0.0, 0.0]):
        r = vd.simulate(vd.Params(), t_end=60.0, y0=y0)
        assert "unsettled" not in regime_line(vd.summarize(r), r)
        short = vd.simulate(vd.Params(), t_end=20.0, y0=y0)
        assert "unsettled: the section still grows" in regime_line(vd.summarize(short), short)


# ---------------------------------------------------------------------------------------------- --help


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    ap = build_parser()
    action = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_every_command_has_a_description_and_examples_in_its_help():
    parsers = _subparsers()
    assert set(parsers) == set(EXAMPLES) and len(parsers) == len(COMMANDS)
    for name, p in parsers.items():
        text = p.format_help()
        assert p.description and len(p.description) > 40, name
        assert "examples:" in text and f"vibrodrill {name}" in text.split("examples:")[1], name
        assert "(0." not in text and "default (" not in text, f"{name} --help shows a Python tuple"


def test_help_examples_parse():
    """Every example line of --help is a command the parser takes (each line joined with its continuation)."""
    for lines in EXAMPLES.values():
        joined = " ".join(line.split("#")[0].strip().rstrip("\\") for line in lines)
        for command in joined.split("vibrodrill ")[1:]:
            build_parser().parse_args(command.split())


def test_progress_bar_is_off_when_stderr_is_a_pipe_and_on_when_asked():
    """No carriage-return frames in a pipe by default; --progress draws the bar there all the same."""
    argv = [sys.executable, "-m", "vibrodrill", "sweep", "m2", "90", "110", "--n", "3", "--t-end", "1"]
    quiet = subprocess.run(argv, capture_output=True, text=True, check=True)
    asked = subprocess.run([*argv, "--progress"], capture_output=True, text=True, check=True)
    assert "sweep" not in quiet.stderr and "\r" not in quiet.stderr
    assert "sweep 3/3" in asked.stderr


def test_progress_default_draws_on_a_terminal_stream_only():
    from vibrodrill._support.parallel import Progress

    class Tty:
        def __init__(self, tty: bool) -> None:
            self.tty, self.text = tty, ""

        def isatty(self) -> bool:
            return self.tty

        def write(self, s: str) -> int:
            self.text += s
            return len(s)

        def flush(self) -> None:
            pass

    for tty in (True, False):
        stream = Tty(tty)
        with Progress(2, None, desc="work", stream=stream) as bar:  # type: ignore[arg-type]
            bar.step()
            bar.step()
        assert ("work 2/2" in stream.text) is tty
    np.testing.assert_equal(Path(__file__).exists(), True)


def test_progress_default_draws_in_a_jupyter_kernel(monkeypatch):
    """A Jupyter kernel's streams are pipes, yet a person watches the notebook: the default bar is drawn there."""
    import types

    from vibrodrill._support import parallel

    class ZMQInteractiveShell:  # the class name IPython's kernel shell has
        pass

    fake = types.ModuleType("IPython")
    fake.get_ipython = ZMQInteractiveShell  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "IPython", fake)

    class Pipe:
        def isatty(self) -> bool:
            return False

    assert parallel.person_watches(Pipe())  # type: ignore[arg-type]
    monkeypatch.delitem(sys.modules, "IPython")
    assert not parallel.person_watches(Pipe())  # type: ignore[arg-type]


def test_the_cli_regime_map_draws_the_atlas_box_with_beta_across(tmp_path, monkeypatch, capsys):
    """One box definition (analysis.grid.PAPER_BOX: beta 0.25-0.4, ratio 0.75-0.8) and one orientation (beta on
    the horizontal axis) for the CLI's map and the atlas."""
    import vibrodrill.plotting as plotting
    from vibrodrill.analysis.grid import PAPER_BOX

    seen = {}
    real = plotting.plot_regime_map

    def spy(res, x_axis, y_axis, ax=None, bands=None):
        seen.update(x=x_axis, y=y_axis, bands=bands)
        return real(res, x_axis, y_axis, ax=ax, bands=bands)

    monkeypatch.setattr(plotting, "plot_regime_map", spy)
    assert main(["regime-map", "--n", "2", "2", "--t-end", "2", "--no-progress", "--plot",
                 str(tmp_path / "m.png")]) == 0
    assert seen == {"x": "beta", "y": "frequency_ratio", "bands": PAPER_BOX}
