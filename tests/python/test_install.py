"""The install as the README promises it: setup.sh installs the runtime package alone, test.sh the [test] extras
its gates need; the optional extras by use exist and reach the packages the optional-import helper names; the
LICENSE is the licence pyproject declares; CITATION.cff and CHANGELOG.md carry the package's version, and the
citation names the paper by its title."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import vibrodrill as vd
from vibrodrill._support.optional import _INSTALL

ROOT = Path(__file__).resolve().parents[2]
tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
PAPER = ROOT.parent / "shared" / "paper"


def _pip_installs(script: str) -> list[str]:
    return re.findall(r'pip install -q [^\n]*?("?\.(?:\[[a-z,]+\])?"?)\s*$', (ROOT / script).read_text(), re.M)


def test_setup_installs_the_runtime_package_and_test_adds_the_test_extras():
    assert _pip_installs("scripts/setup.sh") == ["."]
    test_sh = (ROOT / "scripts" / "test.sh").read_text()
    assert _pip_installs("scripts/test.sh") == []  # the package itself is setup.sh's: no second build
    assert "scripts/extras.py test > build/test-requirements.txt" in test_sh
    assert "pip install -q -c constraints/gates.txt -r build/test-requirements.txt" in test_sh


def test_the_test_requirements_are_the_test_extra_with_its_own_extras_expanded():
    """scripts/extras.py prints [test] with vibrodrill[all] replaced by the requirements of pandas, xarray, dask."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "extras.py"), "test"], capture_output=True,
                         text=True, check=True).stdout.split()
    extras = PYPROJECT["project"]["optional-dependencies"]
    own = [r for r in extras["test"] if not r.startswith("vibrodrill[")]
    inner = [r for name in ("pandas", "xarray", "dask") for r in extras[name]]
    assert set(out) == set(own) | set(inner) and len(out) == len(set(out))
    assert not any(r.startswith("vibrodrill") for r in out)
    runtime = {re.split(r"[<>=\[ ]", d)[0] for d in PYPROJECT["project"]["dependencies"]}
    assert runtime == {"numpy", "matplotlib", "tqdm"}  # no test tool, no dataframe or cluster library


def test_the_extras_by_use_name_what_the_install_hints_say():
    extras = PYPROJECT["project"]["optional-dependencies"]
    assert {"pandas", "xarray", "dask", "all", "test"} <= set(extras)
    assert set(extras["all"]) == {"vibrodrill[pandas,xarray,dask]"} and "vibrodrill[all]" in extras["test"]
    for module in ("pandas", "xarray", "dask"):
        assert any(d.startswith(module) for d in extras[module]), module
        assert f"vibrodrill[{module}]" in _INSTALL[module]


def test_license_file_is_the_declared_licence():
    assert PYPROJECT["project"]["license"]["text"] == "BSD-3-Clause"
    assert (ROOT / "LICENSE").read_text().startswith("BSD 3-Clause License")


def test_citation_and_changelog_carry_the_version_and_the_paper_title():
    cff = (ROOT / "CITATION.cff").read_text()
    assert re.search(rf"^version: {re.escape(vd.__version__)}$", cff, re.M)
    assert f"## {vd.__version__} " in (ROOT / "CHANGELOG.md").read_text()
    title = "A self-excited system for percussive-rotary drilling"
    assert f'title: "{title}"' in cff
    copies = list(PAPER.glob("*.txt")) if PAPER.is_dir() else []
    for copy in copies:  # the project's copy of the paper, where this checkout has it beside it
        assert title.upper() in copy.read_text().upper()
    assert vd.__version__ == "0.3.0"
