#!/usr/bin/env bash
# `selp eval translate` and `selp train translator` on the shipped Lang2LTL
# samples (tests/data/nl2ltl): a cross-corpus split both ways, props as
# {id, names} objects, bad rows, and byte-identical training for a seed.
set -euo pipefail
selp="$1"
data="$2"
work="$3"
rm -rf "$work" && mkdir -p "$work"

"$selp" eval translate --test "$data/lifted_sample.jsonl" \
  --train "$data/cleanup_sample.jsonl" --both-ways --json > "$work/split.json"
python3 - "$work/split.json" <<'PY'
import json, sys
splits = json.load(open(sys.argv[1]))
assert len(splits) == 2, splits
for s in splits:
    r = s["report"]
    assert r["n"] == 75, r["n"]
    for k in ("voted", "single", "top1"):
        assert 0 <= r[k] <= 100
    assert len(r["by_pattern"]) == 15, r["by_pattern"].keys()
    assert sum(t["n"] for t in r["by_class"].values()) == 75
    assert "dropped_overlap" in s and s["train_commands"] > 0
    # The readers know these patterns: far above chance even held out.
    assert r["voted"] >= 70, r["voted"]
PY

# Props as {id, names}: the names lift the landmarks.
"$selp" eval translate --test "$data/osm_sample.jsonl" \
  --names "$data/osm_names_sample.json" --json > "$work/osm.json"
python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['report']; assert r['n']==45 and r['voted']>=50, r['voted']" "$work/osm.json"

printf '%s\n' '{"utterance": "go to the red door then the lab", "ltl": "F (red_door & F lab)", "props": [{"id": "red_door", "names": ["Red Door"]}, "lab"]}' > "$work/tiny.jsonl"
"$selp" eval translate --test "$work/tiny.jsonl" --json > "$work/tiny.json"
python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['report']; assert r['n']==1 and r['voted']==100, r" "$work/tiny.json"

# The semantics a translation is judged by: G a & G (a -> X a) is G a on
# infinite traces, unsatisfiable on finite ones (a strong X at the end).
printf '%s\n' '{"utterance": "a holds forever", "ltl": "G a & G (a -> X a)", "props": ["a"]}' > "$work/forever.jsonl"
for sem in ltlf ltl; do
  "$selp" eval translate --test "$work/forever.jsonl" --semantics "$sem" --json > "$work/forever_$sem.json"
done
python3 - "$work/forever_ltlf.json" "$work/forever_ltl.json" <<'PY'
import json, sys
f, l = (json.load(open(p))["report"] for p in sys.argv[1:])
assert f["semantics"] == "ltlf" and f["voted"] == 0, f
assert l["semantics"] == "ltl" and l["voted"] == 100, l
PY
if "$selp" eval translate --test "$work/forever.jsonl" --semantics ctl 2> /dev/null; then
  echo "an unknown semantics was accepted" >&2
  exit 1
fi

printf '%s\n' '{"utterance": "go to a"}' > "$work/bad.jsonl"
if "$selp" eval translate --test "$work/bad.jsonl" 2> "$work/bad.err"; then
  echo "a row without ltl/props was accepted" >&2
  exit 1
fi
grep -q "bad.jsonl:1" "$work/bad.err"
printf '%s\n' '{"utterance": "go to a", "ltl": "F a", "props": ["a"], "weight": -2}' > "$work/badweight.jsonl"
if "$selp" train translator --train "$work/badweight.jsonl" 2> "$work/badweight.err"; then
  echo "a negative row weight was accepted" >&2
  exit 1
fi
grep -q "weight" "$work/badweight.err"

"$selp" train translator --train "$data/lifted_sample.jsonl" --seed 3 --out "$work/w1.json"
"$selp" train translator --train "$data/lifted_sample.jsonl" --seed 3 --out "$work/w2.json"
cmp "$work/w1.json" "$work/w2.json"
"$selp" eval translate --test "$data/cleanup_sample.jsonl" --weights "$work/w1.json" > "$work/report.txt"
grep -q "by failure class" "$work/report.txt"
echo ok
