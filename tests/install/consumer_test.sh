#!/usr/bin/env bash
# cmake --install into a temporary prefix, then a consumer built against it twice: through the
# CMake package (find_package(cuspidal)) and through pkg-config; both must print "6 certified".
# The installed binary and Python module must answer too. Usage: consumer_test.sh BUILD_DIR SRC_DIR
set -euo pipefail
BUILD=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$BUILD" --prefix "$T/prefix" > "$T/install.log"
for f in bin/cuspidal lib/libcuspidal.so lib/cmake/cuspidal/cuspidalConfig.cmake lib/pkgconfig/cuspidal.pc \
         include/cuspidal/apps/analyses/engine/cusp_engine.hpp include/cuspidal/algebra/exact_number.hpp; do
  [ -e "$T/prefix/$f" ] || fail "not installed: $f"
done
[ "$("$T/prefix/bin/cuspidal" --version)" != "" ] || fail "installed binary"
"$T/prefix/bin/cuspidal" cusps --geometry zein2006 --L1 14.98 --json > "$T/cusps.json"
grep -q '"count": 6' "$T/cusps.json" || fail "installed binary's cusps"

cmake -S "$SRC/tests/install/consumer" -B "$T/cmake-build" -DCMAKE_PREFIX_PATH="$T/prefix" -DCMAKE_BUILD_TYPE=Release > "$T/cmake.log"
cmake --build "$T/cmake-build" > "$T/build.log" || { cat "$T/build.log"; fail "the CMake consumer does not build"; }
out=$("$T/cmake-build/consumer")
[ "$out" = "6 certified" ] || fail "CMake consumer printed '$out'"
echo "OK: find_package(cuspidal) consumer: $out"

export PKG_CONFIG_PATH="$T/prefix/lib/pkgconfig"
# shellcheck disable=SC2046
g++ -O1 -o "$T/pc-consumer" "$SRC/tests/install/consumer/main.cpp" $(pkg-config --cflags --libs cuspidal) \
  || fail "the pkg-config consumer does not build"
# No LD_LIBRARY_PATH: the .pc file gives the consumer an RPATH to the prefix.
out=$("$T/pc-consumer")
[ "$out" = "6 certified" ] || fail "pkg-config consumer printed '$out'"
echo "OK: pkg-config consumer: $out"

if [ -d "$T/prefix/lib/python3/dist-packages/cuspidal" ]; then
  py=${PYTHON:-/usr/bin/python3}
  n=$(PYTHONPATH="$T/prefix/lib/python3/dist-packages" "$py" -c 'import cuspidal; print(cuspidal.cusps("zein2006", "14.98")["count"])')
  [ "$n" = "6" ] || fail "installed Python module printed '$n'"
  echo "OK: installed Python module"
fi
