"""Every committed output names the command that made it, and that command still makes it
(scripts/regenerate.py): the paper's reproduction and the atlases."""

from __future__ import annotations

import importlib.util
import json
import shlex
from pathlib import Path

import pytest

from vibrodrill.cli import build_parser
from vibrodrill.core.params import Params
from vibrodrill.paper.report import COMMAND

ROOT = Path(__file__).resolve().parents[2]


def _regenerate():
    spec = importlib.util.spec_from_file_location("regenerate", ROOT / "scripts" / "regenerate.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_paper_is_regenerated_by_the_command_its_report_names():
    assert shlex.join(_regenerate().PAPER) == COMMAND


def test_the_atlas_commands_parse_and_continue_over_backslashes(tmp_path):
    listing = tmp_path / "commands.txt"
    listing.write_text("prose\n  vibrodrill atlas --out a --n 3 3 \\\n      --set gap=0.02\nmore prose\n"
                       "  vibrodrill atlas --out b\n")
    assert _regenerate().atlas_commands(listing) == [["vibrodrill", "atlas", "--out", "a", "--n", "3", "3", "--set",
                                                      "gap=0.02"], ["vibrodrill", "atlas", "--out", "b"]]


@pytest.mark.parametrize("command", _regenerate().atlas_commands(), ids=lambda c: c[c.index("--out") + 1])
def test_each_committed_atlas_was_made_by_its_listed_command(command):
    # Provenance: the listed command is one the CLI accepts now, and the atlas.json in its --out folder records
    # that command's grid, span, run length and parameters (the numbers themselves come from regenerating it).
    args = build_parser().parse_args(command[1:])
    done = json.loads((ROOT / args.out / "atlas.json").read_text())
    settings = done["settings"]
    assert settings["resolution"] == list(args.n)
    assert settings["ranges"] == {"beta": list(args.beta), "frequency_ratio": list(args.ratio)}
    assert settings["t_end"] == args.t_end
    want = Params()
    for assignment in args.set:
        name, value = assignment.split("=", 1)
        want = want.replace(**{name: float(value)})
    assert {k: done["base_params"][k] for k in ("gap", "v_cr", "c0", "k0")} == {
        k: getattr(want, k) for k in ("gap", "v_cr", "c0", "k0")}
