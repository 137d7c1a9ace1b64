#!/usr/bin/env bash
# Installs a built precon into a fresh prefix, then builds and runs a small
# program against the installed tree, with find_package(precon) and with
# pkg-config. Usage: installed_test.sh BUILD_DIR CXX
set -euo pipefail
build=${1:?usage: installed_test.sh BUILD_DIR CXX}
cxx=${2:?usage: installed_test.sh BUILD_DIR CXX}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in bin/precon include/precon/precon.hpp include/precon/version.hpp \
         include/precon/learn/model.hpp lib/libprecon_core.a lib/libprecon_io.a \
         lib/libprecon_tools.a lib/cmake/precon/preconConfig.cmake \
         lib/cmake/precon/preconConfigVersion.cmake lib/pkgconfig/precon.pc \
         share/doc/precon/LICENSE; do
  [ -e "$prefix/$f" ] || { echo "FAIL: the install has no $f"; cat "$work/install.log"; exit 1; }
done
# No private header is installed.
if find "$prefix/include" -name '*.hpp' -path '*/src/*' | grep -q .; then
  echo "FAIL: a private header was installed"; exit 1
fi
"$prefix/bin/precon" --version | grep -q "^precon [0-9]" || { echo "FAIL: precon --version"; exit 1; }
echo "ok: installed into $prefix"

# find_package(precon)
cmake -S "$here/consumer" -B "$work/cmake" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/cmake" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/cmake/consumer" | tee "$work/out"
grep -q "\[done\], model file with 2 demonstrations" "$work/out"
"$work/cmake/core_consumer" | grep -q "\[done\]"
echo "ok: find_package(precon): precon::precon and precon::precon_core"

# The core alone compiles without nlohmann/json: the headers it includes.
"$cxx" -std=c++20 -H -fsyntax-only -I"$prefix/include" "$here/consumer/core_main.cpp" \
  2> "$work/headers"
if grep -q nlohmann "$work/headers"; then
  echo "FAIL: the core headers include nlohmann/json:"; grep nlohmann "$work/headers" | head; exit 1
fi
echo "ok: the core headers do not include nlohmann/json"

# pkg-config
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
pkg-config --exists precon
# shellcheck disable=SC2046
"$cxx" -std=c++20 -O1 "$here/consumer/main.cpp" -o "$work/pc_consumer" \
  $(pkg-config --cflags --libs precon)
"$work/pc_consumer" | grep -q "\[done\]"
echo "ok: pkg-config precon ($(pkg-config --modversion precon))"
