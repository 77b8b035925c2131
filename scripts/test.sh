#!/usr/bin/env bash
# Every test: the C++ suite through CTest (plain CMake dev tree in build/dev), then pytest on the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/dev -G Ninja -DCMAKE_BUILD_TYPE=Release -DVIBRODRILL_WERROR=ON >/dev/null
cmake --build build/dev --parallel 2
ctest --test-dir build/dev --output-on-failure --parallel 2
.venv/bin/python -m pytest -q
