"""Check that the gate tools in this environment are at the versions of constraints/gates.txt.

Run by scripts/test.sh before the gates: a gate run with another version of its tool is not the gate the code
was written against. Exit status 1, with each mismatch and the command that installs the pinned versions.
"""

from __future__ import annotations

import re
import sys
from importlib import metadata
from pathlib import Path

CONSTRAINTS = Path(__file__).resolve().parent.parent / "constraints" / "gates.txt"


def pins(path: Path = CONSTRAINTS) -> dict[str, str]:
    """``{distribution: version}`` of every ``name==version`` line of the constraints file."""
    out: dict[str, str] = {}
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"([A-Za-z0-9_.\-]+)==([A-Za-z0-9_.+\-]+)", line)
        if m is None:
            raise ValueError(f"{path}: {line!r} is not a 'name==version' pin")
        out[m.group(1)] = m.group(2)
    return out


def mismatches(wanted: dict[str, str]) -> list[str]:
    """One line per pinned distribution that is missing or at another version here."""
    bad = []
    for name, version in wanted.items():
        try:
            have = metadata.version(name)
        except metadata.PackageNotFoundError:
            bad.append(f"{name}: not installed (pinned {version})")
            continue
        if have != version:
            bad.append(f"{name}: {have} installed, {version} pinned")
    return bad


def main() -> int:
    bad = mismatches(pins())
    if bad:
        print("gate tools differ from constraints/gates.txt:", *bad, sep="\n  ", file=sys.stderr)
        print("install the pinned versions: .venv/bin/python -m pip install -c constraints/gates.txt '.[test]'\n"
              "(or raise a pin on purpose, as constraints/gates.txt says)", file=sys.stderr)
        return 1
    print(f"{len(pins())} gate tools at their pinned versions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
