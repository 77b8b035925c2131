"""Every ``Examples`` section of the package's docstrings runs as printed (doctest), module by module: an example
that no longer runs, or whose shown output changed, fails here."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import vibrodrill

MODULES = sorted(
    m.name for m in pkgutil.walk_packages(vibrodrill.__path__, "vibrodrill.")
    if not m.name.startswith("vibrodrill._core") and ".cli" not in m.name and "__main__" not in m.name
)


def _tests(name: str) -> list[doctest.DocTest]:
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    return [t for t in finder.find(module, name) if t.examples and t.name.startswith(name)]


@pytest.mark.parametrize("name", ["vibrodrill", *MODULES])
def test_the_examples_of_a_module_run_as_printed(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # an example may write a file
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in _tests(name):
        runner.run(test)
    assert runner.failures == 0, f"{runner.failures} failing example(s) in {name} (see the output above)"
