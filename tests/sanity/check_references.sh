#!/usr/bin/env bash
# The repository stands alone: no file cites a document that is not in it.
# Run by ctest as sanity.check_references. Fails on
#   1. a mention of a document by its capitalised name ("NAME.md",
#      "NAME §3") that is no file of the repository, or of a path into the
#      folder of outside material beside the checkout;
#   2. a relative markdown link `[text](target)` in a *.md file whose target
#      does not exist (fragments are not checked, fenced code is skipped).
# `.ci/run` is exempt: it alone may point optional suites at that folder.
# Usage: check_references.sh [SOURCE_DIR]   (default: the repository root)
set -uo pipefail

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
root="$(cd "$root" && pwd -P)"
cd "$root" || exit 2
self="tests/sanity/check_references.sh"

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# Tracked and new (not ignored) files in a git checkout, everything outside
# build trees otherwise.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard |
    while IFS= read -r f; do [[ -f "$f" ]] && printf '%s\n' "$f"; done)
else
  mapfile -t files < <(find . -type f -not -path './.git/*' \
    -not -path './build*' | sed 's|^\./||')
fi
scan=()
for f in "${files[@]}"; do
  [[ "$f" == .ci/run || "$f" == "$self" ]] || scan+=("$f")
done

# 1: citations of documents the repository does not have. The outside
# folder's name is put together so that this file does not name it.
outside='sha''red'
declare -A have
for f in "${files[@]}"; do
  [[ "$f" == *.md ]] && have["$(basename "$f")"]=1
done
if ((${#scan[@]} > 0)); then
  while IFS=: read -r file line text; do
    while IFS= read -r name; do
      name="${name% §}"
      [[ "$name" == *.md ]] || name="$name.md"
      [[ -n "${have[$name]:-}" ]] ||
        fail "$file:$line: cites $name, which is not in the repository"
    done < <(grep -oE '\b[A-Z][A-Z0-9_]*(\.md\b| §)' <<<"$text")
  done < <(printf '%s\0' "${scan[@]}" |
    xargs -0 grep -nIE -- '\b[A-Z][A-Z0-9_]*(\.md\b| §)' 2>/dev/null)
  while IFS= read -r hit; do
    fail "$hit: a path into the folder beside the checkout"
  done < <(printf '%s\0' "${scan[@]}" |
    xargs -0 grep -nIE -- "\\.\\./$outside/" 2>/dev/null)
fi

# 2: relative links in markdown files.
for f in "${scan[@]}"; do
  [[ "$f" == *.md ]] || continue
  dir="$(dirname "$f")"
  while IFS=$'\t' read -r line target; do
    path="${target%%#*}"
    [[ -z "$path" ]] && continue  # a link to an anchor of the same page
    if [[ "$path" == /* ]]; then
      resolved="$root$path"
    else
      resolved="$dir/$path"
    fi
    [[ -e "$resolved" ]] || fail "$f:$line: link to '$target', which does not exist"
  done < <(awk '
    /^[[:space:]]*(```|~~~)/ { fenced = !fenced; next }
    fenced { next }
    {
      rest = $0
      while (match(rest, /\]\([^) \t]+/)) {
        target = substr(rest, RSTART + 2, RLENGTH - 2)
        rest = substr(rest, RSTART + RLENGTH)
        if (target ~ /^[a-zA-Z][a-zA-Z0-9+.-]*:/) continue  # http:, mailto:, ...
        gsub(/^<|>$/, "", target)
        print FNR "\t" target
      }
    }' "$f")
done

if ((failures > 0)); then
  echo "$failures reference check(s) failed" >&2
  exit 1
fi
echo "reference checks passed (${#scan[@]} files)"
