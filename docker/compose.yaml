# A local batch evaluation: selpd replicas (deploy.replicas) behind nginx,
# and an evaluation job that generates a test set and evaluates it through
# the load balancer, writing its report to the `reports` volume. From the
# repository root, with Docker Compose:
#
#   docker compose -f docker/compose.yaml up --build \
#     --abort-on-container-exit --exit-code-from eval
#   docker compose -f docker/compose.yaml cp eval:/reports ./reports
#
# or with podman-compose (1.0.3 and later), after building the image
# (docker/README.md):
#
#   podman-compose -f docker/compose.yaml up --abort-on-container-exit
#
# The file keeps to what both accept: healthcheck tests in string form, the
# replica count in deploy.replicas, and an eval job that waits for the load
# balancer itself (podman-compose ignores depends_on conditions).
# EVAL_DOMAIN, EVAL_TASKS, EVAL_SEED, EVAL_PLANNERS and EVAL_CONCURRENCY
# choose the evaluation; SELPD_REPLICAS the replica count; SELP_IMAGE and
# SELP_LB_IMAGE the images (defaults below); BASE_IMAGE the Debian 12 image
# the selp image is built on.
name: selp-eval

services:
  selpd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        BASE_IMAGE: ${BASE_IMAGE:-debian:12}
    image: ${SELP_IMAGE:-selp:latest}
    command: ["selpd", "--host", "0.0.0.0", "--port", "8080"]
    environment:
      SELP_LOG_LEVEL: warn
    healthcheck:
      test: "curl -fsS http://127.0.0.1:8080/readyz || exit 1"
      interval: 5s
      timeout: 3s
      retries: 5
    deploy:
      replicas: ${SELPD_REPLICAS:-2}

  lb:
    image: ${SELP_LB_IMAGE:-nginx:1.22}
    command: ["nginx", "-g", "daemon off;"]
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    depends_on:
      selpd:
        condition: service_healthy
    ports:
      - "${SELP_LB_PORT:-8080}:8080"

  eval:
    image: ${SELP_IMAGE:-selp:latest}
    depends_on:
      - lb
    # A job, not a daemon: the image's health check would probe a port
    # where nothing listens.
    healthcheck:
      test: ["NONE"]
    volumes:
      - reports:/reports
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >
        tries=0;
        until curl -fsS -o /dev/null http://lb:8080/readyz; do
          tries=$$((tries + 1));
          if [ "$$tries" -ge 60 ]; then
            echo "eval: the load balancer is not ready after 60 s" >&2; exit 1;
          fi;
          sleep 1;
        done &&
        selp dataset generate --domain "$${EVAL_DOMAIN}" --tasks "$${EVAL_TASKS}"
        --seed "$${EVAL_SEED}" --out /tmp/dataset.jsonl &&
        selp eval --dataset /tmp/dataset.jsonl --server http://lb:8080
        --compare "$${EVAL_PLANNERS}" --concurrency "$${EVAL_CONCURRENCY}"
        --out /reports --no-progress
    environment:
      EVAL_DOMAIN: ${EVAL_DOMAIN:-drone}
      EVAL_TASKS: ${EVAL_TASKS:-500}
      EVAL_SEED: ${EVAL_SEED:-7}
      EVAL_PLANNERS: ${EVAL_PLANNERS:-selp,unconstrained,reprompt,bfs,optimal}
      EVAL_CONCURRENCY: ${EVAL_CONCURRENCY:-8}

volumes:
  reports:
