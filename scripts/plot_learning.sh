#!/usr/bin/env bash
# Runs the CaptainCook4D benchmark (scripts/captaincook_bench.py) and draws
# docs/learning.png with gnuplot: mistake detection, false alarms against
# recall, for precon (each mode) and the README's baselines.
#
#   scripts/plot_learning.sh [PRECON_BINARY] [DATA_FILE]
#   BENCH_ARGS="--confidence 0.9" scripts/plot_learning.sh build/precon
#   PLOT_ONLY=1 scripts/plot_learning.sh build/precon DATA_FILE   # redraw from DATA_FILE
#
# PRECON_BINARY defaults to build/precon. DATA_FILE (label, false-alarm rate,
# recall; the benchmark's --plot-data) is kept when given, else temporary.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh plot
precon=${1:-build/precon}
data=${2:-}
kept=${2:-}
out=docs/learning.png
if [ -z "$data" ]; then
  [ -z "${PLOT_ONLY:-}" ] || { echo "plot_learning: PLOT_ONLY=1 needs DATA_FILE" >&2; exit 2; }
  data=$(mktemp "${TMPDIR:-/tmp}/learning.XXXXXX.dat")
  trap 'rm -f "$data"' EXIT
fi
if [ -z "${PLOT_ONLY:-}" ]; then
  # shellcheck disable=SC2086  # BENCH_ARGS is a list of arguments
  /usr/bin/python3 scripts/captaincook_bench.py --precon "$precon" --plot-data "$data" ${BENCH_ARGS:-}
fi
[ -s "$data" ] || { echo "plot_learning: $data: no data" >&2; exit 2; }

# pngcairo when gnuplot has it (gnuplot-nox does), else the libgd png terminal.
if gnuplot -e 'set terminal' 2>&1 | grep -qw pngcairo; then
  terminal='pngcairo size 800,560 font ",10" noenhanced'
else
  terminal='png size 800,560 noenhanced'
fi

# Three series: generalize along its confidences (a curve, labelled by C;
# "default" for the row without --confidence), imitate once (it does not
# depend on C), and the README's baselines.
series=$(mktemp -d "${TMPDIR:-/tmp}/learning.XXXXXX")
trap 'rm -rf "$series"; [ -n "$kept" ] || rm -f "$data"' EXIT
awk '!/^#/ && $1 ~ /^precon_generalize/ {
       c = $1; sub(/^precon_generalize_confidence_/, "C=", c); if (c == "precon_generalize") c = "default";
       print $2, $3, c }' "$data" | sort -n > "$series/generalize.dat"
awk '!/^#/ && $1 == "precon_imitate" { print $2, $3, "imitate" }' "$data" > "$series/imitate.dat"
awk '!/^#/ && $1 !~ /^precon/ { print $2, $3, $1 }' "$data" > "$series/baselines.dat"

gnuplot <<GNUPLOT
set terminal $terminal
set output "$out"
set title "CaptainCook4D (development half): mistake detection, pooled over all recordings"
set xlabel "false alarms (% of normal recordings flagged)"
set ylabel "recall (% of order / missing-step mistakes flagged)"
set xrange [0:100]
set yrange [50:105]
set grid
set key bottom right box opaque
plot "$series/generalize.dat" using 1:2 with linespoints pointtype 7 pointsize 1.3 \
       title "precon generalize (--confidence C)", \
     "$series/generalize.dat" using 1:2:3 with labels offset char 0.5,-1 left rotate by -30 notitle, \
     "$series/imitate.dat" using 1:2 with points pointtype 9 pointsize 1.6 title "precon imitate", \
     "$series/baselines.dat" using 1:2 with points pointtype 5 pointsize 1.3 \
       title "baselines (README)", \
     "$series/baselines.dat" using 1:2:3 with labels offset char 1,1 left notitle
GNUPLOT
echo "wrote $out"
