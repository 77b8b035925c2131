"""Regenerate the committed outputs, each by its one named command, or check that they are current.

    python scripts/regenerate.py paper         # docs/paper: vibrodrill paper --out docs/paper (about 1 min)
    python scripts/regenerate.py atlas         # docs/atlas: every `vibrodrill atlas` command of commands.txt
    python scripts/regenerate.py check         # docs/paper against the code now (vibrodrill paper --check)
    python scripts/regenerate.py commands      # print the commands, run nothing

Run from the repository root with the project's venv (``.venv/bin/python scripts/regenerate.py ...``); the long
ones under ``nice -n 10`` on a shared machine. The suite checks a cheap subset of the same outputs
(tests/python/paper/test_staleness.py, tests/python/test_regenerate.py); ``check`` is the full comparison.
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: The command behind docs/paper (the report names it in its first line).
PAPER = ["vibrodrill", "paper", "--out", "docs/paper"]
#: The file that lists the commands behind docs/atlas, beside the time each took.
ATLAS_COMMANDS = ROOT / "docs" / "atlas" / "commands.txt"


def atlas_commands(path: Path = ATLAS_COMMANDS) -> list[list[str]]:
    """Every ``vibrodrill atlas ...`` command of the atlas folder's commands.txt (a trailing backslash continues
    a command on the next line), as argument lists."""
    commands, pending = [], ""
    for line in path.read_text().splitlines():
        text = line.strip()
        if pending:
            pending += " " + text
        elif text.startswith("vibrodrill atlas "):
            pending = text
        else:
            continue
        if pending.endswith("\\"):
            pending = pending[:-1].rstrip()
            continue
        commands.append(shlex.split(pending))
        pending = ""
    return commands


def _run(argv: list[str]) -> int:
    """Run one ``vibrodrill`` command with this interpreter, from the repository root."""
    print("$", shlex.join(argv), flush=True)
    return subprocess.call([sys.executable, "-m", "vibrodrill", *argv[1:]], cwd=ROOT)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("paper", "atlas", "check", "commands"))
    a = ap.parse_args(argv)
    if a.what == "commands":
        for argv_ in [PAPER, *atlas_commands()]:
            print(shlex.join(argv_))
        return 0
    if a.what == "paper":
        return _run(PAPER)
    if a.what == "check":
        return _run(["vibrodrill", "paper", "--check", "docs/paper"])
    status = 0
    for command in atlas_commands():
        status = status or _run(command)
    return status


if __name__ == "__main__":
    sys.exit(main())
