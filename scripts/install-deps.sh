#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/packages.txt that are not
# installed yet. Idempotent and quiet: when nothing is missing it only says
# so (no apt-get update). Uses sudo when not run as root.
#
# Usage: scripts/install-deps.sh [--build-only] [PACKAGE_LIST]
#   --build-only   only the packages above the list's "#@ test-only" line:
#                  what building selp needs (the container image's build stage)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build_only=0
if [[ "${1:-}" == "--build-only" ]]; then
  build_only=1
  shift
fi
list="${1:-$here/packages.txt}"

if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps: this script needs Debian 12 (dpkg and apt-get)" >&2
  exit 1
fi

section() {
  if ((build_only)); then sed -n '/^#@ test-only/q;p' "$list"; else cat "$list"; fi
}
mapfile -t wanted < <(section | sed -e 's/#.*//' -e 's/[[:space:]]//g' | grep -v '^$')

missing=()
for package in "${wanted[@]}"; do
  status="$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)"
  [[ "$status" == "installed" ]] || missing+=("$package")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#wanted[@]} packages are installed"
  exit 0
fi

sudo=()
if [[ "$(id -u)" -ne 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: missing packages (${missing[*]}); run as root or install sudo" >&2
    exit 1
  fi
  sudo=(sudo)
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
apt_get=("${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -q -y
         -o Dpkg::Use-Pty=0)
if ! "${apt_get[@]}" update >"$log" 2>&1 ||
   ! "${apt_get[@]}" install --no-install-recommends "${missing[@]}" >>"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "install-deps: apt-get failed (output above)" >&2
  exit 1
fi
echo "install-deps: done"
