# NOVA and the animator as containers: `docker compose up --build` (or `docker-compose up
# --build` with Compose v1), then http://127.0.0.1:8001/docs (NOVA) and
# http://127.0.0.1:8002/docs (animator). Ports are published on the host's loopback only.
#
# Both images come from deploy/Dockerfile (build argument SERVICE). Settings read from the
# environment of `docker compose` itself (README, "Containers"):
#   BASE_IMAGE           the image to build on (default: the official slim Python image)
#   EXTRA_CA_CERTS_B64   a proxy's CA certificates (PEM, base64) for the build stage
#   PIP_INDEX_URL        a private package index for the build stage (where pip finds uv)
#   BUILD_NETWORK        the build containers' network (`host` to resolve names as the host does)
#   NOVA_PUBLISH_PORT, ANIMATOR_PUBLISH_PORT   host ports (default 8001, 8002)
#   NOVA_API_KEYS        the clients' API keys for NOVA (comma-separated); every write needs one
#   NOVA_WORKER_API_KEY  the key the batch worker presents to NOVA (NOVA accepts it too)
#   ANIMATOR_API_KEY     the key NOVA presents to the animator, the only one the animator takes
#                        The defaults of these three are placeholders: set your own.
#   NOVA_WORKERS, ANIMATOR_WORKERS   worker processes per container (default 2)
#   NOVA_BROKER_URL, NOVA_JOB_STORE_URL   the batch jobs' broker and store (default: SQLite files
#                        on the nova-data volume); with `--profile scale`, Redis and PostgreSQL
#                        run here too: NOVA_BROKER_URL=redis://redis:6379/0
#                        NOVA_JOB_STORE_URL=postgresql+psycopg://gesture:gesture@postgres/gesture
#   NOVA_RESULTS_URL, NOVA_S3_ENDPOINT_URL, NOVA_S3_ACCESS_KEY_ID, NOVA_S3_SECRET_ACCESS_KEY
#                        job results in an S3-compatible bucket you run elsewhere, e.g.
#                        NOVA_RESULTS_URL=s3://gesture-results/jobs
#                        NOVA_S3_ENDPOINT_URL=http://minio.internal:9000 (unset: result files on
#                        the nova-data volume); no bucket server runs here: none installs
#                        offline from the registries this project builds from
# The project name is the folder's; set COMPOSE_PROJECT_NAME (or -p) for another.

x-build-args: &build-args
  BASE_IMAGE: ${BASE_IMAGE:-python:3.11-slim-bookworm}
  EXTRA_CA_CERTS_B64: ${EXTRA_CA_CERTS_B64:-}
  PIP_INDEX_URL: ${PIP_INDEX_URL:-}

services:
  animator:
    build:
      context: .
      dockerfile: deploy/Dockerfile
      network: ${BUILD_NETWORK:-default}
      args:
        <<: *build-args
        SERVICE: animator
        SERVICE_PORT: "8002"
        APP_FACTORY: animator.api.app:create_app
    image: gesture/animator:dev
    command: ["python", "-m", "service_common.serve", "animator.api.app:create_app"]
    environment:
      ANIMATOR_HOST: 0.0.0.0
      ANIMATOR_PORT: "8002"
      ANIMATOR_LOG_LEVEL: INFO
      ANIMATOR_WORKERS: "${ANIMATOR_WORKERS:-2}"
      # Every write needs a key: NOVA's (and the clients' of the published port, if any).
      ANIMATOR_API_KEYS: "${ANIMATOR_API_KEY:-compose-animator-key-change-me}"
      # NOVA calls it as http://animator:8002; the health check and the host use 127.0.0.1.
      ANIMATOR_ALLOWED_HOSTS: animator,127.0.0.1,localhost
    ports:
      - "127.0.0.1:${ANIMATOR_PUBLISH_PORT:-8002}:8002"
    read_only: true
    tmpfs:
      - /tmp
    healthcheck:
      test:
        - CMD
        - python
        - -c
        - import urllib.request; urllib.request.urlopen('http://127.0.0.1:8002/readyz', timeout=2)
      interval: 5s
      timeout: 3s
      retries: 6
      start_period: 30s
    restart: unless-stopped

  nova:
    build:
      context: .
      dockerfile: deploy/Dockerfile
      network: ${BUILD_NETWORK:-default}
      args:
        <<: *build-args
        SERVICE: nova
        SERVICE_PORT: "8001"
        APP_FACTORY: nova.api.app:create_app
    image: gesture/nova:dev
    command: ["python", "-m", "service_common.serve", "nova.api.app:create_app"]
    environment:
      NOVA_HOST: 0.0.0.0
      NOVA_PORT: "8001"
      NOVA_LOG_LEVEL: INFO
      NOVA_DATA_DIR: /data
      NOVA_BROKER_URL: "${NOVA_BROKER_URL:-}"
      NOVA_JOB_STORE_URL: "${NOVA_JOB_STORE_URL:-}"
      NOVA_RESULTS_URL: "${NOVA_RESULTS_URL:-}"
      NOVA_S3_ENDPOINT_URL: "${NOVA_S3_ENDPOINT_URL:-}"
      NOVA_S3_ACCESS_KEY_ID: "${NOVA_S3_ACCESS_KEY_ID:-}"
      NOVA_S3_SECRET_ACCESS_KEY: "${NOVA_S3_SECRET_ACCESS_KEY:-}"
      ANIMATOR_URL: http://animator:8002
      NOVA_ANIMATOR_API_KEY: "${ANIMATOR_API_KEY:-compose-animator-key-change-me}"
      NOVA_WORKERS: "${NOVA_WORKERS:-2}"
      # Every write (building a profile, planning, animating, jobs) needs one of these keys;
      # the worker's is one of them, since it asks NOVA's public API for each item.
      NOVA_API_KEYS: "${NOVA_API_KEYS:-compose-client-key-change-me},${NOVA_WORKER_API_KEY:-compose-worker-key-change-me}"
      # The worker calls it as http://nova:8001; browsers and the health check use 127.0.0.1.
      NOVA_ALLOWED_HOSTS: nova,127.0.0.1,localhost
    ports:
      - "127.0.0.1:${NOVA_PUBLISH_PORT:-8001}:8001"
    volumes:
      - nova-data:/data
    read_only: true
    tmpfs:
      - /tmp
    depends_on:
      animator:
        condition: service_healthy
    healthcheck:
      test:
        - CMD
        - python
        - -c
        - import urllib.request; urllib.request.urlopen('http://127.0.0.1:8001/readyz', timeout=2)
      interval: 5s
      timeout: 3s
      retries: 6
      start_period: 30s
    restart: unless-stopped

  # The batch worker: NOVA's image, the Celery worker of nova.jobs. It shares NOVA's volume
  # (the embedded broker, job store and results are files there) and asks NOVA for each item.
  worker:
    image: gesture/nova:dev
    command: ["python", "-m", "nova.jobs.worker"]
    environment:
      NOVA_DATA_DIR: /data
      NOVA_URL: http://nova:8001
      NOVA_WORKER_API_KEY: "${NOVA_WORKER_API_KEY:-compose-worker-key-change-me}"
      NOVA_WORKER_HEALTH_PORT: "8003"
      NOVA_BROKER_URL: "${NOVA_BROKER_URL:-}"
      NOVA_JOB_STORE_URL: "${NOVA_JOB_STORE_URL:-}"
      NOVA_RESULTS_URL: "${NOVA_RESULTS_URL:-}"
      NOVA_S3_ENDPOINT_URL: "${NOVA_S3_ENDPOINT_URL:-}"
      NOVA_S3_ACCESS_KEY_ID: "${NOVA_S3_ACCESS_KEY_ID:-}"
      NOVA_S3_SECRET_ACCESS_KEY: "${NOVA_S3_SECRET_ACCESS_KEY:-}"
    volumes:
      - nova-data:/data
    read_only: true
    tmpfs:
      - /tmp
    depends_on:
      nova:
        condition: service_healthy
    healthcheck:
      test:
        - CMD
        - python
        - -c
        - import urllib.request; urllib.request.urlopen('http://127.0.0.1:8003/readyz', timeout=2)
      interval: 5s
      timeout: 3s
      retries: 6
      start_period: 20s
    restart: unless-stopped

  # The scale-out set (`docker compose --profile scale up`): Redis as broker, PostgreSQL as
  # job store; point NOVA_BROKER_URL and NOVA_JOB_STORE_URL at them (header).
  redis:
    image: redis:7-bookworm
    profiles: ["scale"]
    command: ["redis-server", "--appendonly", "yes"]
    volumes:
      - redis-data:/data
    restart: unless-stopped

  postgres:
    image: postgres:16-bookworm
    profiles: ["scale"]
    environment:
      POSTGRES_USER: gesture
      POSTGRES_PASSWORD: gesture
      POSTGRES_DB: gesture
    volumes:
      - postgres-data:/var/lib/postgresql/data
    restart: unless-stopped

volumes:
  nova-data:
  redis-data:
  postgres-data:
