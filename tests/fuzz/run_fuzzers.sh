#!/usr/bin/env bash
# Builds the libFuzzer targets with clang under ASan + UBSan, replays
# tests/fuzz/regressions/ (inputs that once failed, and hard cases) through
# them and runs each for a bounded time on a seed corpus made from
# data/examples and the schemas' examples (and the small regressions).
# Exits non-zero if any target finds a crash, a leak or a timeout; the
# failing input is kept in the work directory and printed.
#
# Usage: tests/fuzz/run_fuzzers.sh [SECONDS_PER_TARGET] [BUILD_DIR]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${1:-60}"
build="${2:-$root/build-fuzz}"
cxx="${SELP_FUZZ_CXX:-clang++-14}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSELP_BUILD_FUZZERS=ON \
  -DSELP_BUILD_TESTS=OFF -DSELP_BUILD_BENCH=OFF \
  -DSELP_SANITIZE=address,undefined,fuzzer-no-link >"$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$build" -j"${SELP_FUZZ_JOBS:-2}" --target json_request_fuzzer \
  ltl_parser_fuzzer http_head_fuzzer

# Seeds: request bodies as they are, and every formula they hold.
mkdir -p "$work/json" "$work/ltl" "$work/http"
python3 - "$root" "$work" <<'PY'
import glob, json, os, sys
root, work = sys.argv[1], sys.argv[2]
files = sorted(glob.glob(f"{root}/data/examples/*.json") +
               glob.glob(f"{root}/schemas/examples/*.json"))
formulas = set()
def walk(value, key=""):
    if isinstance(value, dict):
        for k, v in value.items():
            walk(v, k)
    elif isinstance(value, list):
        for v in value:
            walk(v, key)
    elif isinstance(value, str) and key in (
            "formula", "main_formula", "a", "b", "candidates", "ltl"):
        formulas.add(value)
for i, path in enumerate(files):
    with open(path, "rb") as f:
        data = f.read()
    with open(f"{work}/json/{i}.json", "wb") as out:
        out.write(data)
    try:
        walk(json.loads(data))
    except ValueError:
        pass
    body = data[:2000]
    with open(f"{work}/http/{i}", "wb") as out:
        out.write(b"POST /plan HTTP/1.1\r\nHost: x\r\nContent-Type: "
                  b"application/json\r\nContent-Length: %d\r\n\r\n" % len(body)
                  + body)
for i, formula in enumerate(sorted(formulas)):
    with open(f"{work}/ltl/{i}", "w") as out:
        out.write(formula)
PY
# Regressions up to 4 KiB seed the corpus too; the larger ones (inputs past
# the decoders' depth limits) would slow every mutation down, so they are
# only replayed, below.
for dir in json ltl http; do
  if [[ -d "$root/tests/fuzz/regressions/$dir" ]]; then
    find "$root/tests/fuzz/regressions/$dir" -maxdepth 1 -type f -size -4097c \
      -exec cp {} "$work/$dir/" \;
  fi
done

status=0
for target in json:json_request_fuzzer ltl:ltl_parser_fuzzer \
              http:http_head_fuzzer; do
  corpus="${target%%:*}"
  binary="$build/bin/${target#*:}"
  # Every regression once, under the sanitizers (files, not a corpus, make
  # libFuzzer run each input and stop).
  regressions=("$root/tests/fuzz/regressions/$corpus"/*)
  if [[ -f "${regressions[0]}" ]] &&
    ! (cd "$work" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 \
      "$binary" "${regressions[@]}" >"$work/$corpus.replay.log" 2>&1); then
    status=1
    echo "=== ${target#*:}: a regression input fails again"
    tail -40 "$work/$corpus.replay.log"
    continue
  fi
  echo "=== fuzzing ${target#*:} for ${seconds} s ($(ls "$work/$corpus" | wc -l) seeds)"
  mkdir -p "$work/found-$corpus"
  if ! (cd "$work/found-$corpus" &&
        ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 \
        "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
          -max_len=65536 -print_final_stats=1 "$work/$corpus" \
          >"$work/$corpus.log" 2>&1); then
    status=1
    tail -60 "$work/$corpus.log"
    for crash in "$work/found-$corpus"/*; do
      [[ -f "$crash" ]] || continue
      echo "--- failing input $(basename "$crash") (base64):"
      base64 "$crash"
    done
  else
    grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb|#[0-9]+.*DONE)' \
      "$work/$corpus.log" || tail -3 "$work/$corpus.log"
  fi
done
if ((status)); then
  echo "run_fuzzers: a target failed (its input is above)"
else
  echo "run_fuzzers: 3 targets, ${seconds} s each, no failure"
fi
exit "$status"
