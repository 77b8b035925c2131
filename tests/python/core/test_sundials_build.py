"""Which SUNDIALS a run used, and that the choice changes no number.

scripts/build_sundials.sh builds Debian's source package of the installed SUNDIALS as Debian meant it (-O2) into
a cache folder; CMake links the core against it with an RPATH. Debian's own library is compiled at -O0. The same
extension runs on either (same version, same soname): LD_LIBRARY_PATH puts the system's under it, which is how
these tests compare the two side by side.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import vibrodrill as vd
from vibrodrill import _core

TESTS = Path(__file__).resolve().parent
ROOT = next(p for p in TESTS.parents if (p / "scripts" / "build_sundials.sh").is_file())
BITWISE = next(ROOT.glob("tests/python/**/test_bitwise.py"))


def cached_build() -> Path | None:
    """The install prefix of this machine's Debian-source build, when it has been built."""
    out = subprocess.run(["bash", str(ROOT / "scripts" / "build_sundials.sh"), "--prefix"],
                         capture_output=True, text=True, check=False)
    prefix = Path(out.stdout.strip().splitlines()[-1]) if out.returncode == 0 and out.stdout.strip() else None
    return prefix if prefix is not None and (prefix / "vibrodrill-build.txt").is_file() else None


def system_library_dir() -> Path | None:
    """The folder of the system's libsundials_arkode (Debian's package), or None."""
    out = subprocess.run(["dpkg", "-L", "libsundials-arkode5"], capture_output=True, text=True, check=False)
    libs = [Path(f) for f in out.stdout.split() if Path(f).name.startswith("libsundials_arkode.so")]
    return libs[0].parent if libs else None


def test_settings_name_the_sundials_library_the_process_loaded():
    """settings["sundials_build"] is the stamp beside the library the loader mapped (dladdr), or "system"."""
    r = vd.simulate(vd.Params(), t_end=0.5, t_eval=[])
    build = r.settings["sundials_build"]
    assert build == _core.SUNDIALS_BUILD
    stamp = Path(_core.sundials_library()).parent.parent / "vibrodrill-build.txt"
    if stamp.is_file():
        assert build == stamp.read_text().splitlines()[0] and build.startswith("debian-source ")
    else:
        assert build.startswith("system 6.")


def test_the_installed_extension_loads_the_cached_debian_source_build():
    """With the optimised build in the cache, the extension loads it (its RPATH), not the system's -O0 library of
    the same soname."""
    prefix = cached_build()
    if prefix is None or "LD_LIBRARY_PATH" in os.environ:
        pytest.skip("no Debian-source build in the cache (scripts/build_sundials.sh), or LD_LIBRARY_PATH overrides")
    assert Path(_core.sundials_library()).parent == prefix / "lib"
    assert _core.SUNDIALS_BUILD.startswith("debian-source ") and _core.SUNDIALS_BUILD.endswith(" -O2")


def test_the_system_O0_library_gives_the_28_bitwise_hashes_of_the_O2_build():
    """Cross-check: the same binary on Debian's -O0 library reproduces test_bitwise's hashes of every method and
    formulation, as the -O2 build does in test_bitwise itself (no contraction to FMA on either side)."""
    sysdir = system_library_dir()
    if not _core.SUNDIALS_BUILD.startswith("debian-source ") or sysdir is None:
        pytest.skip("one SUNDIALS only: nothing to compare with")
    code = (
        "import importlib.util as u, json, sys; s = u.spec_from_file_location('b', sys.argv[1]);"
        "b = u.module_from_spec(s); s.loader.exec_module(b); from vibrodrill import _core;"
        "print(json.dumps({'build': _core.SUNDIALS_BUILD, 'hashes': {k: b.run_hash(k.split('/')[0], "
        "no_impact=k.endswith('no_impact')) for k in b.EXPECTED}}))"
    )
    env = {**os.environ, "LD_LIBRARY_PATH": str(sysdir)}
    out = subprocess.run([sys.executable, "-c", code, str(BITWISE)], capture_output=True, text=True, env=env,
                         check=True)
    child = json.loads(out.stdout.splitlines()[-1])
    assert child["build"].startswith("system ")
    spec = importlib.util.spec_from_file_location("bitwise", BITWISE)
    assert spec is not None and spec.loader is not None
    bitwise = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bitwise)
    assert child["hashes"] == bitwise.EXPECTED  # the hashes test_bitwise holds the -O2 build to
