#!/usr/bin/env bash
# Fails when a file includes a layer above its own (docs/development.md):
#   util < task < learn < exec < formats < present < serve < tools
# Public headers are include/precon/<layer>/, implementations and private
# headers src/<layer>/; a file may include its own layer and those below,
# as "precon/<layer>/x.hpp" (public) or "<layer>/x.hpp" (private, src/).
# Also: no layer includes the umbrella header, the program or the tests; the
# core layers' public headers (util..exec) never include nlohmann/json, so
# that an embedder of precon_core does not compile it; every installed
# header is public (the umbrella includes it) or marked private for a public
# one, and includes no private header; no library file reads the
# environment, waits for a signal or writes to std::cout/std::cerr (the
# process is the program's); and no source or header sits outside the layer
# folders.
# Usage: scripts/check_layers.sh [ROOT]   (ROOT: the source tree; default: ..)
set -euo pipefail
root=${1:-$(dirname "$0")/..}
cd "$root"

status=0
# Every include of a layer, as "FILE:LINE:TEXT", judged in one awk pass.
grep -rnE '^ *#include +"(precon/)?(util|task|learn|exec|formats|present|serve|tools)/' \
    include/precon src --include='*.hpp' --include='*.cpp' 2>/dev/null |
  awk -F: '
    BEGIN { n = split("util task learn exec formats present serve tools", names, " ")
            for (i = 1; i <= n; ++i) rank[names[i]] = i }
    {
      file = $1
      if (match(file, /^(include\/precon|src)\/[a-z_]+\//) == 0) next
      own = substr(file, 1, RLENGTH - 1); sub(/.*\//, "", own)
      if (!(own in rank)) next
      text = $0; sub(/^[^:]*:[0-9]+:/, "", text)
      target = text; sub(/^ *#include +"(precon\/)?/, "", target); sub(/\/.*/, "", target)
      if (rank[target] > rank[own]) {
        printf "check_layers: %s:%s: %s includes %s, a layer above it\n", file, $2, own, target
        bad = 1
      }
    }
    END { exit bad }' >&2 || status=1

# The umbrella header (the public API), the program and the tests are above
# every layer.
hits=$(grep -rnE '^ *#include +"(precon/precon\.hpp|apps/|tests/)' include/precon src \
         --include='*.hpp' --include='*.cpp' 2>/dev/null | grep -v '^include/precon/precon.hpp:' || true)
if [ -n "$hits" ]; then
  sed 's/^/check_layers: /; s/$/: a layer includes the umbrella header, the program or the tests/' \
    <<<"$hits" >&2
  status=1
fi

for layer in util task learn exec; do
  [ -d "include/precon/$layer" ] || continue
  hits=$(grep -rnE '^ *#include +[<"]nlohmann/' "include/precon/$layer" || true)
  if [ -n "$hits" ]; then
    sed 's/^/check_layers: /; s/$/: a core header includes nlohmann\/json/' <<<"$hits" >&2
    status=1
  fi
done

# The installed headers: the public ones are what the umbrella includes;
# every other one says which public header to include instead (CLI11's
# `// IWYU pragma: private, include "precon/..."`), and none includes a
# private header of src/, which is not installed.
public=$(sed -n 's|^#include "\(precon/[a-z_/]*\.hpp\)"$|\1|p' include/precon/precon.hpp 2>/dev/null || true)
for header in $(find include/precon -mindepth 2 -name '*.hpp' 2>/dev/null | sort); do
  name=${header#include/}
  pragma=$(sed -n 's|^// IWYU pragma: private, include "\(precon/[a-z_/]*\.hpp\)"$|\1|p' "$header")
  if grep -qxF "$name" <<<"$public"; then
    if [ -n "$pragma" ]; then
      echo "check_layers: $header: public (precon.hpp includes it) but marked private" >&2
      status=1
    fi
  elif [ -z "$pragma" ]; then
    echo "check_layers: $header: not public (precon.hpp does not include it) and not marked private" >&2
    status=1
  elif ! grep -qxF "$pragma" <<<"$public"; then
    echo "check_layers: $header: marked private for $pragma, which is not public" >&2
    status=1
  fi
done
hits=$(grep -rnE '^ *#include +"(util|task|learn|exec|formats|present|serve|tools)/' include/precon \
         2>/dev/null || true)
if [ -n "$hits" ]; then
  sed 's/^/check_layers: /; s/$/: an installed header includes a private one (src\/)/' <<<"$hits" >&2
  status=1
fi

# The process belongs to the program (docs/development.md): the library reads
# no environment variable, waits for no signal and writes to neither of the
# process's streams.
hits=$(grep -rnE 'getenv|sigwait|std::(cout|cerr|clog)' src include 2>/dev/null || true)
if [ -n "$hits" ]; then
  sed 's/^/check_layers: /; s/$/: the process (environment, signals, stdout, stderr) belongs to apps\//' \
    <<<"$hits" >&2
  status=1
fi

for stray in include/precon/*.hpp src/*.cpp src/*.hpp; do
  [ -e "$stray" ] || continue
  [ "$stray" = include/precon/precon.hpp ] && continue
  echo "check_layers: $stray: not in a layer folder" >&2
  status=1
done

if [ "$status" -ne 0 ]; then
  echo "check_layers: an include climbs a layer or leaves the public API (see above)" >&2
  exit 1
fi
echo "check_layers: every include stays in its layer or below"
