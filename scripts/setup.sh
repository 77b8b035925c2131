#!/usr/bin/env bash
# Set up a fresh Debian 12 machine: system libraries (SUNDIALS 6.4, Eigen, GoogleTest, Google Benchmark),
# SUNDIALS once more from Debian's source package of the installed version, built as Debian meant it (-O2;
# scripts/build_sundials.sh, once, into ~/.cache/vibrodrill; without network the system's -O0 library is used and
# configure says so), a virtual environment in .venv, and vibrodrill installed into it with its runtime
# dependencies alone (numpy, matplotlib, tqdm). scripts/test.sh adds the test extras its gates need, the gate tools
# at the versions of constraints/gates.txt; the optional extras by use are [pandas], [xarray], [dask] and [all]
# (pip install ".[xarray]").
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
need=()
# dpkg-dev, gcc and xz-utils fetch, unpack and compile SUNDIALS' source package.
for pkg in libsundials-dev libeigen3-dev libgtest-dev libbenchmark-dev ninja-build cmake g++ gcc dpkg-dev xz-utils \
  python3-venv; do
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
echo "== SUNDIALS from Debian's source package at -O2 (built once into the cache)"
sundials=(-Ccmake.define.VIBRODRILL_SUNDIALS=auto)
if bash scripts/build_sundials.sh >/dev/null; then
  sundials=(-Ccmake.define.VIBRODRILL_SUNDIALS=debian-source)  # built: its absence later is an error
fi
.venv/bin/python -m pip install -q --upgrade pip
echo "== building and installing vibrodrill into .venv"
.venv/bin/python -m pip install -q "${sundials[@]}" .
.venv/bin/python -c "import vibrodrill; print('vibrodrill', vibrodrill.__version__, 'ready, SUNDIALS:', vibrodrill._core.SUNDIALS_BUILD)"
