#!/usr/bin/env bash
# Builds and runs a small program that includes precon's source tree with
# add_subdirectory, as the README recommends: precon's tests, benchmarks,
# examples and program are not built, and GoogleTest, RapidCheck, Google
# Benchmark and CLI11 are not needed. Usage: subdirectory_test.sh SOURCE_DIR CXX
set -euo pipefail
source_dir=${1:?usage: subdirectory_test.sh SOURCE_DIR CXX}
cxx=${2:?usage: subdirectory_test.sh SOURCE_DIR CXX}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# No optimization, and a unity build (which precon's sources support): the test
# is about what add_subdirectory defines and links, and compiling precon's
# libraries at -O3 file by file again would be most of its time.
cmake -S "$here/consumer" -B "$work/build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
      -DCMAKE_BUILD_TYPE= -DCMAKE_UNITY_BUILD=ON -DPRECON_SOURCE_DIR="$source_dir" \
      -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_rapidcheck=ON \
      -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON \
      > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
for target in precon_core_tests precon_bench precon_cli session_example precon_tools; do
  if grep -q "build $target\b\|/$target:\|/lib$target\.a:" "$work/build/build.ninja"; then
    echo "FAIL: add_subdirectory defines precon's $target"; exit 1
  fi
done
echo "ok: add_subdirectory(precon) defines no test, benchmark, example, program or tools library"
# `all`: the consumer's programs and what they link, nothing else of precon's.
cmake --build "$work/build" > "$work/build.log" || { tail -50 "$work/build.log"; exit 1; }
if grep -q 'precon_tools\|src/tools/' "$work/build.log"; then
  echo "FAIL: add_subdirectory built precon's tools library"; exit 1
fi
"$work/build/consumer" | tee "$work/out"
grep -q "\[done\], model file with 2 demonstrations" "$work/out"
"$work/build/core_consumer" | grep -q "\[done\]"
echo "ok: add_subdirectory(precon): precon::precon and precon::precon_core"
