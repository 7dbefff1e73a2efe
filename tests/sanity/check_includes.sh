#!/usr/bin/env bash
# Repository sanity checks (in the spirit of Spot's tests/sanity), run by
# ctest as sanity.check_includes:
#   1. <httplib.h> is included only in server/src/http_*, backends/, client/;
#   2. core/ includes neither ODE nor httplib, and sim/ does not include
#      httplib (the module boundaries in README.md); Graphviz is included
#      only in core/src/draw/ (the one library linking it);
#   3. every SELP_* environment variable named in server/ sources is
#      documented in server/CONFIG.md;
#   4. no tracked file contains the absolute path of the directory holding
#      the checkout (machine paths do not belong in the repository).
# Usage: check_includes.sh [SOURCE_DIR]   (default: the repository root)
set -uo pipefail

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
root="$(cd "$root" && pwd -P)"
cd "$root" || exit 2

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# Source files to scan: tracked and new (not ignored) files in a git
# checkout, everything outside build trees otherwise.
if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  in_git=1
  mapfile -t files < <(git ls-files --cached --others --exclude-standard |
    while IFS= read -r f; do [[ -f "$f" ]] && printf '%s\n' "$f"; done)
else
  in_git=0
  mapfile -t files < <(find . -type f -not -path './.git/*' \
    -not -path './build*' | sed 's|^\./||')
fi
sources=()
for f in "${files[@]}"; do
  case "$f" in
    *.h | *.hh | *.hpp | *.c | *.cc | *.cpp | *.cxx | *.ipp | *.inl)
      sources+=("$f") ;;
  esac
done

include_re='^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]'

# 1 and 2: include rules (rule 1 already keeps httplib out of core/ and sim/).
for f in "${sources[@]}"; do
  if grep -Eq "${include_re}httplib\.h[>\"]" "$f"; then
    case "$f" in
      server/src/http_*) ;;
      backends/* | client/*) ;;
      *) fail "$f includes httplib.h (allowed only in server/src/http_*, backends/, client/)" ;;
    esac
  fi
  if grep -Eq "${include_re}graphviz/" "$f" && [[ "$f" != core/src/draw/* ]]; then
    fail "$f includes Graphviz (allowed only in core/src/draw/)"
  fi
  case "$f" in
    core/*)
      if grep -Eq "${include_re}ode/" "$f"; then
        fail "$f includes ODE (core/ is pure computation)"
      fi
      ;;
  esac
done

# 3: environment variables of the daemon are documented.
if [[ -d server ]]; then
  server_sources=()
  for f in "${sources[@]}"; do
    [[ "$f" == server/* ]] && server_sources+=("$f")
  done
  if ((${#server_sources[@]} > 0)); then
    mapfile -t env_names < <(grep -ohE '"SELP_[A-Z0-9_]+"' \
      "${server_sources[@]}" | tr -d '"' | sort -u)
    for name in "${env_names[@]}"; do
      if [[ ! -f server/CONFIG.md ]] || ! grep -qw -- "$name" server/CONFIG.md; then
        fail "$name is read in server/ but not documented in server/CONFIG.md"
      fi
    done
  fi
fi

# 4: no machine paths in tracked files.
parent="$(dirname "$root")"
if ((in_git)) && [[ "$parent" != "/" ]]; then
  mapfile -t offenders < <(git grep -I -l -F -e "$parent/" -- . 2>/dev/null)
  for f in "${offenders[@]}"; do
    fail "$f contains the machine path '$parent/'"
  done
fi

if ((failures > 0)); then
  echo "$failures sanity check(s) failed" >&2
  exit 1
fi
echo "sanity checks passed (${#sources[@]} source files)"
