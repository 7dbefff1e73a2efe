# Sourced: N selpd replicas behind nginx on 127.0.0.1, the topology of
# docker/compose.yaml without Docker, using docker/nginx.conf with the
# upstream servers, the listen port and the file paths rewritten.
#   cluster_start SELPD N WORK_DIR  -> sets CLUSTER_URL (the load balancer)
#                                      and CLUSTER_REPLICAS (their ports),
#                                      or returns 1
#   cluster_stop                    -> stops nginx and the replicas
# Needs nginx, curl and python3 (scripts/packages.txt). Every wait is bounded.

CLUSTER_URL=""
CLUSTER_REPLICAS=()
CLUSTER_PIDS=()

_cluster_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

_cluster_wait_for() {  # URL: until it answers 200, at most 20 s
  for _ in $(seq 200); do
    curl -fsS -o /dev/null --max-time 1 "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "local-cluster: $1 did not come up" >&2
  return 1
}

cluster_start() {
  local selpd="$1" replicas="$2" work="$3"
  local here
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  local nginx
  nginx="$(command -v nginx || echo /usr/sbin/nginx)"
  if [[ ! -x "$nginx" ]]; then
    echo "local-cluster: nginx is not installed (scripts/install-deps.sh)" >&2
    return 1
  fi
  mkdir -p "$work"
  chmod 755 "$work"  # nginx's workers may run as another user
  CLUSTER_REPLICAS=()
  local i port servers=""
  for ((i = 0; i < replicas; i++)); do
    port="$(_cluster_free_port)"
    "$selpd" --host 127.0.0.1 --port "$port" --log-level warn \
      >"$work/selpd-$i.log" 2>&1 &
    CLUSTER_PIDS+=($!)
    CLUSTER_REPLICAS+=("$port")
    servers+="    server 127.0.0.1:$port max_fails=3 fail_timeout=5s;\n"
  done
  for port in "${CLUSTER_REPLICAS[@]}"; do
    _cluster_wait_for "http://127.0.0.1:$port/readyz" || return 1
  done
  local lb_port
  lb_port="$(_cluster_free_port)"
  sed -e "s|^    server selpd:8080.*|$servers|" \
      -e "s|listen 8080;|listen 127.0.0.1:$lb_port;|" \
      -e "s|/tmp/|$work/|g" \
      -e "s|/dev/stderr|$work/nginx-error.log|" \
      "$here/../docker/nginx.conf" >"$work/nginx.conf"
  if ! grep -q "127.0.0.1:${CLUSTER_REPLICAS[0]}" "$work/nginx.conf"; then
    echo "local-cluster: docker/nginx.conf has no 'server selpd:8080' line" >&2
    return 1
  fi
  "$nginx" -p "$work" -c "$work/nginx.conf" -g 'daemon off;' &
  CLUSTER_PIDS+=($!)
  CLUSTER_URL="http://127.0.0.1:$lb_port"
  _cluster_wait_for "$CLUSTER_URL/healthz"
}

cluster_stop() {
  local pid
  for pid in "${CLUSTER_PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${CLUSTER_PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
  CLUSTER_PIDS=()
  CLUSTER_REPLICAS=()
  CLUSTER_URL=""
}
