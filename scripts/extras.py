"""Print the requirements of one of pyproject.toml's optional extras, one a line, with the extras it names of this
package itself (``vibrodrill[all]``) expanded: ``python scripts/extras.py test``. scripts/test.sh installs them
without reinstalling the package (which would rebuild its extension)."""

import sys
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]


def requirements(extra: str, extras: dict[str, list[str]], name: str) -> list[str]:
    out: list[str] = []
    for req in extras[extra]:
        if req.startswith(f"{name}["):
            for inner in req[len(name) + 1:].rstrip("]").split(","):
                out += requirements(inner.strip(), extras, name)
        elif req not in out:
            out.append(req)
    return out


if __name__ == "__main__":
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    if len(sys.argv) != 2 or sys.argv[1] not in project["optional-dependencies"]:
        sys.exit(f"usage: extras.py EXTRA, EXTRA one of {sorted(project['optional-dependencies'])}")
    print("\n".join(dict.fromkeys(requirements(sys.argv[1], project["optional-dependencies"], project["name"]))))
