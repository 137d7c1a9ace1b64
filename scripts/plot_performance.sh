#!/usr/bin/env bash
# Runs the scale benchmarks and draws docs/performance.png (time and peak
# memory of learning against events, log-log) with gnuplot.
#
#   scripts/plot_performance.sh [BUILD_DIR] [quick|full]
#   PLOT_ONLY=1 scripts/plot_performance.sh   # redraw from the CSV files
#
# Writes docs/performance/*.csv (Google Benchmark's CSV), the .dat files
# plotted, and the plot.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh plot
build=${1:-build}
scale=${2:-full}
out=docs/performance
mkdir -p "$out"
# Google Benchmark's CSV wants the same counters in every row: one run each.
bench() {
  PRECON_BENCH_SCALE=$scale "$build/bench/precon_scale_bench" --benchmark_min_time=0.1 \
    --benchmark_filter="$1" --benchmark_out="$out/$2" --benchmark_out_format=csv
}
# PLOT_ONLY=1 redraws from the CSV files already there.
if [ -z "${PLOT_ONLY:-}" ]; then
  # The benchmarks are not in the build's `all` (bench/CMakeLists.txt).
  cmake --build "$build" --target precon_benchmarks
  bench 'BM_Parse|BM_LearnFromText' learning.csv
  bench 'BM_LearnDoubling' doubling.csv
  bench 'BM_PeakMemory' memory.csv
  bench 'BM_NextLatency' latency.csv
  bench 'BM_Execute|BM_CheckImitate' execution.csv
  bench 'BM_LiteralVsReal' literal.csv
fi

# The value of column NAME in a CSV row, by the header of FILE.
column() { grep -m1 '^name,' "$1" | tr -d '"' | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
learning=$out/learning.csv
memory=$out/memory.csv
c_time=$(column "$learning" real_time)
c_unit=$(column "$learning" time_unit)
c_events=$(column "$learning" events)
m_events=$(column "$memory" events)
m_peak=$(column "$memory" peak_MB)
m_file=$(column "$memory" file_MB)
for a in 10 50 200; do
  grep "^\"BM_LearnFromText/$a/" "$learning" | awk -F, -v t="$c_time" -v u="$c_unit" -v e="$c_events" '
    { s = $t; if ($u == "ms") s /= 1e3; else if ($u == "us") s /= 1e6; else if ($u == "ns") s /= 1e9;
      print $e, s }' >"$out/learn_a$a.dat"
  grep "^\"BM_PeakMemory/$a/" "$memory" | awk -F, -v e="$m_events" -v p="$m_peak" -v f="$m_file" \
    '{ print $e, $p, $f }' \
    >"$out/memory_a$a.dat"
done

gnuplot <<GNUPLOT
set terminal pngcairo size 1100,450 font ",10" noenhanced
set output "docs/performance.png"
set multiplot layout 1,2
set logscale xy
set grid
set key top left
set xlabel "events (primitive steps)"
set ylabel "seconds"
set title "Learning from text (parse + learn)"
plot "$out/learn_a10.dat" using 1:2 with linespoints title "A = 10", \
     "$out/learn_a50.dat" using 1:2 with linespoints title "A = 50", \
     "$out/learn_a200.dat" using 1:2 with linespoints title "A = 200", \
     "$out/learn_a50.dat" using 1:(\$1/1e7) with lines dashtype 2 title "10^7 events/s target"
set ylabel "MB"
set title "Peak resident memory while learning"
plot "$out/memory_a10.dat" using 1:2 with linespoints title "A = 10", \
     "$out/memory_a50.dat" using 1:2 with linespoints title "A = 50", \
     "$out/memory_a200.dat" using 1:2 with linespoints title "A = 200", \
     "$out/memory_a50.dat" using 1:(\$3+\$1*16/1e6) with lines dashtype 2 title "target: the file + 16 B/event (A = 50)"
unset multiplot
GNUPLOT
echo "wrote docs/performance.png and $out/*.csv"
