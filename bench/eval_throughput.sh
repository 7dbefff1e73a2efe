#!/usr/bin/env bash
# Throughput of a batch evaluation through the service: the same dataset
# evaluated in-process (the baseline, measured in the same run) and through
# 1, 2 and 3 selpd replicas behind nginx (scripts/local-cluster.sh, the
# topology of docker/compose.yaml). Prints tasks per second and the ratio to
# the in-process run. On a 2-core machine more replicas cannot add cores;
# the figure shows what the service layer costs and how the load balancer
# spreads work.
#
# Usage: bench/eval_throughput.sh [--tasks N] [--domain drone|tabletop]
#          [--planner P] [--concurrency C] [--replicas "1 2 3"] [--build-dir DIR]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tasks=500 domain=drone planner=selp concurrency=8 replica_counts="1 2 3"
build="$root/build"
while (($#)); do
  case "$1" in
    --tasks) tasks="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --planner) planner="$2"; shift 2 ;;
    --concurrency) concurrency="$2"; shift 2 ;;
    --replicas) replica_counts="$2"; shift 2 ;;
    --build-dir) build="$2"; shift 2 ;;
    -h | --help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "eval_throughput: unknown option '$1'" >&2; exit 2 ;;
  esac
done
selp="$build/bin/selp" selpd="$build/bin/selpd"
# shellcheck source=../scripts/local-cluster.sh
source "$root/scripts/local-cluster.sh"
work="$(mktemp -d)"
trap 'cluster_stop; rm -rf "$work"' EXIT

"$selp" dataset generate --domain "$domain" --tasks "$tasks" --seed 7 \
  --out "$work/dataset.jsonl"

run() {  # LABEL [--server URL]: prints seconds
  local label="$1"
  shift
  local start end
  start="$(date +%s.%N)"
  "$selp" eval --dataset "$work/dataset.jsonl" --planner "$planner" \
    --concurrency "$concurrency" --no-progress --json "$@" \
    >"$work/$label.json"
  end="$(date +%s.%N)"
  python3 -c "print(f'{$end - $start:.2f}')"
}

echo "| setup | wall (s) | tasks/s | vs in-process |"
echo "|---|---:|---:|---:|"
base="$(run in-process)"
echo "| in-process | $base | $(python3 -c "print(f'{$tasks / $base:.1f}')") | 1.00 |"
for n in $replica_counts; do
  cluster_start "$selpd" "$n" "$work/cluster-$n"
  t="$(run "replicas-$n" --server "$CLUSTER_URL")"
  cluster_stop
  echo "| $n replica(s) + nginx | $t | $(python3 -c "print(f'{$tasks / $t:.1f}')") | $(python3 -c "print(f'{$base / $t:.2f}')") |"
done
# The same answers every way (timings aside).
python3 - "$work" $replica_counts <<'PY'
import json, sys
work, counts = sys.argv[1], sys.argv[2:]
def core(path):
    s = json.load(open(path))
    return {k: s[k] for k in ("sf", "cp", "et")}
base = core(f"{work}/in-process.json")
for n in counts:
    if core(f"{work}/replicas-{n}.json") != base:
        sys.exit(f"eval_throughput: {n} replica(s) gave different SF/CP/ET")
print(f"SF {base['sf']:.1f}, CP {base['cp']:.1f}, ET {base['et']:.1f} in every setup")
PY
