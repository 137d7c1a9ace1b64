#!/usr/bin/env bash
# scripts/setup.sh's check of the versions the tests rely on (issue 34, item
# 0): with a fake node and chromium alone on PATH, `setup.sh versions` passes
# on Debian 12's Node 18 and on Node 20, and fails, saying what is wrong, on
# Node 16, without node and without chromium. And the oldest Node allowed is
# the same in setup.sh, in the browser test's own check and in the engines of
# the playwright-core that tests/web/package-lock.json pins, and Debian 12's
# nodejs (18) satisfies it: a playwright-core that needs a newer Node fails
# here, not on a user's fresh Debian 12. Usage: setup_versions_test.sh SOURCE_DIR
set -euo pipefail
source_dir=${1:?usage: setup_versions_test.sh SOURCE_DIR}
setup=$source_dir/scripts/setup.sh
readonly debian12_node_major=18
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash=$(command -v bash)

# A bin folder with a node printing VERSION (none when VERSION is empty) and,
# when CHROMIUM is yes, a chromium.
fake_bin() {  # version, chromium (yes|no)
  rm -rf "$work/bin"
  mkdir -p "$work/bin"
  if [ -n "$1" ]; then printf '#!/bin/sh\necho %s\n' "$1" > "$work/bin/node"; chmod +x "$work/bin/node"; fi
  if [ "$2" = yes ]; then printf '#!/bin/sh\nexit 0\n' > "$work/bin/chromium"; chmod +x "$work/bin/chromium"; fi
}
run_check() { PATH="$work/bin" "$bash" "$setup" versions > "$work/out" 2>&1; }
expect_pass() {  # what
  run_check || { echo "FAIL: $1: the check failed:"; cat "$work/out"; exit 1; }
  echo "ok: $1"
}
expect_failure() {  # what, expected message
  if run_check; then echo "FAIL: $1: the check passed"; cat "$work/out"; exit 1; fi
  grep -qF -- "$2" "$work/out" || { echo "FAIL: $1: no '$2' in:"; cat "$work/out"; exit 1; }
  echo "ok: $1"
}

fake_bin v18.20.4 yes
expect_pass "Debian 12's Node 18 and a chromium"
fake_bin v20.20.2 yes
expect_pass "Node 20 and a chromium"
fake_bin v16.20.2 yes
expect_failure "Node 16" "need Node 18 or later; $work/bin/node is v16.20.2"
fake_bin "" yes
expect_failure "no node" "node is missing"
fake_bin v18.20.4 no
expect_failure "no chromium" "chromium is missing"

# The three places that know the oldest Node agree, and Debian 12 meets it.
setup_min=$(sed -n 's/^min_node_major=\([0-9]*\)$/\1/p' "$setup")
test_min=$(sed -n 's/.*if (major < \([0-9]*\)).*/\1/p' "$source_dir/tests/web/browser_test.mjs")
lock_min=$(python3 - "$source_dir/tests/web/package-lock.json" <<'EOF'
import json, re, sys
engines = json.load(open(sys.argv[1]))["packages"]["node_modules/playwright-core"]["engines"]["node"]
m = re.fullmatch(r">=\s*(\d+)(\.\d+)*", engines)
print(m.group(1) if m else "unreadable engines " + engines)
EOF
)
if [ "$setup_min" != "$lock_min" ] || [ "$test_min" != "$lock_min" ]; then
  echo "FAIL: the oldest Node differs: setup.sh $setup_min, browser_test.mjs $test_min," \
       "playwright-core's engines in tests/web/package-lock.json $lock_min"
  exit 1
fi
echo "ok: setup.sh, browser_test.mjs and the lockfile all need Node $lock_min"
if [ "$lock_min" -gt "$debian12_node_major" ]; then
  echo "FAIL: the pinned playwright-core needs Node $lock_min; Debian 12's nodejs is $debian12_node_major"
  exit 1
fi
echo "ok: Debian 12's Node $debian12_node_major is enough"
