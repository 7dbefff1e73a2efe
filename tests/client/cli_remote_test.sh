#!/usr/bin/env bash
# client.cli_remote: `selp … --server URL` prints exactly what local mode
# prints. Runs the selp binary both ways on the same inputs (the shipped
# data/examples/plan_drone.json as a --jsonl line, bad lines, one-request
# mode) against a real selpd it starts, and compares stdout, stderr and exit
# codes, ignoring the measured "timing_ms".
# Usage: cli_remote_test.sh SELP SELPD SOURCE_DIR WORK_DIR
set -uo pipefail

selp="$1" selpd="$2" source="$3" work="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=selpd_fixture.sh
source "$here/selpd_fixture.sh"

rm -rf "$work"
mkdir -p "$work"
trap stop_selpd EXIT
start_selpd "$selpd" "$work/selpd.log" || exit 1
echo "selpd at $SELPD_URL"

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# Prints a file with "timing_ms" removed from every JSON document in it
# (one per line, or the whole file when it is one pretty-printed document).
normalise() {
  python3 - "$1" <<'PY'
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k != "timing_ms"}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
text = open(sys.argv[1], encoding="utf-8", errors="replace").read()
try:
    print(json.dumps(strip(json.loads(text)), sort_keys=True))
    sys.exit(0)
except ValueError:
    pass
for line in text.splitlines():
    try:
        print(json.dumps(strip(json.loads(line)), sort_keys=True))
    except ValueError:
        print(line)
PY
}

# compare NAME INPUT_FILE ARGS...: runs `selp ARGS` locally and remotely with
# INPUT_FILE on stdin and compares the results.
compare() {
  local name="$1" input="$2"
  shift 2
  local out="$work/$name"
  timeout 120 "$selp" "$@" <"$input" >"$out.local.out" 2>"$out.local.err"
  local local_status=$?
  timeout 120 "$selp" "$@" --server "$SELPD_URL" <"$input" \
    >"$out.remote.out" 2>"$out.remote.err"
  local remote_status=$?
  if ((local_status != remote_status)); then
    fail "$name: exit code $local_status locally, $remote_status remotely"
  fi
  if ! diff <(normalise "$out.local.out") <(normalise "$out.remote.out") \
    >"$out.diff"; then
    fail "$name: stdout differs (local <, remote >):"
    cat "$out.diff" >&2
  fi
  if ! diff "$out.local.err" "$out.remote.err" >"$out.err.diff"; then
    fail "$name: stderr differs (local <, remote >):"
    cat "$out.err.diff" >&2
  fi
  if [[ ! -s "$out.local.out" && ! -s "$out.local.err" ]]; then
    fail "$name: no output at all"
  fi
  echo "ok $name (exit $local_status)"
}

# Request bodies derived from the shipped example.
python3 - "$source/data/examples/plan_drone.json" "$work" <<'PY'
import json, sys
plan = json.load(open(sys.argv[1]))
work = sys.argv[2]
env = plan["env"]
bad_formula = dict(plan, formula="F (lab &")
def lines(name, bodies):
    with open(f"{work}/{name}", "w") as f:
        for b in bodies:
            f.write((b if isinstance(b, str) else json.dumps(b)) + "\n")
lines("plan.jsonl", [plan, bad_formula, "{not json", {"env": 3}, "",
                     dict(plan, planner="bfs")])
lines("check.jsonl", [
    {"formula": "F lab & G !office", "plan": ["office", "lab"], "env": env},
    {"formula": "F lab", "plan": ["lab"], "env": env},
    {"formula": "F garage", "plan": ["lab"], "env": env}])
lines("simulate.jsonl", [{"env": env, "plan": ["kitchen", "lab"]},
                         {"env": env, "plan": ["nowhere"]}])
lines("equiv.jsonl", [{"a": "!b U a", "b": "a | (!b & X(!b U a))"},
                      {"a": "F a", "b": "G a"}, {"a": "F (a", "b": "a"}])
lines("dfa.jsonl", [{"formula": "F a & G !b", "props": ["a", "b"]},
                    {"formula": "a U", "props": ["a"]}])
lines("translate.jsonl", [
    {"text": "visit the lab, then the kitchen", "env": env},
    {"text": "the weather is lovely", "props": ["a"]}])
lines("vote.jsonl", [{"candidates": ["F a & F b", "F b & F a", "F a"]},
                     {"candidates": []}])
with open(f"{work}/plan_bad.json", "w") as f:
    json.dump(bad_formula, f, indent=2)
PY
: >"$work/empty"

compare plan_jsonl "$work/plan.jsonl" plan --jsonl
compare plan_once "$work/empty" plan "$source/data/examples/plan_drone.json"
compare plan_once_error "$work/empty" plan "$work/plan_bad.json"
compare plan_stdin "$source/data/examples/plan_drone.json" plan -
compare plan_language "$work/empty" plan \
  "$source/data/examples/plan_drone_language.json"
compare translate_jsonl "$work/translate.jsonl" translate --jsonl
compare translate_once "$work/empty" translate --props lab,office \
  "go to the lab and avoid the office"
compare check_jsonl "$work/check.jsonl" check --jsonl
compare simulate_jsonl "$work/simulate.jsonl" simulate --jsonl
compare simulate_once "$work/empty" simulate \
  "$source/data/examples/simulate_drone.json"
compare equiv_jsonl "$work/equiv.jsonl" ltl equiv --jsonl
compare equiv_once "$work/empty" ltl equiv 'F a' '!G !a'
compare dfa_jsonl "$work/dfa.jsonl" ltl dfa --jsonl --alphabet onehot
compare dfa_dot "$work/empty" ltl dfa --format dot 'F a & G !b'
compare dfa_props "$work/empty" ltl dfa --props a,b,c 'F a & G !b'
compare dfa_ltl_hoa "$work/empty" ltl dfa --semantics ltl --format hoa 'G F a'
compare vote_jsonl "$work/vote.jsonl" ltl vote --jsonl
compare vote_once "$work/empty" ltl vote 'F a & F b' 'F b & F a' 'F a'

# The local answers are the expected ones, not two identical failures.
grep -q '"verdict"' "$work/plan_jsonl.local.out" ||
  fail "plan_jsonl: no plan in the local output"
[[ "$(grep -c '"error"' "$work/plan_jsonl.remote.out")" == 3 ]] ||
  fail "plan_jsonl: expected 3 error lines"
grep -q 'ltl.parse' "$work/plan_jsonl.remote.out" ||
  fail "plan_jsonl: the parse error's reason is missing"

# Remote-only failures: no server, and a URL that is not one.
timeout 30 "$selp" check --jsonl --server "http://127.0.0.1:1" \
  <"$work/check.jsonl" >"$work/down.out" 2>"$work/down.err"
status=$?
((status == 1)) || fail "unreachable server: exit $status, expected 1"
[[ "$(grep -c '"client.unreachable"' "$work/down.out")" == 3 ]] ||
  fail "unreachable server: expected 3 client.unreachable lines"
timeout 30 "$selp" check --server "not a url" "$work/empty" \
  >/dev/null 2>"$work/badurl.err"
status=$?
((status == 2)) || fail "bad --server URL: exit $status, expected 2"

grep -q '"Fkitchen & Flab & Fstorage"' "$work/plan_language.local.out" ||
  fail "plan_language: the task's translation is missing"
grep -q '"G(!office)"\|"G!office"\|"Flab & G!office"' \
  "$work/translate_once.local.out" ||
  fail "translate_once: --props before the text was not read as props"
grep -q '"states": 3' "$work/dfa_props.local.out" ||
  fail "dfa_props: expected 3 states over props a, b, c"

# --request-deadline-s bounds in-process requests as selpd's setting of the
# same name bounds its own: a 65537-state automaton (a few hundred ms) fails
# at a 1 ms deadline and builds at 60 s. With --server it is refused: the
# server applies its own.
slow='F(a & X[16] b)'
timeout 60 "$selp" ltl dfa --stats --request-deadline-s 0.001 "$slow" \
  >/dev/null 2>"$work/deadline_short.err"
status=$?
((status == 2)) || fail "--request-deadline-s 0.001: exit $status, expected 2"
grep -q 'automata.deadline_exceeded' "$work/deadline_short.err" ||
  fail "--request-deadline-s 0.001: no deadline_exceeded error"
timeout 60 "$selp" ltl dfa --stats --request-deadline-s 60 "$slow" \
  >"$work/deadline_long.out" 2>&1 ||
  fail "--request-deadline-s 60: the automaton did not build"
grep -q '"states": 65537' "$work/deadline_long.out" ||
  fail "--request-deadline-s 60: expected 65537 states"
for bad in 0 -1 3601 soon; do
  if timeout 30 "$selp" check --request-deadline-s "$bad" "$work/empty" \
    >/dev/null 2>"$work/deadline_bad.err"; then
    fail "--request-deadline-s $bad was accepted"
  fi
  grep -q 'request-deadline-s' "$work/deadline_bad.err" ||
    fail "--request-deadline-s $bad: the message does not name the flag"
done
if timeout 30 "$selp" ltl vote --request-deadline-s 5 --server "$SELPD_URL" \
  'F a' >/dev/null 2>"$work/deadline_remote.err"; then
  fail "--request-deadline-s with --server was accepted"
fi
grep -q 'excludes' "$work/deadline_remote.err" ||
  fail "--request-deadline-s with --server: no 'excludes' message"

# A bad --backends-file is a clear error before anything runs.
echo '{"x": {"kind": "nope", "base_url": "http://127.0.0.1:1"}}' \
  >"$work/bad_backends.json"
timeout 30 "$selp" translate --backends-file "$work/bad_backends.json" \
  --props a "go to a" >/dev/null 2>"$work/bad_backends.err"
status=$?
((status == 2)) || fail "bad --backends-file: exit $status, expected 2"
grep -q 'bad_backends.json' "$work/bad_backends.err" ||
  fail "bad --backends-file: the message does not name the file"

if ((failures > 0)); then
  echo "$failures check(s) failed; selpd's log:" >&2
  cat "$work/selpd.log" >&2
  exit 1
fi
echo "PASS"
