#!/usr/bin/env bash
# SUNDIALS built as Debian meant it, once, into a cache folder; vibrodrill's CMake finds it there.
#
# Debian 12 ships SUNDIALS 6.4.1 compiled at -O0: debian/rules passes -DCMAKE_C_FLAGS=-fcommon, which replaces the
# CFLAGS that dpkg-buildflags exports (docs/upstream/debian-sundials-O0.md). This script takes Debian's own source
# package of the installed version (its patches applied by dpkg-source) and builds it with the flags Debian's rules
# ask for: dpkg-buildflags with hardening=+bindnow and -fcommon appended, CMAKE_BUILD_TYPE=None. One flag is the
# project's own: -ffp-contract=off, so that no multiply-add is fused and the results stay bitwise those of the -O0
# build on every architecture (a no-op on amd64's baseline instruction set, which has no FMA). Only what vibrodrill
# links is built: CVODE and ARKODE, shared, 64-bit indices, double precision (SUNDIALS always builds its serial
# vector, dense matrix and dense solver, with the few other core modules, which are small).
#
# The source comes through apt with a temporary source list in a temporary folder (the machine's apt
# configuration and lists are left untouched). Without network, apt, dpkg-dev or the installed libsundials-dev,
# the script says why and exits 3; vibrodrill then builds against the system library, and its configure step
# says so.
#
# Usage:
#   scripts/build_sundials.sh            build into the cache unless there; print the install prefix last
#   scripts/build_sundials.sh --prefix   print the install prefix this machine's build has (built or not)
# Environment: VIBRODRILL_CACHE (default ${XDG_CACHE_HOME:-$HOME/.cache}/vibrodrill), JOBS (default nproc).
set -euo pipefail

fail() {
  echo "build_sundials: $*; vibrodrill will use the system SUNDIALS" >&2
  exit 3
}

command -v dpkg-query >/dev/null 2>&1 || fail "not a Debian system (no dpkg-query)"
command -v dpkg-buildflags >/dev/null 2>&1 || fail "dpkg-buildflags missing (apt-get install dpkg-dev)"
version=$(dpkg-query -W -f '${Version}' libsundials-dev 2>/dev/null) || fail "libsundials-dev is not installed"
[ -n "$version" ] || fail "libsundials-dev is not installed"

# Debian's flags, exactly as its rules would have them with -fcommon appended rather than replacing CFLAGS;
# reproducible=-fixfilepath,-fixdebugpath leaves out the prefix maps of the build folder (debug paths only), so that
# the flags, and the cache key, do not depend on where this runs.
export DEB_BUILD_MAINT_OPTIONS="hardening=+bindnow reproducible=-fixfilepath,-fixdebugpath"
export DEB_CFLAGS_MAINT_APPEND="-fcommon -ffp-contract=off"
cflags="$(dpkg-buildflags --get CFLAGS) $(dpkg-buildflags --get CPPFLAGS)"
ldflags=$(dpkg-buildflags --get LDFLAGS)
cmake_args=(
  -DCMAKE_BUILD_TYPE=None
  "-DCMAKE_C_FLAGS=$cflags"
  "-DCMAKE_SHARED_LINKER_FLAGS=$ldflags"
  -DCMAKE_INSTALL_LIBDIR=lib
  -DBUILD_SHARED_LIBS=ON -DBUILD_STATIC_LIBS=OFF
  -DSUNDIALS_INDEX_SIZE=64 -DSUNDIALS_PRECISION=double
  -DBUILD_CVODE=ON -DBUILD_ARKODE=ON
  -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF
  -DBUILD_NVECTOR_MANYVECTOR=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF -DENABLE_LAPACK=OFF -DENABLE_KLU=OFF
  -DENABLE_PETSC=OFF -DENABLE_HYPRE=OFF -DENABLE_SUPERLUMT=OFF
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF -DSUNDIALS_TEST_DEVTESTS=OFF
)
# The key: the version, the flags and the options (the install prefix is added by CMake below, not keyed).
key=$(printf '%s\n' "$version" "${cmake_args[@]}" | sha256sum | cut -c1-12)
home=${HOME:-$(getent passwd "$(id -u)" | cut -d: -f6)}  # CI may run without HOME
cache=${VIBRODRILL_CACHE:-${XDG_CACHE_HOME:-$home/.cache}/vibrodrill}
prefix="$cache/sundials-$version-$key"
if [ "${1:-}" = "--prefix" ]; then
  echo "$prefix"
  exit 0
fi
stamp="$prefix/vibrodrill-build.txt"
if [ -f "$stamp" ]; then
  echo "build_sundials: cached: $(head -1 "$stamp")" >&2
  echo "$prefix"
  exit 0
fi

command -v apt-get >/dev/null 2>&1 || fail "no apt-get"
command -v dpkg-source >/dev/null 2>&1 || fail "dpkg-source missing (apt-get install dpkg-dev)"
command -v cmake >/dev/null 2>&1 || fail "no cmake"
command -v cc >/dev/null 2>&1 || fail "no C compiler (apt-get install gcc)"
mkdir -p "$cache"
exec 9>"$cache/.sundials.lock"
flock 9  # one build at a time per cache; a second caller waits, then finds the stamp
if [ -f "$stamp" ]; then
  echo "$prefix"
  exit 0
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/vibrodrill-sundials.XXXXXX")
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"  # apt's download sandbox user (_apt) must be able to enter it

# The mirror and the keyring of the machine's own Debian entry: apt's index targets name the site and suite.
read -r mirror suite < <(apt-get indextargets --format '$(SITE) $(CODENAME)' 'Identifier: Packages' \
  'Component: main' 2>/dev/null | grep -v -- '-security\|-updates\|-backports' | head -1) ||
  fail "no Debian 'deb' entry for the main component in apt's configuration"
keyring=$(dpkg -L debian-archive-keyring 2>/dev/null | grep '/debian-archive-keyring\.gpg$' | head -1) ||
  fail "the debian-archive-keyring package is not installed"
mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/none" "$work/src"
echo "deb-src [signed-by=$keyring] $mirror $suite main" >"$work/src.list"
apt_opts=(-o "Dir::Etc::SourceList=$work/src.list" -o "Dir::Etc::SourceParts=$work/none"
          -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -qq)
echo "build_sundials: fetching Debian's source of sundials $version from $mirror $suite" >&2
apt-get "${apt_opts[@]}" update >"$work/apt.log" 2>&1 || fail "apt-get update of the source list failed: $(tail -1 "$work/apt.log")"
# apt-get update exits 0 when an index could not be fetched, with a warning: the index itself is the test.
compgen -G "$work/lists/*_source_Sources*" >/dev/null ||
  fail "no source index from $mirror (no network?): $(grep -m1 -E '^(W|E):' "$work/apt.log" || true)"
(cd "$work/src" && apt-get "${apt_opts[@]}" source --download-only "sundials=$version" >>"$work/apt.log" 2>&1) ||
  fail "apt-get source sundials=$version failed: $(tail -1 "$work/apt.log")"
# apt checked the files against the signed index; dpkg-source applies Debian's patches (debian/patches/series).
(cd "$work/src" && dpkg-source -q -x ./*.dsc tree >>"$work/apt.log" 2>&1) || fail "dpkg-source -x failed"

echo "build_sundials: building CVODE and ARKODE with: $cflags" >&2
cmake -S "$work/src/tree" -B "$work/build" -G Ninja "${cmake_args[@]}" "-DCMAKE_INSTALL_PREFIX=$prefix" \
  "-DCMAKE_INSTALL_RPATH=$prefix/lib" >"$work/build.log" 2>&1 || fail "SUNDIALS configure failed: $work/build.log"
cmake --build "$work/build" --parallel "${JOBS:-$(nproc)}" >>"$work/build.log" 2>&1 ||
  { tail -20 "$work/build.log" >&2; fail "SUNDIALS build failed"; }
# Installed under a staging root first, then moved in place whole: an interrupted build leaves no half a prefix.
DESTDIR="$work/stage" cmake --install "$work/build" >>"$work/build.log" 2>&1 || fail "SUNDIALS install failed"
rm -rf "$prefix"
mv "$work/stage$prefix" "$prefix"
{
  echo "debian-source $version -O2"
  echo "flags: dpkg-buildflags (hardening=+bindnow) + -fcommon -ffp-contract=off"
  echo "CFLAGS: $cflags"
  echo "LDFLAGS: $ldflags"
  echo "patches: $(tr '\n' ' ' <"$work/src/tree/debian/patches/series")"
  echo "cmake: ${cmake_args[*]}"
} >"$prefix/vibrodrill-build.txt.tmp"
mv "$prefix/vibrodrill-build.txt.tmp" "$stamp"
echo "build_sundials: installed into $prefix" >&2
echo "$prefix"
