#!/usr/bin/env bash
# Runs every thesis scenario, a set of random tasks and a few generated logs
# through two precon binaries and fails if any output differs by a single
# byte: the same input and seed give the same output everywhere. Two uses:
# two compilers (CI: g++ against clang), and two versions of precon (a change
# that must not alter an output: docs/performance.md).
set -euo pipefail
a=${1:?usage: compare_compilers.sh PRECON_A PRECON_B}
b=${2:?usage: compare_compilers.sh PRECON_A PRECON_B}
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Generated logs with optional steps, repeats and generalized behaviors.
"$a" generate -a 10 -n 300 --seed 3 > "$work/gen_10.txt"
"$a" generate -a 20 -n 2000 --seed 1 > "$work/gen_20.txt"
"$a" generate -a 50 -n 200 --seed 2 > "$work/gen_50.txt"

# The constraint model's outputs (explain, graph --precedence, generalize
# run and check) for one task.
constraint_outputs() {
  local precon=$1 task=$2
  "$precon" explain "$task"
  "$precon" explain "$task" --format json
  "$precon" graph "$task" --precedence --format json
  "$precon" run "$task" --mode generalize --seed 0 --format json
}

outputs() {
  local precon=$1
  "$precon" demo
  for task in examples/thesis/*.yaml tests/data/random/*.txt; do
    for seed in 0 1 2 3 4; do
      "$precon" run "$task" --seed "$seed" --format json
    done
    "$precon" graph "$task" --format json
    constraint_outputs "$precon" "$task"
  done
  for task in tests/data/random/*.txt "$work"/gen_*.txt; do
    # Its own demonstrations, checked against the constraints.
    "$precon" check "$task" --file "$task" --mode generalize --format json
  done
  for task in "$work"/gen_*.txt; do
    constraint_outputs "$precon" "$task"
  done
}

outputs "$a" > "$work/a.out" 2>&1
outputs "$b" > "$work/b.out" 2>&1
if ! cmp -s "$work/a.out" "$work/b.out"; then
  echo "compare_compilers: $a and $b print different outputs:" >&2
  diff "$work/a.out" "$work/b.out" | head -20 >&2
  exit 1
fi
count=$(ls examples/thesis/*.yaml tests/data/random/*.txt "$work"/gen_*.txt | wc -l)
echo "compare_compilers: identical outputs for the demo and $count tasks"
