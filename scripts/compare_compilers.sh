#!/usr/bin/env bash
# Runs every thesis scenario and a set of random tasks through two precon
# binaries (e.g. built by g++ and by clang) and fails if any output differs
# by a single byte: the same input and seed give the same output everywhere.
set -euo pipefail
a=${1:?usage: compare_compilers.sh PRECON_A PRECON_B}
b=${2:?usage: compare_compilers.sh PRECON_A PRECON_B}
cd "$(dirname "$0")/.."

outputs() {
  local precon=$1
  "$precon" demo
  for task in examples/thesis/*.yaml tests/data/random/*.txt; do
    for seed in 0 1 2 3 4; do
      "$precon" run "$task" --seed "$seed" --format json
    done
    "$precon" graph "$task" --format json
  done
}

diff <(outputs "$a") <(outputs "$b") > /dev/null || {
  echo "compare_compilers: $a and $b print different outputs:" >&2
  diff <(outputs "$a") <(outputs "$b") | head -20 >&2
  exit 1
}
count=$(ls examples/thesis/*.yaml tests/data/random/*.txt | wc -l)
echo "compare_compilers: identical outputs for the demo and $count tasks x 5 seeds"
