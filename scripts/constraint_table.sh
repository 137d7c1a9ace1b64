#!/usr/bin/env bash
# The table of issue 16 (docs/performance.md, "The constraint model and
# check"): time and peak memory of each command on one generated log, for one
# or two precon binaries in the same run (side by side: each command runs
# with the first, then the second, so that the machine's load weighs on both
# alike). Prints a Markdown table.
#
#   scripts/constraint_table.sh [-a A] [-n N] PRECON [PRECON_BEFORE]
#
# Needs GNU time (/usr/bin/time, Debian's `time` package). Exit 2 for bad
# usage, 1 when a command fails.
set -euo pipefail
a=20
n=100000
while getopts "a:n:" opt; do
  case $opt in
    a) a=$OPTARG ;;
    n) n=$OPTARG ;;
    *) echo "usage: constraint_table.sh [-a A] [-n N] PRECON [PRECON_BEFORE]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
new=${1:-}
old=${2:-}
if [ -z "$new" ] || [ ! -x "$new" ] || { [ -n "$old" ] && [ ! -x "$old" ]; }; then
  echo "usage: constraint_table.sh [-a A] [-n N] PRECON [PRECON_BEFORE]" >&2
  exit 2
fi
if [ ! -x /usr/bin/time ]; then
  echo "constraint_table.sh: needs GNU time (/usr/bin/time)" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$new" generate -a "$a" -n "$n" --seed 1 > train.txt
head -n 1001 train.txt | tail -n 1000 > seq1k.txt
head -n 10001 train.txt | tail -n 10000 > seq10k.txt
events=$(grep -v '^#' train.txt | wc -w)
events1k=$(wc -w < seq1k.txt)
events10k=$(wc -w < seq10k.txt)

# "seconds MB" of one command.
measure() {
  local out
  if ! /usr/bin/time -f "%e %M" -o time.txt "$@" > out.txt 2> err.txt; then
    echo "constraint_table.sh: failed: $*" >&2
    tail -3 err.txt >&2
    exit 1
  fi
  read -r s kb < time.txt
  echo "$s $((kb / 1024))"
}

# One row: label, the events it covers, then the command's arguments after
# the binary; MODEL stands for the model file each binary learned (its own
# format).
row() {
  local label=$1 events_per=$2
  shift 2
  local cells="" tag=new
  for precon in "$new" ${old:+"$old"}; do
    local args=("${@//MODEL/model_$tag.json}")
    read -r s mb < <(measure "$precon" "${args[@]}")
    local rate
    rate=$(awk -v e="$events_per" -v s="$s" 'BEGIN { if (s > 0) printf "%.2f", e / s / 1e6; else printf "-" }')
    cells="$cells | $s s, $mb MB, $rate M events/s"
    tag=old
  done
  echo "| \`$label\`$cells |"
}

"$new" learn train.txt -o model_new.json > /dev/null
if [ -n "$old" ]; then "$old" learn train.txt -o model_old.json > /dev/null; fi

echo "log: precon generate -a $a -n $n --seed 1 ($events events; 1,000 sequences: $events1k events, 10,000: $events10k)"
echo
if [ -n "$old" ]; then
  echo "| command | $new | $old |"
  echo "|---|---|---|"
else
  echo "| command | $new |"
  echo "|---|---|"
fi
row "learn train.txt -o m.json" "$events" learn train.txt -o m.json
row "run train.txt" "$events" run train.txt
row "explain train.txt" "$events" explain train.txt
row "run train.txt --mode generalize" "$events" run train.txt --mode generalize
row "graph train.txt --precedence --format json" "$events" graph train.txt --precedence --format json
row "run m.json" "$events" run MODEL
row "run m.json --mode generalize" "$events" run MODEL --mode generalize
row "check m.json --file seq1k.txt (imitate)" "$events1k" check MODEL --file seq1k.txt --format json
row "check m.json --file seq1k.txt --mode generalize" "$events1k" check MODEL --file seq1k.txt --mode generalize --format json
row "check m.json --file seq10k.txt (imitate)" "$events10k" check MODEL --file seq10k.txt --format json
row "check m.json --file seq10k.txt --mode generalize" "$events10k" check MODEL --file seq10k.txt --mode generalize --format json
row "check m.json --file train.txt (imitate, all $n)" "$events" check MODEL --file train.txt --format json
row "check m.json --file train.txt --mode generalize" "$events" check MODEL --file train.txt --mode generalize --format json
