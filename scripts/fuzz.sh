#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for the
# given number of seconds (default 600) on its corpus in fuzz/corpus/.
# A finding leaves a crash-* file in the tree's directory and fails; turn it
# into a regression test.
#
#   scripts/fuzz.sh [SECONDS] [PRESET]
#
# PRESET: `fuzz` (default: -O1 without assertions, as OSS-Fuzz builds, for
# long runs) or `asan` (the sanitizer stage's tree, which has the fuzz
# targets too: CI's 30-second smoke run builds nothing more).
set -euo pipefail
seconds=${1:-600}
preset=${2:-fuzz}
cd "$(dirname "$0")/.."
case "$preset" in
  fuzz | asan) tree=build-$preset ;;
  *) echo "fuzz.sh: the preset is fuzz or asan, not '$preset'" >&2; exit 2 ;;
esac
targets=(steps task model serve xes csv intervals binary)
cmake --preset "$preset" > /dev/null
# The fuzz targets and what they link, nothing else.
cmake --build --preset "$preset" --target "${targets[@]/#/fuzz_}"
# Two targets at a time (the machine has two cores; each fuzzer is one
# process): the same seconds per target, half the wall time. Each one's
# summary is printed whole, in the targets' order.
jobs=${FUZZ_JOBS:-$(nproc)}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run_one() {
  local target=$1 work
  work=$(mktemp -d)
  cp -r "fuzz/corpus/$target/." "$work/"
  "./$tree/fuzz/fuzz_$target" "$work" -max_total_time="$seconds" -max_len=4096 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$tree/" 2>&1 \
    | grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY)|Done [0-9]+ runs" || true
  rm -rf "$work"
}
running=0
for target in "${targets[@]}"; do
  run_one "$target" > "$out/$target" &
  running=$((running + 1))
  if (( running >= jobs )); then wait -n || true; running=$((running - 1)); fi
done
wait
for target in "${targets[@]}"; do
  echo "fuzz_$target: ${seconds}s"
  cat "$out/$target"
done
# Any finding fails the stage (compgen: true when a pattern matches; `ls` of
# several patterns fails when one of them matches nothing, which hid the
# findings until stop 44).
findings=$(compgen -G "$tree/crash-*"; compgen -G "$tree/leak-*"; compgen -G "$tree/timeout-*") || true
if [[ -n "$findings" ]]; then
  echo "fuzzing found a problem: $findings" >&2
  exit 1
fi
