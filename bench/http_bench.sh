#!/usr/bin/env bash
# Load test of selpd on loopback with wrk: POST /plan (embedded backend, the
# DroneNav example request) beside GET /healthz in the same run, at each
# concurrency; prints throughput, p50/p99 latency, errors, and selpd's
# resident memory before and after the /plan runs.
#
# Usage: bench/http_bench.sh [--duration S] [--concurrency "16 64"]
#        [--threads N]   (build first: scripts/build.sh)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
duration=30
concurrency="16 64"
wrk_threads=2
while (($# > 0)); do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --concurrency) concurrency="$2"; shift 2 ;;
    --threads) wrk_threads="$2"; shift 2 ;;
    -h | --help) sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "http_bench.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
command -v wrk >/dev/null || { echo "http_bench.sh: wrk is not installed (scripts/install-deps.sh)" >&2; exit 1; }

work="$(mktemp -d)"
pid=""
cleanup() {
  [[ -n "$pid" ]] && kill -TERM "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
max_c=0
for c in $concurrency; do ((c > max_c)) && max_c=$c; done
# Enough connection threads and in-flight slots that wrk's connections are
# served, not refused: this measures throughput, not the 429 path.
"$root/build/bin/selpd" --port "$port" --http-threads "$max_c" \
  --max-in-flight "$((4 * max_c))" --log-level warn >"$work/selpd.log" 2>&1 &
pid=$!
for _ in $(seq 100); do
  curl -fsS "http://127.0.0.1:$port/healthz" >/dev/null 2>&1 && break
  sleep 0.1
done

body="$(python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1]))))' \
  "$root/data/examples/plan_drone.json")"
cat >"$work/plan.lua" <<EOF
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = [[$body]]
EOF
cat >"$work/report.lua" <<'EOF'
done = function(summary, latency, requests)
  io.stderr:write(string.format("errors: connect %d read %d write %d status %d timeout %d\n", summary.errors.connect, summary.errors.read, summary.errors.write, summary.errors.status, summary.errors.timeout))
  local errors = summary.errors.connect + summary.errors.read +
                 summary.errors.write + summary.errors.status +
                 summary.errors.timeout
  io.write(string.format("RESULT %.1f %.3f %.3f %d %d\n",
    summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000,
    errors, summary.requests))
end
EOF
cat "$work/report.lua" >>"$work/plan.lua"

rss_kib() { awk '/^VmRSS/ {print $2}' "/proc/$pid/status"; }
run() {  # run <script-or-empty> <path> <connections>
  local script=(); [[ -n "$1" ]] && script=(-s "$1")
  wrk -t "$wrk_threads" -c "$3" -d "${duration}s" --latency "${script[@]}" \
    "http://127.0.0.1:$port$2" | awk '/^RESULT/ {print $2, $3, $4, $5, $6}'
}

# Warm up at the highest concurrency (every connection thread and malloc
# arena in use) before the first memory reading, so that growth means leaks.
wrk -t "$wrk_threads" -c "$max_c" -d 5s -s "$work/plan.lua" \
  "http://127.0.0.1:$port/plan" >/dev/null 2>&1
rss_before="$(rss_kib)"
printf '%-9s %5s %12s %10s %10s %7s %10s\n' route conns "req/s" "p50 ms" "p99 ms" errors requests
for c in $concurrency; do
  read -r rps p50 p99 errors n < <(run "$work/plan.lua" /plan "$c")
  printf '%-9s %5d %12s %10s %10s %7s %10s\n' /plan "$c" "$rps" "$p50" "$p99" "$errors" "$n"
  read -r hrps hp50 hp99 herrors hn < <(run "$work/report.lua" /healthz "$c")
  printf '%-9s %5d %12s %10s %10s %7s %10s\n' /healthz "$c" "$hrps" "$hp50" "$hp99" "$herrors" "$hn"
  python3 -c "print(f'  /plan throughput = {float(\"$rps\") / float(\"$hrps\"):.3f} x /healthz')"
done
rss_after="$(rss_kib)"
python3 -c "b, a = $rss_before, $rss_after; print(f'selpd RSS {b} KiB -> {a} KiB ({100 * (a - b) / b:+.1f} %)')"
