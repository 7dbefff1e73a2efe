#!/usr/bin/env bash
# `selp ltl dfa --stats --alphabet onehot` against MONA on DroneNav-shaped
# formulas, both timed end to end as processes in the same run (wall time,
# best of --repeat runs each, the two interleaved so that a noisy neighbour
# hits both). Two families over 16 rooms (room_0 .. room_15):
#   sequence k = 1..15: F(room_1 & F(room_2 & ... F room_k)) & G !room_0
#                       (visit k rooms in order, never the hazard room_0);
#   all      k = 1..--max-all: F room_1 & ... & F room_k & G !room_0
#                       (visit k rooms in any order: 2^k states).
# MONA gets the formula in first-order logic over finite strings (m2l-str,
# the encoding of docs/ltl.md §6, over the formula's propositions); selp
# builds the minimal one-hot DFA over all 16 rooms and prints its sizes.
#
# Usage: bench/ltl_stats_vs_mona.sh [--selp build/bin/selp] [--repeat 3]
#                                   [--max-all 12] [--family sequence|all|both]
set -euo pipefail

selp=build/bin/selp
repeat=3
max_all=12
family=both
while [[ $# -gt 0 ]]; do
  case "$1" in
    --selp) selp=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --max-all) max_all=$2; shift 2 ;;
    --family) family=$2; shift 2 ;;
    -h|--help) sed -n 2,16p "$0"; exit 0 ;;
    *) echo "ltl_stats_vs_mona.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
command -v mona >/dev/null || { echo "mona is not installed" >&2; exit 1; }
[[ -x $selp ]] || { echo "no selp binary at $selp" >&2; exit 1; }

exec python3 - "$selp" "$repeat" "$max_all" "$family" <<'EOF'
import json, os, subprocess, sys, tempfile, time

selp, repeat, max_all, family = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rooms = [f"room_{i}" for i in range(16)]

def sequence(k):
    inner = f"F room_{k}"
    for i in range(k - 1, 0, -1):
        inner = f"F(room_{i} & {inner})"
    return inner + " & G !room_0"

def visit_all(k):
    return " & ".join(f"F room_{i}" for i in range(1, k + 1)) + " & G !room_0"

# MONA: pred per subformula, as tests/support/mona_oracle.cc writes them.
def mona_program(kind, k):
    props = sorted({"room_0"} | {f"room_{i}" for i in range(1, k + 1)})
    var = {p: f"P{i}" for i, p in enumerate(props)}
    lines = ["m2l-str;", "var2 " + ", ".join(var[p] for p in props) + ";"]
    def atom(p, x):
        return f"({x} in {var[p]})"
    lines.append("pred Hazard(var1 x) = (all1 y: x <= y => ~" + atom("room_0", "y") + ");")
    if kind == "sequence":
        # S_i(x): room_i at some y >= x, and from there S_{i+1}.
        lines.append(f"pred S{k}(var1 x) = (ex1 y: x <= y & {atom(f'room_{k}', 'y')});")
        for i in range(k - 1, 0, -1):
            lines.append(f"pred S{i}(var1 x) = (ex1 y: x <= y & "
                         f"({atom(f'room_{i}', 'y')} & S{i + 1}(y)));")
        main = "(S1(0) & Hazard(0))"
    else:
        for i in range(1, k + 1):
            lines.append(f"pred V{i}(var1 x) = (ex1 y: x <= y & {atom(f'room_{i}', 'y')});")
        main = "(" + " & ".join(f"V{i}(0)" for i in range(1, k + 1)) + " & Hazard(0))"
    lines.append(main + ";")
    return "\n".join(lines) + "\n"

def timed(cmd):
    start = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    elapsed = (time.perf_counter() - start) * 1e3
    if r.returncode != 0:
        sys.exit(f"{cmd[0]} failed: {r.stderr.strip()}")
    return elapsed, r.stdout

cases = []
if family in ("sequence", "both"):
    cases += [("sequence", k, sequence(k)) for k in range(1, 16)]
if family in ("all", "both"):
    cases += [("all", k, visit_all(k)) for k in range(1, max_all + 1)]

print(f"# selp {selp} vs mona, best of {repeat} wall-clock runs per formula (ms)")
print(f"{'family':8} {'k':>2} {'states':>6} {'selp_build':>10} {'selp_ms':>8} {'mona_ms':>8} {'mona/selp':>9}")
totals = {}
with tempfile.TemporaryDirectory() as tmp:
    for kind, k, formula in cases:
        path = os.path.join(tmp, f"{kind}_{k}.mona")
        with open(path, "w") as out:
            out.write(mona_program(kind, k))
        selp_cmd = [selp, "ltl", "dfa", "--stats", "--alphabet", "onehot",
                    "--props", ",".join(rooms), formula]
        mona_cmd = ["mona", "-q", path]
        best_selp = best_mona = float("inf")
        stats = None
        for _ in range(repeat):
            t, text = timed(selp_cmd)
            best_selp = min(best_selp, t)
            stats = json.loads(text)["stats"]
            t, _ = timed(mona_cmd)
            best_mona = min(best_mona, t)
        s, m = totals.get(kind, (0.0, 0.0))
        totals[kind] = (s + best_selp, m + best_mona)
        print(f"{kind:8} {k:>2} {stats['states']:>6} {stats['build_ms']:>10.2f} "
              f"{best_selp:>8.1f} {best_mona:>8.1f} {best_mona / best_selp:>9.2f}")
for kind, (s, m) in totals.items():
    print(f"# total {kind}: selp {s:.1f} ms, mona {m:.1f} ms, mona/selp {m / s:.2f}")
EOF
