#!/usr/bin/env bash
# Configures and builds selp (executables land in <build dir>/bin).
#
# Usage: scripts/build.sh [--build-dir DIR] [--target T]... [CMAKE_OPTION...]
#   --build-dir DIR   build tree to use (default: build/ in the repository)
#   --target T        build only target T (repeatable; default: everything)
#   anything else is passed to the CMake configure step, e.g.
#   scripts/build.sh -DCMAKE_BUILD_TYPE=Debug -DSELP_BUILD_TESTS=OFF
# Dependencies are not installed here; see scripts/install-deps.sh.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
cmake_args=()
targets=()
while (($# > 0)); do
  case "$1" in
    --build-dir)
      [[ $# -ge 2 ]] || { echo "build.sh: --build-dir needs a directory" >&2; exit 2; }
      build_dir="$2"
      shift 2
      ;;
    --build-dir=*)
      build_dir="${1#--build-dir=}"
      shift
      ;;
    --target)
      [[ $# -ge 2 ]] || { echo "build.sh: --target needs a target name" >&2; exit 2; }
      targets+=(--target "$2")
      shift 2
      ;;
    -h | --help)
      sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      cmake_args+=("$1")
      shift
      ;;
  esac
done

cmake -S "$root" -B "$build_dir" "${cmake_args[@]}"
cmake --build "$build_dir" -j "$(nproc)" "${targets[@]}"
