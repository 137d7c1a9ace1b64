#!/bin/bash
# Issue 32's targets side by side in one run (docs/performance.md, "Issue
# 32's targets in one run"): every command of its table on the same logs,
# CPU time (user + system, with the children's) the median of three runs,
# over the learn command on the same log, at N = 100,000 and, for the
# doubling, at N/8, N/4 and N/2 (`precon generate -a 20 --seed 1`; check:
# A = 50, 20,000 reversed sequences). With --benchmarks, also the in-process
# benchmarks of the same rows.
#
#   scripts/issue32_table.sh [BUILD_DIR] [--n N] [--benchmarks]
#
# Works in a temporary folder (removed at the end). Needs /usr/bin/python3
# (its getrusage: microseconds, where /usr/bin/time rounds to hundredths).
# Prints Markdown tables on stdout.
set -euo pipefail

build=build
n=100000
benchmarks=0
while [ $# -gt 0 ]; do
  case "$1" in
    --benchmarks) benchmarks=1 ;;
    --n) n=$2; shift ;;
    -*) echo "usage: $0 [BUILD_DIR] [--n N] [--benchmarks]" >&2; exit 2 ;;
    *) build=$1 ;;
  esac
  shift
done
precon=$(cd "$build" && pwd)/precon
bench=$(cd "$build" && pwd)/bench
[ -x "$precon" ] || { echo "$0: no program at $precon" >&2; exit 2; }
# The benchmarks are not in the build's `all` (bench/CMakeLists.txt).
if [ "$benchmarks" = 1 ]; then cmake --build "$build" --target precon_benchmarks > /dev/null; fi

work=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null || true; rm -rf "$work"' EXIT
cd "$work"

# CPU seconds of one run of "$@", its output discarded.
cpu() {
  /usr/bin/python3 -c '
import resource, subprocess, sys
subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print("%.3f" % (r.ru_utime + r.ru_stime))' "$@"
}
# Wall seconds until one run of "$@" prints its first line to a
# pseudo-terminal (as a user at a shell sees it), the rest of its output
# read and discarded.
first_line() {
  /usr/bin/python3 -c '
import os, pty, subprocess, sys, time
master, slave = pty.openpty()
start = time.perf_counter()
p = subprocess.Popen(sys.argv[1:], stdout=slave, stderr=subprocess.DEVNULL)
os.close(slave)
seen, first = b"", None
while True:
    try:
        chunk = os.read(master, 65536)
    except OSError:
        break
    if not chunk:
        break
    seen += chunk
    if first is None and b"\n" in seen:
        first = time.perf_counter() - start
p.wait()
print("%.3f" % (first if first is not None else time.perf_counter() - start))' "$@"
}
# The median of three.
median3() { { "$@"; "$@"; "$@"; } | sort -n | sed -n 2p; }
# CPU seconds of `precon web MODEL` until it prints its URL.
web_start() {
  "$precon" web "$1" --port 0 > web.out 2>&1 &
  local pid=$! ticks
  for _ in $(seq 600); do
    grep -q 'http://' web.out && break
    sleep 0.02
  done
  ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat")
  kill "$pid"
  wait "$pid" 2> /dev/null || true
  awk -v t="$ticks" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.3f\n", t / hz }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }'; }
minus() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a - b }'; }
yes_if() { awk "BEGIN { print ($1) ? \"**yes**\" : \"**no**\" }"; }

declare -A t   # t[row,N]: CPU seconds
rows=(learn run_json run_json_first run_json7 run_json7_first run_bin simulate steps eval learn7 eval7 report
      web serve merge merge_batch learn_bad check check_json)

# Every row at N demonstrations (check: the same 20,000 sequences against
# a model of N demonstrations of A = 50, learning as many events).
measure() {
  local N=$1
  "$precon" generate -a 20 -n "$N" --seed 1 -o log.txt > /dev/null
  "$precon" generate -a 20 -n "$N" --seed 7 -o log7.txt > /dev/null
  "$precon" learn log.txt -o m.json -q 2> /dev/null
  "$precon" learn log.txt -o m.bin -q 2> /dev/null
  "$precon" learn log7.txt -o m7.json -q 2> /dev/null
  local half=$((N / 2)) big=$((N * 9 / 10))
  head -$((half + 1)) log.txt > a.txt
  (head -1 log.txt; tail -n +$((half + 2)) log.txt) > b.txt
  "$precon" learn a.txt -o a.json -q 2> /dev/null
  "$precon" learn b.txt -o b.json -q 2> /dev/null
  sed -n "1,$((big + 1))p" log7.txt > big.txt
  (head -1 log7.txt; tail -n +$((big + 2)) log7.txt | grep -w b8 || true) > batch.txt
  "$precon" learn big.txt -o big.json -q 2> /dev/null
  "$precon" learn batch.txt -o batch.json -q 2> /dev/null
  "$precon" generate -a 50 -n "$N" --seed 1 -o log50.txt > /dev/null
  "$precon" learn log50.txt -o m50.json -q 2> /dev/null
  "$precon" generate -a 50 -n 20000 --seed 2 | grep -v '^#' |
    awk '{for (i = NF; i > 0; i--) printf "%s%s", $i, (i > 1 ? " " : "\n")}' > bad50.txt
  "$precon" generate -a 20 -n 1000 --seed 1 -o small.txt > /dev/null
  : > empty.txt
  echo '{"op":"next"}' > next.txt

  t[learn,$N]=$(median3 cpu "$precon" learn log.txt -o x.json -q)
  t[run_json,$N]=$(median3 cpu "$precon" run m.json)
  t[run_json_first,$N]=$(median3 first_line "$precon" run m.json)
  t[run_json7,$N]=$(median3 cpu "$precon" run m7.json)
  t[run_json7_first,$N]=$(median3 first_line "$precon" run m7.json)
  t[run_bin,$N]=$(median3 cpu "$precon" run m.bin)
  t[simulate,$N]=$(median3 cpu "$precon" simulate log.txt --trials 10000)
  # simulate's steps: the same trials on the same generator's task of 1,000
  # demonstrations, whose log costs little.
  t[steps,$N]=$(median3 cpu "$precon" simulate small.txt --trials 10000)
  t[eval,$N]=$(median3 cpu "$precon" eval log.txt)
  t[learn7,$N]=$(median3 cpu "$precon" learn log7.txt -o x.json -q)
  t[eval7,$N]=$(median3 cpu "$precon" eval log7.txt)
  t[report,$N]=$(median3 cpu "$precon" report log.txt -o r.html)
  report_kb[$N]=$(($(stat -c %s r.html) / 1024))
  t[web,$N]=$(median3 web_start m.json)
  t[serve,$N]=$(median3 cpu sh -c "\"$precon\" serve m.json < next.txt")
  t[merge,$N]=$(median3 cpu "$precon" merge a.json b.json -o ab.json)
  merge_same[$N]=$(cmp -s ab.json m.json && echo yes || echo no)
  t[merge_batch,$N]=$(median3 cpu "$precon" merge big.json batch.json -o bb.json)
  local runs
  mapfile -t runs < <(for _ in 1 2 3; do cpu "$precon" learn bad50.txt -o x.json -q; done)
  learn_bad_runs+=("${runs[@]}")
  t[learn_bad,$N]=$(printf '%s\n' "${runs[@]}" | sort -n | sed -n 2p)
  local empty
  empty=$(median3 cpu "$precon" check m50.json --file empty.txt --mode generalize)
  t[check,$N]=$(minus "$(median3 cpu "$precon" check m50.json --file bad50.txt --mode generalize)" "$empty")
  t[check_json,$N]=$(minus "$(median3 cpu "$precon" check m50.json --file bad50.txt --mode generalize --format json)" "$empty")
  check_empty[$N]=$empty
}

declare -A report_kb merge_same check_empty
learn_bad_runs=()  # every run of learning bad50.txt, at every N
sizes=($((n / 8)) $((n / 4)) $((n / 2)) "$n")
for N in "${sizes[@]}"; do measure "$N"; done

N=$n
L=${t[learn,$N]}
# Learning bad50.txt does not depend on N: the median of all its runs.
B=$(printf '%s\n' "${learn_bad_runs[@]}" | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
echo "| at N = $N (A = 20; check: A = 50) | CPU s | over learn ($L s) | target | met? |"
echo "|---|---|---|---|---|"
echo "| \`run m.json\`: wall time to its first line on a terminal (two threads read the file) | ${t[run_json_first,$N]} | | the first step printed in < 0.1 s | $(yes_if "${t[run_json_first,$N]} < 0.1") |"
echo "| \`run m.json\`, the whole run in CPU time (two threads) | ${t[run_json,$N]} | $(ratio "${t[run_json,$N]}" "$L") | (the target is the row above) | |"
echo "| \`run m7.json\` (\`--seed 7\`: behaviors removed): its first line | ${t[run_json7_first,$N]} | | the first step printed in < 0.1 s | $(yes_if "${t[run_json7_first,$N]} < 0.1") |"
echo "| \`run m7.json\`, the whole run in CPU time | ${t[run_json7,$N]} | | (the row above) | |"
echo "| \`run m.bin\` (the binary form; the process: start, load, run) | ${t[run_bin,$N]} | $(ratio "${t[run_bin,$N]}" "$L") | (loading ≤ 0.1 × learn: \`--benchmarks\`, BM_LoadModelBinaryFile over BM_LearnLogText) | |"
echo "| \`simulate log.txt --trials 10000\` | ${t[simulate,$N]} | $(ratio "${t[simulate,$N]}" "$L") | ≤ 2 × learn + the steps (${t[steps,$N]} s: the same trials on 1,000 demonstrations) | $(yes_if "${t[simulate,$N]} <= 2 * $L + ${t[steps,$N]}") |"
echo "| \`eval log.txt\` | ${t[eval,$N]} | $(ratio "${t[eval,$N]}" "$L") | ≤ 2 × learn | $(yes_if "${t[eval,$N]} <= 2 * $L") |"
echo "| \`eval log7.txt\` (\`--seed 7\`: choices), over learning log7.txt (${t[learn7,$N]} s) | ${t[eval7,$N]} | $(ratio "${t[eval7,$N]}" "${t[learn7,$N]}") | ≤ 2 × learn | $(yes_if "${t[eval7,$N]} <= 2 * ${t[learn7,$N]}") |"
echo "| \`report log.txt -o r.html\` (${report_kb[$N]} KB) | ${t[report,$N]} | $(ratio "${t[report,$N]}" "$L") | ≤ 2 MB, ≤ 2 × learn | $(yes_if "${t[report,$N]} <= 2 * $L && ${report_kb[$N]} <= 2048") |"
echo "| \`web m.json\` until its URL | ${t[web,$N]} | $(ratio "${t[web,$N]}" "$L") | ≤ learn + 0.2 s | $(yes_if "${t[web,$N]} <= $L + 0.2") |"
echo "| \`serve m.json\`, one \`next\` | ${t[serve,$N]} | $(ratio "${t[serve,$N]}" "$L") | ≤ learn + 0.2 s | $(yes_if "${t[serve,$N]} <= $L + 0.2") |"
echo "| \`merge a.json b.json\` (the halves; byte-identical to \`m.json\`: ${merge_same[$N]}) | ${t[merge,$N]} | $(ratio "${t[merge,$N]}" "$L") | from the statistics | |"
echo "| \`merge big.json batch.json\` (\`--seed 7\`: the first 90%, then the rest's with b8) | ${t[merge_batch,$N]} | | from the statistics | |"
echo "| \`check m50.json --file bad50.txt --mode generalize\`, less an empty file (${check_empty[$N]} s), over learning bad50.txt (${B} s: the median of its ${#learn_bad_runs[@]} runs, the same file at every N) | ${t[check,$N]} | $(ratio "${t[check,$N]}" "$B") | ≤ 4 × | $(yes_if "${t[check,$N]} <= 4 * $B") |"
echo "| the same, \`--format json\` | ${t[check_json,$N]} | $(ratio "${t[check_json,$N]}" "$B") | ≤ 4 × | $(yes_if "${t[check_json,$N]} <= 4 * $B") |"
echo
echo "The doubling: CPU s at N/8 ... N, and t(N) / t(N/2)."
echo
echo "| row | ${sizes[0]} | ${sizes[1]} | ${sizes[2]} | ${sizes[3]} | t(N) / t(N/2) |"
echo "|---|---|---|---|---|---|"
for row in "${rows[@]}"; do
  echo "| $row | ${t[$row,${sizes[0]}]} | ${t[$row,${sizes[1]}]} | ${t[$row,${sizes[2]}]} | ${t[$row,${sizes[3]}]} | $(ratio "${t[$row,${sizes[3]}]}" "${t[$row,${sizes[2]}]}") |"
done
if [ -x "$bench/precon_scale_bench" ]; then
  "$precon" generate -a 20 -n "$n" --seed 1 -o log.txt > /dev/null
  echo
  echo "Learning's peak with the statistics (\`precon_scale_bench --constraints-peak\`: baseline, peak, file bytes, events): $("$bench/precon_scale_bench" --constraints-peak log.txt 2> /dev/null | tail -1)"
fi

if [ "$benchmarks" = 1 ]; then
  echo
  echo '```text'
  PRECON_BENCH_SCALE=full "$bench/precon_scale_bench" \
    --benchmark_filter='BM_((Learn|Eval|Simulate|Report)Doubling/20/|CheckBrokenOrders/)' 2>&1 |
    grep '^BM_' | tr ' ' '\n' | grep -E '^BM_|ratio=|over_learn=|_N=' | paste -sd' ' |
    sed 's/ BM_/\nBM_/g'
  "$bench/precon_model_file_bench" \
    --benchmark_filter='BM_(LoadModelFile|LoadModelBinaryFile|LearnLogText)/(12500|25000|50000|100000|1000000)$' 2>&1 |
    grep '^BM_'
  echo '```'
fi
