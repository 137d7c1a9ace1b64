#!/usr/bin/env bash
# How long a logged `record` takes on a long session of `precon web --log`
# (issue 35, item 7; docs/performance.md, "The web server's session log"):
# a log of one session with STEPS recorded steps is resumed, then RECORDS
# more are recorded over HTTP, each timed by curl; prints the median and the
# slowest, in milliseconds. A record's cost must not grow with the session.
#   scripts/time_web_log.sh [PRECON] [STEPS] [RECORDS] [TASK]
set -euo pipefail
precon=${1:-build/precon}
steps=${2:-100000}
records=${3:-50}
task=${4:-$(dirname "$0")/../examples/thesis/sim-3.yaml}
dir=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
log=$dir/sessions.jsonl

start() {  # precon web ARGS on a free port, its URL in $base and $token
  "$precon" web "$task" --port 0 "$@" >"$dir/url" 2>"$dir/err" &
  pid=$!
  for _ in $(seq 600); do
    if grep -q token= "$dir/url"; then break; fi
    if ! kill -0 "$pid" 2>/dev/null; then cat "$dir/err" >&2; exit 1; fi
    sleep 0.1
  done
  url=$(sed -n 's/^precon web: //p' "$dir/url")
  base=${url%%/\?*}
  token=${url##*token=}
}
post() {
  curl -sS -o /dev/null -w '%{http_code} %{time_total}\n' -X POST \
    -H "X-Precon-Token: $token" -H 'Content-Type: application/json' -d "$2" "$base$1"
}
stop() { kill "$pid"; wait "$pid" || true; }

# One session, its "create" line written by the server; then STEPS records
# of a step the task never had (each is kept, ignored for matching).
start --log "$log"
post /api/sessions '{}' >/dev/null
stop
python3 - "$log" "$steps" <<'PY'
import json, sys
path, steps = sys.argv[1], int(sys.argv[2])
line = json.dumps({"op": "record", "request": {"actor": "helper", "step": "Zz(1)"},
                   "session": "s1"}, separators=(",", ":"))
with open(path, "a") as f:
    f.write((line + "\n") * steps)
PY
start --resume "$log"
for _ in $(seq "$records"); do
  post /api/sessions/s1/record '{"step": "Zz(1)", "actor": "helper"}'
done | sort -n -k2 | awk -v steps="$steps" '
  $1 != 200 { print "refused: " $0 > "/dev/stderr"; exit 1 }
  { t[NR] = $2 * 1000 }
  END {
    printf "%d steps: record over HTTP, median %.1f ms, slowest %.1f ms (%d records)\n",
           steps, t[int((NR + 1) / 2)], t[NR], NR
  }'
stop
