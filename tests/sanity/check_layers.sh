#!/usr/bin/env bash
# The include graph follows the layers (docs/README.md, "Layout"), run by
# ctest as sanity.check_layers:
#
#   core  <-  sim, backends  <-  service  <-  eval  <-  server, cli
#   (client sits on core's common; tests use anything but bench; bench uses
#   anything and nothing uses bench)
#
#   1. a rooted include "selp/<module>/..." names a module of a layer the
#      including directory may use (core/ includes no sim, backends,
#      service, eval, server, client or cli header; service/ no server,
#      client, eval or cli header; ...);
#      and a selp/<module>/ header lives in its owner's include/ directory;
#   2. no file outside bench/ includes a header of bench/, and no
#      CMakeLists.txt outside bench/ names bench/ (but the top one adding
#      it) or a bench target;
#   3. an unrooted include "x.h" resolves inside the including file's own
#      top-level directory (tests/ may reach any module's private headers);
#      across modules headers are included rooted, through their library;
#   4. third-party walls: <httplib.h> only in server/, backends/, client/;
#      ODE (<ode/...>) only in sim/src/; core/ and service/ never include
#      either (check_includes.sh has the finer httplib rule).
# Usage: check_layers.sh [SOURCE_DIR]   (default: the repository root)
set -uo pipefail

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
root="$(cd "$root" && pwd -P)"
cd "$root" || exit 2

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard |
    while IFS= read -r f; do [[ -f "$f" ]] && printf '%s\n' "$f"; done)
else
  mapfile -t files < <(find . -type f -not -path './.git/*' \
    -not -path './build*' | sed 's|^\./||')
fi
sources=()
headers=()
cmake_files=()
for f in "${files[@]}"; do
  case "$f" in
    *.h | *.hh | *.hpp | *.ipp | *.inl) sources+=("$f") headers+=("$f") ;;
    *.c | *.cc | *.cpp | *.cxx) sources+=("$f") ;;
  esac
  case "$f" in
    CMakeLists.txt | */CMakeLists.txt | *.cmake) cmake_files+=("$f") ;;
  esac
done

# The top-level directory that owns selp/<module>/ headers.
owner_of() {
  case "$1" in
    common | ltl | automata | voting | domain | plan | translate | draw)
      echo core ;;
    sim | backends | service | eval | server | client) echo "$1" ;;
    *) echo "" ;;
  esac
}

# The layers a top-level directory may include (its own included).
allowed_for() {
  case "$1" in
    core) echo "core" ;;
    sim) echo "core sim" ;;
    backends) echo "core backends" ;;
    service) echo "core sim backends service" ;;
    eval) echo "core sim backends service eval" ;;
    client) echo "core client" ;;
    server) echo "core sim backends service server" ;;
    cli) echo "core sim backends service eval client cli" ;;
    tests) echo "core sim backends service eval client server cli tests" ;;
    *) echo "*" ;;  # bench/ and anything else
  esac
}

include_re='^[[:space:]]*#[[:space:]]*include[[:space:]]*'

for f in "${sources[@]}"; do
  top="${f%%/*}"
  [[ "$top" == "$f" ]] && top=""
  allowed=" $(allowed_for "$top") "
  dir="$(dirname "$f")"
  while IFS= read -r line; do
    if [[ "$line" =~ \<([^\>]+)\> ]]; then
      name="${BASH_REMATCH[1]}"
      case "$name" in
        httplib.h)
          case "$top" in
            server | backends | client) ;;
            *) fail "$f includes <httplib.h> (only server/, backends/, client/)" ;;
          esac
          ;;
        ode/*)
          [[ "$f" == sim/src/* ]] ||
            fail "$f includes ODE <$name> (only sim/src/; core/ is pure computation)"
          ;;
      esac
      continue
    fi
    [[ "$line" =~ \"([^\"]+)\" ]] || continue
    name="${BASH_REMATCH[1]}"
    if [[ "$name" == bench/* ]] && [[ "$top" != bench ]]; then
      fail "$f includes the bench header \"$name\" (nothing uses bench/)"
      continue
    fi
    if [[ "$name" =~ ^selp/([a-z_]+)/ ]]; then
      owner="$(owner_of "${BASH_REMATCH[1]}")"
      if [[ -z "$owner" ]]; then
        fail "$f includes \"$name\": no module selp/${BASH_REMATCH[1]}/"
      elif [[ "$allowed" != *" * "* && "$allowed" != *" $owner "* ]]; then
        fail "$f ($top/) includes \"$name\" of $owner/ (allowed: $(allowed_for "$top"))"
      fi
      continue
    fi
    [[ "$top" == bench ]] && continue
    # Unrooted: where does it resolve?
    matches=()
    [[ -f "$dir/$name" ]] && matches+=("$dir/$name")
    for h in "${headers[@]}"; do
      [[ "$h" == */"$name" && "$h" != "$dir/$name" ]] && matches+=("$h")
    done
    ((${#matches[@]} == 0)) && continue  # generated (build tree)
    own=0
    in_bench=0
    for m in "${matches[@]}"; do
      [[ "$m" == "$top"/* ]] && own=1
      [[ "$m" == bench/* ]] && in_bench=1
    done
    if ((own)); then
      continue
    elif ((in_bench)); then
      fail "$f includes \"$name\" of bench/ (nothing uses bench/)"
    elif [[ "$top" != tests ]]; then
      fail "$f includes \"$name\" of another module unrooted (${matches[0]}); include it as \"selp/<module>/...\""
    fi
  done < <(grep -E "${include_re}[<\"]" "$f")
done

# 1 (where headers live): selp/<module>/ headers sit in their owner's
# include/ directory, so the rooted name says which layer a header is in.
for h in "${headers[@]}"; do
  if [[ "$h" =~ ^([a-z_]+)/include/selp/([a-z_]+)/ ]]; then
    owner="$(owner_of "${BASH_REMATCH[2]}")"
    if [[ "$owner" != "${BASH_REMATCH[1]}" ]]; then
      fail "$h: selp/${BASH_REMATCH[2]}/ headers belong in ${owner:-a known module}/include/"
    fi
  fi
done

# 2: the build does not reach into bench/ from outside.
for f in "${cmake_files[@]}"; do
  [[ "$f" == bench/* ]] && continue
  while IFS= read -r hit; do
    line="${hit#*:}"
    if [[ "$f" == CMakeLists.txt && "$line" =~ add_subdirectory\(bench\) ]]; then
      continue
    fi
    fail "$f names bench/ or a bench target: ${line#"${line%%[![:space:]]*}"}"
  done < <(grep -nE 'bench/|selp_bench|add_subdirectory\(bench' "$f" |
    grep -vE '^[0-9]+:[[:space:]]*#')
done

if ((failures > 0)); then
  echo "$failures layer check(s) failed" >&2
  exit 1
fi
echo "layer checks passed (${#sources[@]} source files)"
