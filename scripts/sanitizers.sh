#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (the
# `asan` preset: clang, -O0, -Werror), but for the tests labelled slow.* and
# the scripts that run no program of precon's (the asan test preset's
# exclude): CI's second stage and `make asan`. The same tree holds the
# program (CI compares its outputs with g++'s) and the fuzz targets (CI
# fuzzes them next): one sanitized clang build for the three, where there
# were three builds (docs/development.md, "CI times").
#
#   scripts/sanitizers.sh [COST_HINTS]
#
# COST_HINTS: a CTestCostData.txt (the plain build's) that orders the tests,
# longest first, in a fresh build-asan (docs/development.md, "CI times").
#
# Six things keep it short without leaving out a test of precon's code:
# - clang, not g++: a sanitized unity batch compiles in a third to a half of
#   g++'s time at -O0 (g++ stays the compiler of `make test`, whose build CI
#   makes with -Werror);
# - the programs are linked without PIE: a sanitized program's 1.4 million
#   relative relocations cost half of its 0.25 s start, and every test and
#   every precon the CLI tests run pays that start;
# - by lld (Debian's lld, which `scripts/setup.sh test` installs; gold, of
#   binutils, where it is missing): a sanitized test program of 150 MB links
#   in 1.6 CPU-seconds instead of GNU ld's 4.3 (gold's 2.3), and it links 36;
# - debug information is line tables only: what a sanitizer's report names
#   (functions, files and lines) for less compile time;
# - scripts/batched_ctest.py runs each test program's cases in a few
#   processes rather than one a case (the same tests, timeouts and skips);
# - the RapidCheck properties try 25 random cases instead of 100 (unless
#   RC_PARAMS names max_success): memory errors show on the first cases of
#   a property as well as on the last; `make test` tries all 100. A
#   property may still discard 1,000 cases before it gives up, as with 100
#   (max_discard_ratio 40 instead of 10): some discard many small ones.
set -euo pipefail
cd "$(dirname "$0")/.."
hints="${1:-}"

linker=gold
if command -v ld.lld > /dev/null; then linker=lld; fi
cmake --preset asan "-DCMAKE_EXE_LINKER_FLAGS=-no-pie -fuse-ld=$linker" \
  "-DCMAKE_MODULE_LINKER_FLAGS=-fuse-ld=$linker" > /dev/null
cmake --build --preset asan

rc_params="${RC_PARAMS:-}"
case " $rc_params " in
  *" max_success="*) ;;
  *) rc_params="${rc_params:+$rc_params }max_success=25 max_discard_ratio=40" ;;
esac
RC_PARAMS="$rc_params" ./scripts/batched_ctest.py -j2 ${hints:+--cost-hints "$hints"} -- --preset asan
