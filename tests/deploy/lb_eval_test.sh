#!/usr/bin/env bash
# The batch-evaluation topology of docker/compose.yaml and docker/k8s/,
# without Docker: three selpd replicas and nginx (with docker/nginx.conf) on
# 127.0.0.1 (scripts/local-cluster.sh), a dataset evaluated in two shards
# through the load balancer, the shard reports merged, and the merged report
# compared with a single-process, in-process run of the same dataset. Every deterministic
# field must be equal (timings are not). Every replica must have served.
#
# Usage: lb_eval_test.sh SELPD SELP SOURCE_DIR
set -euo pipefail

selpd="$1"
selp="$2"
source_dir="$3"
# shellcheck source=../../scripts/local-cluster.sh
source "$source_dir/scripts/local-cluster.sh"

work="$(mktemp -d)"
trap 'cluster_stop; rm -rf "$work"' EXIT
cluster_start "$selpd" 3 "$work/cluster" || exit 1
replicas=("${CLUSTER_REPLICAS[@]}")

"$selp" dataset generate --domain drone --tasks 24 --seed 5 --layouts 6 \
  --out "$work/dataset.jsonl"
planners=selp,bfs

# The reference: one process, no server.
"$selp" eval --dataset "$work/dataset.jsonl" --compare "$planners" \
  --concurrency 2 --out "$work/single" --no-progress >/dev/null

# Two shards at once through the load balancer, then merged.
"$selp" eval --dataset "$work/dataset.jsonl" --compare "$planners" \
  --server "$CLUSTER_URL" --concurrency 3 --shard 0/2 \
  --out "$work/shard-0" --no-progress >/dev/null &
shard0=$!
"$selp" eval --dataset "$work/dataset.jsonl" --compare "$planners" \
  --server "$CLUSTER_URL" --concurrency 3 --shard 1/2 \
  --out "$work/shard-1" --no-progress >/dev/null
wait "$shard0"
"$selp" eval merge "$work/shard-0/report.json" "$work/shard-1/report.json" \
  --out "$work/merged" >/dev/null
for f in report.json report.md sf_by_constraints.svg et_by_constraints.svg; do
  [[ -s "$work/merged/$f" ]] || { echo "lb_eval_test: merged/$f missing" >&2; exit 1; }
done

python3 "$source_dir/tests/deploy/compare_reports.py" "$work/single/report.json" \
  "$work/merged/report.json" 24

# The load balancer spread the work: every replica answered /plan calls.
for port in "${replicas[@]}"; do
  served="$(curl -fsS "http://127.0.0.1:$port/metrics" |
    awk '/^selp_http_requests_total\{route="\/plan",method="POST",status="200"\}/ {print $2}')"
  if [[ -z "$served" || "$served" == 0 ]]; then
    echo "lb_eval_test: replica on port $port served no /plan request" >&2
    exit 1
  fi
  echo "lb_eval_test: replica :$port answered $served /plan requests"
done
echo "lb_eval_test: sharded evaluation through nginx equals the single-process run"
