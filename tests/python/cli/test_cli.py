"""The main job end to end: `vibrodrill run` writes a summary and a figure."""

import json
import subprocess
import sys

from vibrodrill.cli import main


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")


def test_run_writes_summary_and_figure(tmp_path):
    out = tmp_path / "res"
    assert main(["run", "--t-end", "6", "--out", str(out)]) == 0
    # Fact: the file is strict JSON (no bare NaN / Infinity, which jq and JavaScript reject): the run's
    # non-finite settings (max_step = inf, "unbounded") are written as null.
    s = json.loads((out / "summary.json").read_text(), parse_constant=_reject_constant)
    assert s["settings"]["max_step"] is None
    assert s["natural_frequencies_rad_s"]["undamped"][0] > 29
    assert s["settings"]["method"] == "verner" and "non-stiff" in s["settings"]["method_choice"]  # auto
    text = (out / "summary.txt").read_text()
    assert text.startswith("natural frequencies") and "method: verner (auto: non-stiff" in text
    png = (out / "run.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000


def test_module_entry_point_and_bad_parameter(tmp_path):
    r = subprocess.run([sys.executable, "-m", "vibrodrill", "run", "--t-end", "1", "--no-plot", "--out",
                        str(tmp_path), "--set", "m1=-3"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "m1 = -3" in r.stderr
