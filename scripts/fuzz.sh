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
for target in "${targets[@]}"; do
  work=$(mktemp -d)
  cp -r "fuzz/corpus/$target/." "$work/"
  echo "fuzz_$target: ${seconds}s"
  ./build-fuzz/fuzz/fuzz_$target "$work" -max_total_time="$seconds" -max_len=4096 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build-fuzz/" 2>&1 \
    | grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY)|Done [0-9]+ runs" || true
  rm -rf "$work"
  if ls build-fuzz/crash-* build-fuzz/leak-* build-fuzz/timeout-* >/dev/null 2>&1; then
    echo "fuzz_$target found a problem: $(ls build-fuzz/crash-* build-fuzz/leak-* build-fuzz/timeout-* 2>/dev/null)" >&2
    exit 1
  fi
done
