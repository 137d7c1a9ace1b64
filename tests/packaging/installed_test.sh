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
         include/precon/learn/model.hpp lib/libprecon_core.a lib/libprecon_formats.a \
         lib/libprecon_present.a lib/cmake/precon/preconConfig.cmake \
         lib/cmake/precon/preconConfigVersion.cmake lib/pkgconfig/precon.pc \
         share/doc/precon/LICENSE; do
  [ -e "$prefix/$f" ] || { echo "FAIL: the install has no $f"; cat "$work/install.log"; exit 1; }
done
# No private header or library is installed: the program's own libraries
# (serve, tools) and their headers stay in the build.
if find "$prefix/include" -name '*.hpp' -path '*/src/*' | grep -q .; then
  echo "FAIL: a private header was installed"; exit 1
fi
for f in lib/libprecon_serve.a lib/libprecon_tools.a include/precon/serve \
         include/precon/tools include/precon/learn/prefix_index.hpp \
         include/precon/exec/evaluate.hpp include/precon/present/check_output.hpp; do
  [ ! -e "$prefix/$f" ] || { echo "FAIL: the install has $f"; exit 1; }
done
# The exported targets name no library by an absolute path (they would break
# on another machine): dependencies are imported targets.
if grep -nE '"/[^"]*\.(a|so)[";]|;/usr/' "$prefix"/lib/cmake/precon/preconTargets*.cmake; then
  echo "FAIL: an exported target links a library by its absolute path"; exit 1
fi
# The public API is the umbrella header and what it includes (the one list:
# include/precon/precon.hpp; docs/development.md, "The public API").
public=$(printf '%s\n' precon/precon.hpp
         sed -n 's|^#include "\(precon/[a-z_/]*\.hpp\)"$|\1|p' "$prefix/include/precon/precon.hpp")
is_public() { grep -qxF "$1" <<<"$public"; }
# Every installed header compiles on its own, from the installed tree alone:
# it includes only installed headers. (-H: the headers each one includes.)
for h in $(cd "$prefix/include" && find precon -name '*.hpp' | sort); do
  printf '#include "%s"\n' "$h" > "$work/one.cpp"
  "$cxx" -std=c++20 -fsyntax-only -H -I"$prefix/include" "$work/one.cpp" \
    2> "$work/includes.${h//\//_}" \
    || { cat "$work/includes.${h//\//_}"
         echo "FAIL: $h does not compile on its own against the installed headers"; exit 1; }
done
echo "ok: every installed header compiles on its own"
# Every other installed header is private: it says so for IWYU and names the
# public header that includes it, which does.
for h in $(cd "$prefix/include" && find precon -name '*.hpp' | sort); do
  pragma=$(grep -m1 '^// IWYU pragma: private' "$prefix/include/$h" || true)
  if is_public "$h"; then
    [ -z "$pragma" ] || { echo "FAIL: $h is public (precon.hpp includes it) but says: $pragma"; exit 1; }
    continue
  fi
  owner=$(sed -n 's|^// IWYU pragma: private, include "\(precon/[a-z_/]*\.hpp\)"$|\1|p' \
            <<<"$pragma")
  [ -n "$owner" ] || {
    echo "FAIL: $h is installed, not public (precon/precon.hpp does not include it), and has no"
    echo '      // IWYU pragma: private, include "precon/<public header>.hpp"'; exit 1; }
  is_public "$owner" || { echo "FAIL: $h: $owner is not a public header"; exit 1; }
  grep -q "/include/$h\$" "$work/includes.${owner//\//_}" \
    || { echo "FAIL: $h names $owner, which does not include it"; exit 1; }
done
echo "ok: $(wc -l <<<"$public") public headers; every other installed header is marked private"
# The consumers include only public headers.
for src in "$here"/consumer/*.cpp; do
  while read -r h; do
    is_public "$h" || { echo "FAIL: $(basename "$src") includes $h, which is not public"; exit 1; }
  done < <(sed -n 's|^#include [<"]\(precon/[^">]*\)[">]$|\1|p' "$src")
done
echo "ok: the consumers include only public headers"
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
# ... and the core library links alone: no expat, zlib, yaml-cpp, nlohmann
# or cpp-httplib on the link line.
"$cxx" -std=c++20 -O1 -I"$prefix/include" "$here/consumer/core_main.cpp" \
  "$prefix/lib/libprecon_core.a" -o "$work/core_alone" \
  || { echo "FAIL: precon_core does not link alone"; exit 1; }
"$work/core_alone" | grep -q "\[done\]"
echo "ok: precon_core links alone"

# pkg-config
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
pkg-config --exists precon
# shellcheck disable=SC2046
"$cxx" -std=c++20 -O1 "$here/consumer/main.cpp" -o "$work/pc_consumer" \
  $(pkg-config --cflags --libs precon)
"$work/pc_consumer" | grep -q "\[done\]"
echo "ok: pkg-config precon ($(pkg-config --modversion precon))"
