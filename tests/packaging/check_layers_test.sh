#!/usr/bin/env bash
# scripts/check_layers.sh fails on an include that climbs a layer, on the
# umbrella header in a layer, on nlohmann in a core header, on an installed
# header that is neither public nor marked private (or includes a private
# one), on the library touching the process (environment, signals, stdout,
# stderr), and on a file outside the layer folders, and passes on the tree as
# it is. Usage: check_layers_test.sh SOURCE_DIR
set -euo pipefail
source_dir=${1:?usage: check_layers_test.sh SOURCE_DIR}
check=$source_dir/scripts/check_layers.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fresh_copy() {
  rm -rf "$work/tree"
  mkdir -p "$work/tree"
  cp -r "$source_dir/include" "$source_dir/src" "$work/tree/"
}
expect_failure() {  # what, expected message
  if "$check" "$work/tree" > "$work/out" 2>&1; then
    echo "FAIL: $1: the check passed"; cat "$work/out"; exit 1
  fi
  grep -q -- "$2" "$work/out" || { echo "FAIL: $1: no '$2' in:"; cat "$work/out"; exit 1; }
  echo "ok: $1"
}

fresh_copy
"$check" "$work/tree" > /dev/null || { echo "FAIL: the unchanged tree does not pass"; exit 1; }
echo "ok: the tree as it is passes"

fresh_copy
printf '#include "precon/exec/session.hpp"\n' >> "$work/tree/include/precon/learn/model.hpp"
expect_failure "a learn header including exec" "learn includes exec, a layer above it"

fresh_copy
printf '#include "formats/model_file/model_file_detail.hpp"\n' >> "$work/tree/src/task/amount.cpp"
expect_failure "a task source including a private formats header" "task includes formats, a layer above it"

fresh_copy
printf 'void f() { std::cerr << "x"; }\n' >> "$work/tree/src/learn/model.cpp"
expect_failure "a library source writing to stderr" "belongs to apps/"

fresh_copy
printf 'const char* f() { return getenv("X"); }\n' >> "$work/tree/src/util/strings.cpp"
expect_failure "a library source reading the environment" "belongs to apps/"

fresh_copy
printf '#include "serve/protocol.hpp"\n' >> "$work/tree/src/present/explain.cpp"
expect_failure "a present source including serve" "present includes serve, a layer above it"

fresh_copy
printf '#include "tools/generate.hpp"\n' >> "$work/tree/src/serve/protocol.cpp"
expect_failure "a serve source including tools" "serve includes tools, a layer above it"

fresh_copy
printf '#include <nlohmann/json.hpp>\n' >> "$work/tree/include/precon/exec/session.hpp"
expect_failure "nlohmann in a core header" "a core header includes nlohmann/json"

fresh_copy
printf '#include "precon/precon.hpp"\n' >> "$work/tree/src/exec/session.cpp"
expect_failure "a source including the umbrella header" "includes the umbrella header"

fresh_copy
touch "$work/tree/src/stray.cpp"
expect_failure "a source outside the layer folders" "not in a layer folder"

fresh_copy
sed -i '/IWYU pragma: private/d' "$work/tree/include/precon/exec/tie_break.hpp"
expect_failure "an installed header neither public nor private" "not marked private"

fresh_copy
sed -i 's|IWYU pragma: private, include "precon/exec/session.hpp"|IWYU pragma: private, include "precon/exec/policy.hpp"|' \
  "$work/tree/include/precon/exec/tie_break.hpp"
expect_failure "a private header naming a private one" "which is not public"

fresh_copy
printf '// IWYU pragma: private, include "precon/learn/model.hpp"\n' \
  >> "$work/tree/include/precon/exec/session.hpp"
expect_failure "a public header marked private" "public (precon.hpp includes it) but marked private"

fresh_copy
printf '#include "learn/normalize.hpp"\n' >> "$work/tree/include/precon/learn/model.hpp"
expect_failure "an installed header including a private one" "an installed header includes a private one"
