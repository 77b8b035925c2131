"""Regenerate the committed outputs, each by its one named command, or check that they are current.

    python scripts/regenerate.py paper         # docs/paper: vibrodrill paper --out docs/paper (about 1 min)
    python scripts/regenerate.py atlas         # docs/atlas: every `vibrodrill atlas` command of commands.txt
    python scripts/regenerate.py performance   # docs/performance: the work-precision study and the stability map
                                               # (--no-run: copy bench/results there, run nothing)
    python scripts/regenerate.py check         # docs/paper against the code now (vibrodrill paper --check)
    python scripts/regenerate.py commands      # print the commands, run nothing

Run from the repository root with the project's venv (``.venv/bin/python scripts/regenerate.py ...``); the long
ones under ``nice -n 10`` on a shared machine. The suite checks a cheap subset of the same outputs
(tests/python/paper/test_staleness.py, tests/python/test_regenerate.py); ``check`` is the full comparison.
"""

from __future__ import annotations

import argparse
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: The command behind docs/paper (the report names it in its first line).
PAPER = ["vibrodrill", "paper", "--out", "docs/paper"]
#: The file that lists the commands behind docs/atlas, beside the time each took.
ATLAS_COMMANDS = ROOT / "docs" / "atlas" / "commands.txt"
#: The benchmarks behind docs/performance, each with the files of bench/results it copies there. Their tables
#: are measurements: each starts with the command, commit, date and machine that made it (bench/provenance.py).
PERFORMANCE = {
    ".venv/bin/python bench/work_precision.py --out bench/results": (
        "work_precision_summary.md", "crossovers.md", "work_precision.csv", "wp_*.png"),
    ".venv/bin/python bench/stability_map.py --out bench/results": ("stability_map.md", "stability_k0.png"),
    ".venv/bin/python bench/auto_rule.py --out bench/results": ("auto_rule.md",),
}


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


#: docs/performance.md's copies of generated tables: each between these markers, naming the file it copies.
_BEGIN = re.compile(r"<!-- generated: docs/performance/(\S+) .*-->\n")
_END = "<!-- end of generated -->"


def sync_generated(doc: str, folder: Path) -> str:
    """``doc`` with the text between each ``<!-- generated: docs/performance/NAME ... -->`` marker and the next
    ``<!-- end of generated -->`` replaced by the file ``folder/NAME``."""
    out, at = [], 0
    for m in _BEGIN.finditer(doc):
        end = doc.index(_END, m.end())
        out += [doc[at:m.end()], (folder / m.group(1)).read_text().rstrip("\n") + "\n"]
        at = end
    return "".join(out) + doc[at:]


def _performance(run: bool = True) -> int:
    """Run each benchmark of ``PERFORMANCE`` (unless ``run`` is false), then copy their tables and charts into
    docs/performance and rewrite docs/performance.md's copies of them. The copies come after every benchmark
    has run, so that each one records a clean commit."""
    results, docs = ROOT / "bench" / "results", ROOT / "docs" / "performance"
    for command in PERFORMANCE if run else ():
        print("$", command, flush=True)
        status = subprocess.call([sys.executable, *shlex.split(command)[1:]], cwd=ROOT)
        if status:
            return status
    for files in PERFORMANCE.values():
        for pattern in files:
            for f in sorted(results.glob(pattern)):
                shutil.copy2(f, docs / f.name)
    page = ROOT / "docs" / "performance.md"
    page.write_text(sync_generated(page.read_text(), docs))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("paper", "atlas", "performance", "check", "commands"))
    ap.add_argument("--no-run", action="store_true",
                    help="performance: copy bench/results into docs/performance without running the benchmarks")
    a = ap.parse_args(argv)
    if a.what == "commands":
        for argv_ in [PAPER, *atlas_commands()]:
            print(shlex.join(argv_))
        print(*PERFORMANCE, sep="\n")
        return 0
    if a.what == "performance":
        return _performance(run=not a.no_run)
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
