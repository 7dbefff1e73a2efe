#!/usr/bin/env bash
# Prints, one per line and sorted, the Debian packages that own the shared
# libraries the given executables load (their ldd closure), without the
# ones every Debian system has (libc6, libgcc-s1, libstdc++6). The container
# image's runtime stage installs exactly these.
#
# Usage: scripts/runtime-packages.sh EXECUTABLE...
set -euo pipefail

(($# > 0)) || { echo "runtime-packages: usage: $0 EXECUTABLE..." >&2; exit 2; }

owner() {
  # dpkg knows a library by the path its package installed, which on a
  # merged-/usr system may differ from the one ldd prints.
  local path="$1" candidate
  for candidate in "$path" "$(readlink -f "$path")" "/usr$path" "${path#/usr}"; do
    dpkg-query -S "$candidate" 2>/dev/null | head -n 1 | cut -d: -f1 && return 0
  done
  echo "runtime-packages: no package owns $path" >&2
  return 1
}

for executable in "$@"; do
  ldd "$executable" | awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }'
done | sort -u | while read -r library; do owner "$library"; done |
  grep -Ev '^(libc6|libgcc-s1|libstdc\+\+6)$' | sort -u
