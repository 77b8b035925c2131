#!/usr/bin/env bash
# Set up a fresh Debian 12 machine: system libraries (SUNDIALS 6.4, Eigen, GoogleTest, Google Benchmark),
# a virtual environment in .venv, and vibrodrill installed into it with its runtime dependencies alone (numpy,
# matplotlib, tqdm). scripts/test.sh adds the test extras its gates need; the optional extras by use are
# [pandas], [xarray], [dask] and [all] (pip install ".[xarray]").
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
need=()
for pkg in libsundials-dev libeigen3-dev libgtest-dev libbenchmark-dev ninja-build cmake g++ python3-venv; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "== installing ${need[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "== creating .venv"
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
echo "== building and installing vibrodrill into .venv"
.venv/bin/python -m pip install -q .
.venv/bin/python -c "import vibrodrill; print('vibrodrill', vibrodrill.__version__, 'ready')"
