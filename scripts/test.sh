#!/usr/bin/env bash
# Installs what is missing, builds with tests and runs every test with ctest.
# Exits non-zero if anything fails.
#
# Usage: scripts/test.sh [--werror] [--sanitize]
#   --werror     treat compiler warnings as errors (SELP_WARNINGS_AS_ERRORS)
#   --sanitize   build a separate tree, build-asan/, with AddressSanitizer and
#                UndefinedBehaviorSanitizer and run the tests there
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
werror=OFF
sanitize=0
for arg in "$@"; do
  case "$arg" in
    --werror) werror=ON ;;
    --sanitize) sanitize=1 ;;
    -h | --help)
      sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "test.sh: unknown option '$arg' (try --help)" >&2
      exit 2
      ;;
  esac
done

"$root/scripts/install-deps.sh"

# Every option is given explicitly, so that a flag from an earlier run does
# not linger in the CMake cache.
cmake_args=(-DSELP_BUILD_TESTS=ON "-DSELP_WARNINGS_AS_ERRORS=$werror")
ctest_args=(--output-on-failure -j2)
if ((sanitize)); then
  build_dir="$root/build-asan"
  cmake_args+=("-DSELP_SANITIZE=address,undefined" -DCMAKE_BUILD_TYPE=Debug
              -DSELP_BUILD_BENCH=OFF)
  # The sanitizer run covers the compiled tests. The repository sanity
  # checks do not depend on the build, and the weights reproduction is a
  # long optimised computation: both run in the normal build, as does the
  # hostile-client suite, whose latency bounds assume an optimised selpd.
  ctest_args+=(--exclude-regex '^((sanity|repro)\.|server\.hostile$)')
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
else
  build_dir="$root/build"
  cmake_args+=(-DSELP_SANITIZE= -DSELP_BUILD_BENCH=ON)
fi

"$root/scripts/build.sh" --build-dir "$build_dir" "${cmake_args[@]}"

echo "test.sh: running ctest in ${build_dir#"$root"/}/"
cd "$build_dir"
ctest "${ctest_args[@]}"
