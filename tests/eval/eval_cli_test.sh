#!/usr/bin/env bash
# eval.cli: `selp dataset generate` and `selp eval` as a user runs them:
# --json summary keys, --compare arrays, --out report files, --shard plus
# `selp eval merge` equal to one run, bad dataset lines and a server that is
# down are clear errors.
# Usage: eval_cli_test.sh SELP WORK_DIR
set -uo pipefail

selp="$1" work="$2"
rm -rf "$work"
mkdir -p "$work"
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

"$selp" dataset generate --domain drone --tasks 16 --seed 2 --out "$work/d.jsonl" ||
  fail "dataset generate"
[[ $(wc -l <"$work/d.jsonl") -eq 16 ]] || fail "16 rows expected"
"$selp" dataset generate --domain drone --tasks 16 --seed 2 >"$work/d2.jsonl"
cmp -s "$work/d.jsonl" "$work/d2.jsonl" || fail "stdout and --out differ"

timeout 120 "$selp" eval --dataset "$work/d.jsonl" --planner selp --from formula \
  --json >"$work/one.json" || fail "eval --json"
python3 - "$work/one.json" <<'PY' || fail "summary keys"
import json, sys
s = json.load(open(sys.argv[1]))
for k in ("sf", "cp", "et", "pt", "by_constraints", "planner"):
    assert k in s, k
assert s["planner"] == "selp" and s["sf"] == 100.0, s
PY

timeout 120 "$selp" eval --dataset "$work/d.jsonl" --compare selp,unconstrained \
  --concurrency 2 --json --out "$work/all" >"$work/all.json" || fail "eval --compare"
for f in report.json report.md sf_by_constraints.svg et_by_constraints.svg; do
  [[ -s "$work/all/$f" ]] || fail "missing $f"
done
for i in 0 1 2; do
  timeout 120 "$selp" eval --dataset "$work/d.jsonl" --compare selp,unconstrained \
    --shard "$i/3" --out "$work/s$i" >/dev/null || fail "shard $i/3"
done
"$selp" eval merge "$work/s2/report.json" "$work/s0/report.json" \
  "$work/s1/report.json" --json --out "$work/merged" >"$work/merged.json" ||
  fail "eval merge"
python3 - "$work/all.json" "$work/merged.json" "$work/all/report.json" \
  "$work/merged/report.json" <<'PY' || fail "merged != single run"
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in ("pt", "planning_ms", "ms")}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert isinstance(a, list) and len(a) == 2, a
assert strip(a) == strip(b)
ra, rb = json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
assert strip(ra["tasks"]) == strip(rb["tasks"])
assert [t["index"] for t in rb["tasks"]] == list(range(16))
PY

# A merge with a shard missing fails unless it is asked for.
"$selp" eval merge "$work/s0/report.json" "$work/s1/report.json" \
  --out "$work/partial" >/dev/null 2>"$work/partial.err" &&
  fail "a merge of 2 of 3 shards succeeded"
grep -q -- "--allow-partial" "$work/partial.err" || fail "partial merge: no hint"
"$selp" eval merge "$work/s0/report.json" "$work/s1/report.json" \
  --allow-partial --json >"$work/partial.json" 2>/dev/null ||
  fail "eval merge --allow-partial"
python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); assert isinstance(r, list)' \
  "$work/partial.json" || fail "partial merge output"

# A malformed row: the line number, exit code 2.
{ head -n 3 "$work/d.jsonl"; echo '{"id": "x", '; } >"$work/bad.jsonl"
"$selp" eval --dataset "$work/bad.jsonl" --from formula >/dev/null 2>"$work/bad.err"
status=$?
[[ $status -eq 2 ]] || fail "bad row: exit $status, expected 2"
grep -q "bad.jsonl:4:" "$work/bad.err" || fail "bad row: no line number: $(cat "$work/bad.err")"
"$selp" eval --dataset "$work/missing.jsonl" >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "missing dataset: exit code"
"$selp" eval --dataset "$work/d.jsonl" --shard 3/3 >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "bad --shard: exit code"

# Nothing listens on port 9 of loopback (discard; closed): a quick, clear
# error.
start=$(date +%s)
timeout 60 "$selp" eval --dataset "$work/d.jsonl" --server http://127.0.0.1:9 \
  >/dev/null 2>"$work/down.err"
status=$?
[[ $status -ne 0 && $status -ne 124 ]] || fail "server down: exit $status"
grep -q "not reachable" "$work/down.err" || fail "server down: $(cat "$work/down.err")"
(($(date +%s) - start < 30)) || fail "server down: too slow"

if ((failures > 0)); then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "eval.cli: all passed"
