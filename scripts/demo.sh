#!/usr/bin/env bash
# The first README command: installs what is missing, builds, starts selpd
# on 127.0.0.1 (a free port, in the background), sends one demo request with
# curl, pretty-prints the answer and stops the daemon again.
#
# Usage: scripts/demo.sh [CMAKE_CONFIGURE_OPTION...]   (passed to build.sh)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" --target selpd "$@"

selpd="$root/build/bin/selpd"
log="$(mktemp)"
pid=""
cleanup() {
  if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  fi
  rm -f "$log"
}
trap cleanup EXIT

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

# Start selpd and wait (at most 10 s) until /healthz answers. A port can be
# taken between choosing and binding it, so try a few.
url=""
for attempt in 1 2 3; do
  port="$(free_port)"
  "$selpd" --host 127.0.0.1 --port "$port" 2>"$log" &
  pid=$!
  for _ in $(seq 100); do
    if curl -fsS --max-time 1 "http://127.0.0.1:$port/healthz" >/dev/null 2>&1; then
      url="http://127.0.0.1:$port"
      break 2
    fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -TERM "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  pid=""
  echo "demo: selpd did not come up on port $port (attempt $attempt); its log:" >&2
  cat "$log" >&2
done
if [[ -z "$url" ]]; then
  echo "demo: could not start selpd" >&2
  exit 1
fi
echo "demo: selpd is running at $url (pid $pid)"

# ---- The demo request: plan a drone mission (visit the lab before the
# storage room, never enter the office) with the embedded planner.
demo_request=(curl -sS --fail-with-body --max-time 60
  -H 'Content-Type: application/json'
  --data @data/examples/plan_drone.json "$url/plan")

echo "\$ ${demo_request[*]}"
(cd "$root" && "${demo_request[@]}") | python3 -m json.tool

kill -TERM "$pid"
if wait "$pid"; then
  echo "demo: selpd stopped"
else
  status=$?
  echo "demo: selpd exited with status $status; its log:" >&2
  cat "$log" >&2
  exit 1
fi
pid=""
