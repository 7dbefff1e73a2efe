# Sourced by the client.* test scripts: start a real selpd on 127.0.0.1
# (port 0: the kernel picks a free one, read back from its log) and stop it
# again, every wait bounded.
#   start_selpd SELPD LOGFILE  -> sets SELPD_PID and SELPD_URL, or returns 1
#   stop_selpd                 -> SIGTERM, then SIGKILL after 10 s

SELPD_PID=""
SELPD_URL=""

start_selpd() {
  local selpd="$1" log="$2"
  "$selpd" --host 127.0.0.1 --port 0 2>"$log" &
  SELPD_PID=$!
  local deadline=$((SECONDS + 20))
  while ((SECONDS < deadline)); do
    SELPD_URL="$(sed -n 's|.*listening on \(http://127\.0\.0\.1:[0-9][0-9]*\).*|\1|p' "$log" | head -n 1)"
    [[ -n "$SELPD_URL" ]] && return 0
    if ! kill -0 "$SELPD_PID" 2>/dev/null; then
      echo "selpd exited before listening; its log:" >&2
      cat "$log" >&2
      SELPD_PID=""
      return 1
    fi
    sleep 0.1
  done
  echo "selpd did not start within 20 s; its log:" >&2
  cat "$log" >&2
  return 1
}

stop_selpd() {
  [[ -n "$SELPD_PID" ]] || return 0
  kill -TERM "$SELPD_PID" 2>/dev/null
  local deadline=$((SECONDS + 10))
  while kill -0 "$SELPD_PID" 2>/dev/null && ((SECONDS < deadline)); do
    sleep 0.1
  done
  kill -KILL "$SELPD_PID" 2>/dev/null
  wait "$SELPD_PID" 2>/dev/null
  SELPD_PID=""
}
