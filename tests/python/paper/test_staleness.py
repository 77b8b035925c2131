"""The committed outputs are what the code produces now: docs/paper/REPRODUCTION.md, number by number.

The full check regenerates everything (``python scripts/regenerate.py check``, which runs
``vibrodrill paper --check docs/paper``); the suite regenerates the claims that need no impact scene (the linear
frequencies and the stick-slip cycle without impact, with the v_cr sweep: 33 runs of 60 s) and compares them with
the committed rows, each number to its printed digit or, for a reading that varies over the launches, by its range.
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path

import numpy as np

from vibrodrill._support.parallel import parallel_map
from vibrodrill.core.params import Params
from vibrodrill.paper import Config
from vibrodrill.paper.check import report_differences
from vibrodrill.paper.report import (
    COMMAND,
    Calibration,
    Launch,
    calibrate_v_cr,
    merge_rows,
    no_impact_claims,
    table_row,
)
from vibrodrill.paper.scenes import run_scene, scene_specs

DOCS = Path(__file__).resolve().parents[3] / "docs" / "paper"


def test_the_committed_reproduction_says_which_command_made_it():
    assert f"the committed copy in docs/paper by `{COMMAND}`" in (DOCS / "REPRODUCTION.md").read_text()


def test_the_committed_reproduction_holds_for_the_claims_without_impact():
    # Cross-check of a committed output against the code: the rows are recomputed from their own scenes (every
    # launch of the committed ensemble) and must match the committed ones, verdicts exactly, numbers within
    # their printed precision. Regenerate with the command in the file's first line when this fails.
    config, base = Config(), Params()
    wanted = {"no_impact"} | {f"vcr{v}" for v in config.vcr_grid}
    specs = [s for s in scene_specs(config, base) if s.name in wanted]
    done = parallel_map(partial(run_scene, config=config), specs, progress=False).results
    per_launch = []
    for k in config.launch_ids:
        scenes = {spec.name: s for spec, s in zip(specs, done) if spec.launch == k and s is not None}
        vcr_rows = [(v, scenes[f"vcr{v}"].summary) for v in config.vcr_grid]
        cal = Calibration(vcr_rows, [], *calibrate_v_cr(vcr_rows), math.nan)
        per_launch.append(no_impact_claims(base, Launch(k, scenes, cal, np.empty((0, 0)))))
    rows = merge_rows(per_launch, list(config.launch_ids), config.perturbation)
    fresh = "\n".join(table_row(r) for r in rows)
    committed = (DOCS / "REPRODUCTION.md").read_text()
    assert report_differences(committed, fresh, only=[r[0] for r in rows]) == []


def test_paper_check_says_a_report_with_a_changed_number_is_stale(tmp_path, capsys):
    # The full check's failure path, on the quick reproduction: a report whose normal frequency was edited is
    # found stale (exit 1), with the line that differs; nothing is written into the checked folder.
    from vibrodrill.cli import main

    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out), "--quick", "--quiet"]) == 0
    report = out / "REPRODUCTION.md"
    text = report.read_text()
    assert "29.37, 15.96 rad/s" in text
    report.write_text(text.replace("29.37, 15.96 rad/s", "29.47, 15.96 rad/s"))
    before = sorted(p.name for p in out.iterdir())
    capsys.readouterr()
    assert main(["paper", "--check", str(out), "--quick", "--quiet"]) == 1
    said = capsys.readouterr().out
    assert "is stale: 1 lines differ" in said and "29.47" in said and "29.37" in said
    assert sorted(p.name for p in out.iterdir()) == before
