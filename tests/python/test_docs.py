"""The reliability page (docs/reliability.rst) names the tests behind each promise, by their path under tests/python:
every name must exist."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_test_the_reliability_page_names_exists():
    text = (ROOT / "docs" / "reliability.rst").read_text()
    named: list[tuple[str, str]] = []
    current = None
    # "test_x.py::test_a", then "::test_b" continuations refer to the last file named
    for m in re.finditer(r"``(?:((?:\w+/)?test_\w+\.py))?(?:::(test_\w+))?``", text):
        file, func = m.group(1), m.group(2)
        if file:
            current = file
            if not (ROOT / "tests" / "python" / file).exists():
                raise AssertionError(f"docs/reliability.rst names {file}, which does not exist")
        if func:
            assert current is not None, f"::{func} before any file"
            named.append((current, func))
    assert len(named) > 20
    missing = [f"{f}::{t}" for f, t in named if not re.search(rf"^def {t}\(", (ROOT / "tests" / "python" / f)
                                                                .read_text(), re.M)]
    assert not missing, f"docs/reliability.rst names tests that do not exist: {missing}"
