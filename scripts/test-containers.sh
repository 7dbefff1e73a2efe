#!/usr/bin/env bash
# Builds the selp image with podman and runs it the ways docker/ describes:
#   1. one replica, read-only as in Kubernetes: /healthz, /readyz, /plan,
#      /simulate, the image's health check, the user it runs as;
#   2. the compose topology (docker/compose.yaml through podman-compose):
#      selpd replicas behind nginx and the eval job; the report must exist,
#      equal an in-process run of the same tasks, and every replica must
#      have served;
#   3. the Kubernetes Jobs' commands as the manifests state them (docker/k8s:
#      shard index from JOB_COMPLETION_INDEX, then the merge, read-only root
#      with the manifests' volumes), against a selpd reachable as "selpd";
#      the merged report must equal the in-process one, and a merge with a
#      shard missing must fail.
#
# Usage: scripts/test-containers.sh [--base-image NAME] [--skip-build] [--keep]
#   --base-image NAME  the Debian 12 image to build on (default
#                      localhost/debian:bookworm-minbase, made with debootstrap
#                      from the Debian mirror when missing and kept in podman's
#                      image store as the cache; debian:12 where a registry is
#                      reachable)
#   --skip-build       use the images built by an earlier run
#   --keep             leave the containers, networks and volumes for a look
#
# Needs on the host: root (rootful podman), podman and podman-compose (Debian
# 12: 4.3.1 and 1.0.3), runc, debootstrap for the default base image,
# python3 with yaml, curl. Unless CONTAINERS_CONF names a containers.conf of
# the caller's, the script writes its own for its podman calls, with the
# settings restricted sandboxes need: default_ulimits = [] under
# [containers] (containers inherit the host's limits: podman's defaults raise
# nofile and nproc, which fails where the sandbox lacks CAP_SYS_RESOURCE),
# runtime = "runc" under [engine] (crun refuses cgroups in hybrid mode),
# cgroup_manager = "cgroupfs" and events_logger = "file" where there is no
# systemd.
# EVAL_TASKS (24) and EVAL_PLANNERS (selp,bfs) size the evaluations.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
base_image="localhost/debian:bookworm-minbase"
build=1
keep=0
while (($# > 0)); do
  case "$1" in
    --base-image) base_image="$2"; shift 2 ;;
    --skip-build) build=0; shift ;;
    --keep) keep=1; shift ;;
    -h | --help) sed -n '2,/^set /p' "${BASH_SOURCE[0]}" | grep '^#' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test-containers: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done

image=localhost/selp:test
lb_image=localhost/selp-nginx:test
tasks="${EVAL_TASKS:-24}"
planners="${EVAL_PLANNERS:-selp,bfs}"
seed=7
project=selptest
work="$(mktemp -d)"
started=$SECONDS

say() { echo "test-containers: $*"; }
die() { echo "test-containers: FAIL: $*" >&2; exit 1; }

for tool in podman podman-compose python3 curl; do
  command -v "$tool" >/dev/null || die "needs $tool (apt-get install $tool)"
done
[[ "$(id -u)" -eq 0 ]] || die "needs rootful podman: run as root"
python3 -c 'import yaml' 2>/dev/null || die "needs python3-yaml"

if [[ -z "${CONTAINERS_CONF:-}" ]]; then
  export CONTAINERS_CONF="$work/containers.conf"
  {
    printf '[containers]\ndefault_ulimits = []\n[engine]\nevents_logger = "file"\n'
    command -v runc >/dev/null && printf 'runtime = "runc"\n'
    [[ -d /run/systemd/system ]] || printf 'cgroup_manager = "cgroupfs"\n'
  } >"$CONTAINERS_CONF"
fi

cleanup() {
  if ((keep)); then
    say "kept: containers selp-one, ${project}_*, selp-k8s-*; network ${project}-k8s"
  else
    podman rm -f -t 2 selp-one selp-k8s-selpd >/dev/null 2>&1 || true
    (cd "$root/docker" && podman-compose -p "$project" -f compose.yaml down -v) >/dev/null 2>&1 || true
    podman network rm -f "${project}-k8s" >/dev/null 2>&1 || true
    podman volume rm -f "${project}-k8s-reports" >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

wait_http() {  # URL SECONDS
  local deadline=$((SECONDS + $2))
  until curl -fsS -o /dev/null "$1" 2>/dev/null; do
    ((SECONDS < deadline)) || return 1
    sleep 1
  done
}

# --- Images --------------------------------------------------------------
if ! podman image exists "$base_image"; then
  [[ "$base_image" == localhost/* ]] ||
    die "base image $base_image is missing and only a localhost/ one is made here"
  command -v debootstrap >/dev/null || die "needs debootstrap to make $base_image"
  # The host's own Debian mirror (DEBIAN_MIRROR overrides it). Debian 12
  # may have no sources.list at all (deb822 only): a missing file is no error.
  mirror="${DEBIAN_MIRROR:-$(
    { grep -h '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '{print $2}'
      grep -h '^deb ' /etc/apt/sources.list 2>/dev/null | awk '{print $2}'
      true; } | grep -v security | head -n 1)}"
  [[ -n "$mirror" ]] || die "no Debian mirror in the apt sources: set DEBIAN_MIRROR"
  say "making $base_image with debootstrap from $mirror (once; podman keeps it)"
  debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" \
    >"$work/debootstrap.log" 2>&1 || { tail -20 "$work/debootstrap.log" >&2; die "debootstrap"; }
  # As Debian's own images: no downloaded packages, no package lists.
  rm -rf "$work/rootfs"/var/cache/apt/archives/*.deb "$work/rootfs"/var/lib/apt/lists/*
  tar -C "$work/rootfs" -c . | podman import - "$base_image" >/dev/null
  rm -rf "$work/rootfs"
fi

if ((build)); then
  say "building $image on $base_image"
  build_start=$SECONDS
  podman build --format docker --build-arg "BASE_IMAGE=$base_image" \
    --ignorefile "$root/docker/Dockerfile.dockerignore" \
    -f "$root/docker/Dockerfile" -t "$image" "$root" >"$work/build.log" 2>&1 ||
    { tail -40 "$work/build.log" >&2; die "podman build"; }
  say "image built in $((SECONDS - build_start)) s"
  # The load balancer of the compose file, from the same Debian base (no
  # registry needed): Debian's nginx 1.22, as nginx:1.22 elsewhere.
  printf 'FROM %s\nRUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends nginx && rm -rf /var/lib/apt/lists/*\nCMD ["nginx", "-g", "daemon off;"]\n' \
    "$base_image" >"$work/Containerfile.nginx"
  podman build --format docker -f "$work/Containerfile.nginx" -t "$lb_image" "$work" \
    >"$work/build-nginx.log" 2>&1 || { tail -20 "$work/build-nginx.log" >&2; die "nginx image"; }
fi
podman image exists "$image" || die "no $image: run without --skip-build"
size="$(podman image inspect --format '{{.Size}}' "$image")"
say "image size $((size / 1000000)) MB"

# --- The in-process reference ------------------------------------------------
# The same binary, one process, no server: the report every topology must equal.
podman run --rm --read-only --tmpfs /tmp -v "$work:/out:Z" --user 0 "$image" sh -c "
  selp dataset generate --domain drone --tasks $tasks --seed $seed --out /tmp/d.jsonl &&
  selp eval --dataset /tmp/d.jsonl --compare $planners --concurrency 2 \
    --out /out/single --no-progress >/dev/null" || die "in-process evaluation"

# --- 1. One replica ----------------------------------------------------------
port="$(free_port)"
podman run -d --name selp-one --read-only -p "127.0.0.1:$port:8080" "$image" >/dev/null
wait_http "http://127.0.0.1:$port/healthz" 30 || { podman logs selp-one >&2; die "/healthz"; }
curl -fsS "http://127.0.0.1:$port/readyz" >/dev/null || die "/readyz"
curl -fsS -H 'Content-Type: application/json' --data @"$root/data/examples/plan_drone.json" \
  "http://127.0.0.1:$port/plan" >"$work/plan.json" || die "/plan"
python3 -c 'import json,sys; a=json.load(open(sys.argv[1])); assert a["verdict"]["safe"], a' \
  "$work/plan.json" || die "/plan answer"
curl -fsS -H 'Content-Type: application/json' "http://127.0.0.1:$port/simulate" -d \
  '{"env": {"domain": "drone", "rooms": [{"id": "lab", "floor": 1, "position": [2, 1, 0.5]}]}, "plan": ["lab"]}' \
  >"$work/simulate.json" || die "/simulate"
[[ "$(podman exec selp-one id -u):$(podman exec selp-one id -g)" == 10001:10001 ]] ||
  die "the image does not run as 10001:10001"
podman healthcheck run selp-one >/dev/null || die "the image's HEALTHCHECK fails"
podman rm -f -t 2 selp-one >/dev/null
say "one replica: /healthz /readyz /plan /simulate, health check, uid 10001, read-only root"

# --- 2. Compose: replicas behind nginx, the eval job --------------------------
compose_start=$SECONDS
lb_port="$(free_port)"
(
  cd "$root/docker"
  SELP_IMAGE="$image" SELP_LB_IMAGE="$lb_image" SELP_LB_PORT="$lb_port" \
    SELPD_REPLICAS=2 EVAL_TASKS="$tasks" EVAL_SEED="$seed" EVAL_PLANNERS="$planners" \
    EVAL_CONCURRENCY=4 podman-compose -p "$project" -f compose.yaml up -d --no-build
) >"$work/compose.log" 2>&1 || { tail -30 "$work/compose.log" >&2; die "podman-compose up"; }
eval_container="${project}_eval_1"
status="$(timeout 900 podman wait "$eval_container")" || die "the eval job did not finish in 900 s"
podman logs "$eval_container" >"$work/eval.log" 2>&1 || true
[[ "$status" == 0 ]] || { tail -20 "$work/eval.log" >&2; die "the eval job exited $status"; }
compose_s=$((SECONDS - compose_start))
# The report is in the job's volume (podman cp of a stopped container reads
# the image's directory, not the volume mounted over it).
reports_volume="$(podman inspect --format \
  '{{range .Mounts}}{{if eq .Destination "/reports"}}{{.Name}}{{end}}{{end}}' "$eval_container")"
[[ -n "$reports_volume" ]] || die "the eval job has no /reports volume"
podman run --rm -v "$reports_volume:/reports:ro" -v "$work:/out:Z" --user 0 \
  --entrypoint cp "$image" -r /reports /out/compose || die "cannot read the eval job's report"
for f in report.json report.md sf_by_constraints.svg et_by_constraints.svg; do
  [[ -s "$work/compose/$f" ]] || die "compose: $f missing"
done
python3 "$root/tests/deploy/compare_reports.py" "$work/single/report.json" \
  "$work/compose/report.json" "$tasks" || die "compose report differs from in-process"
replicas=0
for container in $(podman ps -a --format '{{.Names}}' | grep "^${project}_selpd_"); do
  served="$(podman exec "$container" curl -fsS http://127.0.0.1:8080/metrics |
    awk '/^selp_http_requests_total\{route="\/plan",method="POST",status="200"\}/ {print $2}')"
  [[ -n "$served" && "$served" != 0 ]] || die "$container served no /plan request"
  say "compose: $container answered $served /plan requests"
  replicas=$((replicas + 1))
done
((replicas >= 2)) || die "compose started $replicas selpd replicas, expected 2"
(cd "$root/docker" && podman-compose -p "$project" -f compose.yaml down -v) >/dev/null 2>&1
say "compose: report equals the in-process run; eval took ${compose_s} s"

# --- 3. The Kubernetes Jobs' commands ----------------------------------------
# Each Job's container command, environment and volumes as the manifests
# state them, run with podman: read-only root, the emptyDir and claim as
# volumes, the Service as the network alias "selpd".
python3 - "$root/docker/k8s" "$work/k8s" "$tasks" "$planners" <<'PY'
import json, pathlib, sys, yaml
k8s, out, tasks, planners = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3], sys.argv[4]
out.mkdir()
jobs = {}
for path in [k8s / "eval-job.yaml", k8s / "merge" / "eval-merge-job.yaml"]:
    for doc in yaml.safe_load_all(path.read_text()):
        if doc and doc["kind"] == "Job":
            jobs[doc["metadata"]["name"]] = doc
for name, job in jobs.items():
    spec = job["spec"]
    c = spec["template"]["spec"]["containers"][0]
    env = {e["name"]: e["value"] for e in c.get("env", [])}
    env.update({"TASKS": tasks, "PLANNERS": planners} if "TASKS" in env else {})
    volumes = {v["name"]: v for v in spec["template"]["spec"]["volumes"]}
    mounts = [(m["mountPath"], "emptyDir" in volumes[m["name"]]) for m in c["volumeMounts"]]
    (out / f"{name}.json").write_text(json.dumps({
        "command": c["command"] + c.get("args", []), "env": env, "mounts": mounts,
        "completions": spec.get("completions", 1), "indexed": spec.get("completionMode") == "Indexed"}))
PY
network="${project}-k8s"
volume="${project}-k8s-reports"
podman network create "$network" >/dev/null
podman volume create "$volume" >/dev/null
podman run -d --name selp-k8s-selpd --network "$network" --network-alias selpd --read-only \
  "$image" selpd --host 0.0.0.0 --port 8080 >/dev/null

run_job() {  # NAME [INDEX]
  local spec="$work/k8s/$1.json" args=()
  mapfile -t args < <(python3 - "$spec" "${2:-}" <<'PY'
import json, sys
job = json.load(open(sys.argv[1]))
for path, empty in job["mounts"]:
    print("--tmpfs" if empty else "-v"); print(path if empty else f"VOLUME:{path}")
for k, v in job["env"].items():
    print("-e"); print(f"{k}={v}")
if job["indexed"] and sys.argv[2]:
    print("-e"); print(f"JOB_COMPLETION_INDEX={sys.argv[2]}")
print("--entrypoint"); print(job["command"][0])
print("IMAGE")
for a in job["command"][1:]:
    print(a)
PY
  )
  args=("${args[@]/#VOLUME:/$volume:}")
  args=("${args[@]/#IMAGE/$image}")
  podman run --rm --read-only --network "$network" --user 10001:10001 "${args[@]}"
}

wait_selpd() {
  local deadline=$((SECONDS + 30))
  until podman exec selp-k8s-selpd curl -fsS -o /dev/null http://127.0.0.1:8080/readyz 2>/dev/null; do
    ((SECONDS < deadline)) || die "k8s: selpd not ready"
    sleep 1
  done
}
wait_selpd
shards="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["completions"])' "$work/k8s/selp-eval.json")"
k8s_start=$SECONDS
pids=()
for ((k = 0; k < shards; k++)); do
  run_job selp-eval "$k" >"$work/shard-$k.log" 2>&1 &
  pids+=($!)
done
for k in "${!pids[@]}"; do
  wait "${pids[$k]}" || { tail -20 "$work/shard-$k.log" >&2; die "k8s: shard $k failed"; }
done
run_job selp-eval-merge >"$work/merge.log" 2>&1 || { cat "$work/merge.log" >&2; die "k8s: merge failed"; }
k8s_s=$((SECONDS - k8s_start))
podman run --rm -v "$volume:/reports" -v "$work:/out:Z" --user 0 --entrypoint cp "$image" \
  -r /reports/merged /out/k8s-merged
python3 "$root/tests/deploy/compare_reports.py" "$work/single/report.json" \
  "$work/k8s-merged/report.json" "$tasks" || die "k8s: merged report differs from in-process"
# A shard gone missing: the merge Job must fail, not shrink the test set.
podman run --rm -v "$volume:/reports" --user 0 --entrypoint rm "$image" -rf /reports/shard-1 /reports/merged
if run_job selp-eval-merge >"$work/merge-partial.log" 2>&1; then
  die "k8s: the merge succeeded with a shard missing"
fi
say "k8s: $shards shards + merge equal the in-process run (${k8s_s} s); a missing shard fails the merge"
say "passed in $((SECONDS - started)) s"
