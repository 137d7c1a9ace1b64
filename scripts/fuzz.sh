#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for the
# given number of seconds (default 600) on its corpus in fuzz/corpus/.
# A finding leaves a crash-* file and fails; turn it into a regression test.
set -euo pipefail
seconds=${1:-600}
cd "$(dirname "$0")/.."
targets=(steps task model serve xes csv intervals binary)
cmake --preset fuzz > /dev/null
# The fuzz targets and what they link, nothing else.
cmake --build --preset fuzz --target "${targets[@]/#/fuzz_}"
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
  ./build-fuzz/fuzz/fuzz_$target "$work" -max_total_time="$seconds" -max_len=4096 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build-fuzz/" 2>&1 \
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
findings=$(compgen -G 'build-fuzz/crash-*'; compgen -G 'build-fuzz/leak-*'; compgen -G 'build-fuzz/timeout-*') || true
if [[ -n "$findings" ]]; then
  echo "fuzzing found a problem: $findings" >&2
  exit 1
fi
