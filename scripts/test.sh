#!/usr/bin/env bash
# Every test and gate, in order, after installing the package with its test extras (pytest and the gates' tools):
# the C++ suite through CTest (plain CMake dev tree in build/dev), pytest on the
# installed package, ruff, mypy, stubtest of the compiled module against its stub, the documentation site with
# warnings as errors, and the C++ suite again under AddressSanitizer + UBSan (CMake preset "asan", build/asan).
# First it checks that the gate tools are at the versions of constraints/gates.txt (scripts/setup.sh installs them).
# Each gate prints a "=== gate:" header; the first failure stops the script and is named on the last line.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
gate="setup"
trap 'rc=$?; if [ "$rc" -ne 0 ]; then echo "=== FAILED gate: $gate (exit status $rc)" >&2; fi' EXIT
step() {
  gate="$1"
  echo
  echo "=== gate: $1"
}

step "test extras (pyproject's [test], gate tools at the versions of constraints/gates.txt)"
# The extras' requirements alone: the package itself is installed by scripts/setup.sh, and reinstalling it from
# the tree would rebuild the extension for nothing.
mkdir -p build
"$PY" scripts/extras.py test > build/test-requirements.txt
"$PY" -m pip install -q -c constraints/gates.txt -r build/test-requirements.txt
"$PY" scripts/check_pins.py

step "C++ tests (CTest, build/dev)"
cmake -S . -B build/dev -G Ninja -DCMAKE_BUILD_TYPE=Release -DVIBRODRILL_WERROR=ON >/dev/null
cmake --build build/dev --parallel 2
ctest --test-dir build/dev --output-on-failure --parallel 2

step "Python tests (pytest)"
"$PY" -m pytest -q

step "ruff (python tests bench examples)"
"$PY" -m ruff check python tests bench examples

step "mypy (the package)"
"$PY" -m mypy

step "stubtest (vibrodrill._core against _core.pyi)"
allowlist=python/bindings/stubtest-allowlist.txt
if [ -f "$allowlist" ]; then
  "$PY" -m mypy.stubtest vibrodrill._core --allowlist "$allowlist"
else
  "$PY" -m mypy.stubtest vibrodrill._core
fi

step "docs (Sphinx, warnings are errors)"
"$PY" -m sphinx -W --keep-going -q -b html docs docs/_build/html

step "C++ tests under ASan + UBSan (CMake preset asan, build/asan)"
cmake --workflow --preset asan

echo
echo "=== all gates passed"
