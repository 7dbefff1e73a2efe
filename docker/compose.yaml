# A local batch evaluation: N selpd replicas behind nginx, and an evaluation
# job that generates a test set and evaluates it through the load balancer,
# writing its report to the `reports` volume. From the repository root:
#
#   docker compose -f docker/compose.yaml up --build --scale selpd=3 \
#     --abort-on-container-exit --exit-code-from eval
#   docker compose -f docker/compose.yaml cp eval:/reports ./reports
#
# EVAL_DOMAIN, EVAL_TASKS, EVAL_SEED, EVAL_PLANNERS and EVAL_CONCURRENCY
# choose the evaluation (defaults below).
name: selp-eval

services:
  selpd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: selp:latest
    command: ["selpd", "--host", "0.0.0.0", "--port", "8080"]
    environment:
      SELP_LOG_LEVEL: warn
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/readyz"]
      interval: 5s
      timeout: 3s
      retries: 5
    deploy:
      replicas: 2

  lb:
    image: nginx:1.22
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    depends_on:
      selpd:
        condition: service_healthy
    ports:
      - "8080:8080"

  eval:
    image: selp:latest
    depends_on:
      - lb
    volumes:
      - reports:/reports
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >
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
