#!/usr/bin/env bash
# client.install: installs the client component of a build tree into a
# temporary prefix, builds tests/client/consumer against it with
# find_package(selp-client), and runs the consumer against a real selpd.
# Usage: install_test.sh CMAKE BUILD_DIR SOURCE_DIR SELPD WORK_DIR CXX [SANITIZE]
set -uo pipefail

cmake="$1" build="$2" source="$3" selpd="$4" work="$5" cxx="$6"
sanitize="${7:-}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=selpd_fixture.sh
source "$here/selpd_fixture.sh"

rm -rf "$work"
mkdir -p "$work"
trap stop_selpd EXIT

prefix="$work/prefix"
echo "== installing the client into the temporary prefix"
if ! timeout 120 "$cmake" --install "$build" --prefix "$prefix" \
  --component selp_client >"$work/install.log" 2>&1; then
  cat "$work/install.log" >&2
  echo "FAIL: cmake --install" >&2
  exit 1
fi
for f in include/selp/client/client.h include/selp/common/error.h; do
  [[ -f "$prefix/$f" ]] || { echo "FAIL: $f not installed" >&2; exit 1; }
done

flags=()
if [[ -n "$sanitize" ]]; then
  # The installed static libraries were built with sanitizers.
  flags+=("-DCMAKE_CXX_FLAGS=-fsanitize=$sanitize"
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=$sanitize")
fi
echo "== configuring and building the consumer"
if ! timeout 300 "$cmake" -S "$source/tests/client/consumer" \
  -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release "${flags[@]}" \
  >"$work/configure.log" 2>&1; then
  cat "$work/configure.log" >&2
  echo "FAIL: configuring the consumer" >&2
  exit 1
fi
if ! timeout 300 "$cmake" --build "$work/consumer" >"$work/build.log" 2>&1; then
  cat "$work/build.log" >&2
  echo "FAIL: building the consumer" >&2
  exit 1
fi

echo "== running the consumer against selpd"
start_selpd "$selpd" "$work/selpd.log" || exit 1
timeout 60 "$work/consumer/consumer" "$SELPD_URL"
status=$?
if ((status != 0)); then
  echo "FAIL: the consumer exited with $status; selpd's log:" >&2
  cat "$work/selpd.log" >&2
  exit 1
fi
echo "PASS"
