# syntax=docker/dockerfile:1
# One image recipe for every service: the build argument SERVICE picks which (nova, animator).
# Build with the repository root as the context, e.g.
#   docker build -f deploy/Dockerfile --build-arg SERVICE=nova -t gesture/nova:dev .
# or let `docker compose build` pass the arguments (docker-compose.yml). Images are named in one
# place: deploy/images.env.
#
# BASE_IMAGE is any Debian-based image with python3 (3.11) and the venv module; the default is the
# official slim Python image. Where no registry is reachable, make one locally with debootstrap
# (README, "Containers"). Behind a proxy or a private index, pass its settings as build
# arguments, never in this file: EXTRA_CA_CERTS_B64 (PEM certificates, base64), PIP_INDEX_URL
# (where pip finds uv), HTTP_PROXY / HTTPS_PROXY (Docker's predefined arguments). They are used
# in the build stage only; the runtime image holds none of them.
ARG BASE_IMAGE=python:3.11-slim-bookworm

# The layers before `ARG SERVICE` are the same for every service, so a second image reuses them
# from the builder's cache (the uv download of every locked package happens once).
FROM ${BASE_IMAGE} AS build
ARG UV_VERSION=0.13.15
ARG EXTRA_CA_CERTS_B64=""
ARG PIP_INDEX_URL=""
# The proxy's CA, when one is passed, joins the system bundle for pip and uv of this stage only.
RUN if [ -n "${EXTRA_CA_CERTS_B64}" ]; then \
      echo "${EXTRA_CA_CERTS_B64}" | base64 -d >> /etc/ssl/certs/ca-certificates.crt; \
    fi
ENV SSL_CERT_FILE=/etc/ssl/certs/ca-certificates.crt \
    PIP_CERT=/etc/ssl/certs/ca-certificates.crt \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    UV_COMPILE_BYTECODE=1 \
    UV_LINK_MODE=copy \
    UV_PYTHON_DOWNLOADS=never \
    UV_PROJECT_ENVIRONMENT=/app/.venv
# uv in a venv of its own: works on images whose system Python refuses pip (PEP 668).
RUN python3 -m venv /opt/uv \
    && if [ -z "${PIP_INDEX_URL}" ]; then unset PIP_INDEX_URL; fi \
    && /opt/uv/bin/pip install --no-cache-dir "uv==${UV_VERSION}"
WORKDIR /src
# Third-party dependencies first: this layer is rebuilt only when the lock changes.
COPY pyproject.toml uv.lock ./
COPY api-schemas/pyproject.toml api-schemas/
COPY services/common/pyproject.toml services/common/
COPY services/nova/pyproject.toml services/nova/
COPY services/animator/pyproject.toml services/animator/
COPY tools/pyproject.toml tools/
RUN UV_PYTHON="$(command -v python3)" /opt/uv/bin/uv sync --frozen --no-dev --all-packages \
      --no-install-workspace
# From here on per service: an exact sync keeps only what this service needs (no download).
ARG SERVICE
RUN test -n "${SERVICE}" || { echo "build argument SERVICE is required (nova or animator)" >&2; exit 1; }
RUN UV_PYTHON="$(command -v python3)" /opt/uv/bin/uv sync --frozen --no-dev \
      --package "${SERVICE}" --no-install-workspace
# Then the workspace packages the service uses, installed (not linked) so /app/.venv stands alone.
COPY api-schemas api-schemas
COPY services/common services/common
COPY services/${SERVICE} services/${SERVICE}
RUN UV_PYTHON="$(command -v python3)" /opt/uv/bin/uv sync --frozen --no-dev \
      --package "${SERVICE}" --no-editable

# The npm packages the services serve themselves (Swagger UI and ReDoc at /docs, /redoc; three.js
# and three-vrm for NOVA's viewer at /): the lock's production dependencies, from the npm
# registry, in a stage of their own.
FROM ${BASE_IMAGE} AS docs-assets
ARG EXTRA_CA_CERTS_B64=""
RUN apt-get update -qq \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
       nodejs npm ca-certificates >/dev/null \
    && rm -rf /var/lib/apt/lists/*
RUN if [ -n "${EXTRA_CA_CERTS_B64}" ]; then \
      echo "${EXTRA_CA_CERTS_B64}" | base64 -d >> /etc/ssl/certs/ca-certificates.crt; \
    fi
ENV NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
WORKDIR /assets
COPY package.json package-lock.json ./
RUN npm ci --omit=dev --ignore-scripts --no-audit --no-fund

FROM ${BASE_IMAGE} AS runtime
RUN groupadd --system --gid 10001 gesture \
    && useradd --system --uid 10001 --gid gesture --home-dir /app --shell /usr/sbin/nologin \
       --key SYS_UID_MAX=10001 gesture \
    && install -d -o gesture -g gesture /data
COPY deploy/bootstrap-system.sh /usr/local/sbin/bootstrap-system
ARG SERVICE
ARG SERVICE_PORT
ARG APP_FACTORY
RUN test -n "${SERVICE_PORT}" && test -n "${APP_FACTORY}" \
    || { echo "build arguments SERVICE_PORT and APP_FACTORY are required" >&2; exit 1; }
RUN bootstrap-system "${SERVICE}" && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin
COPY --from=build /app/.venv /app/.venv
COPY --from=docs-assets /assets/node_modules/swagger-ui-dist /app/node_modules/swagger-ui-dist
COPY --from=docs-assets /assets/node_modules/redoc/bundles/redoc.standalone.js \
     /app/node_modules/redoc/bundles/redoc.standalone.js
# The viewer's three.js (its module build and the addons) and three-vrm's ES module builds.
COPY --from=docs-assets /assets/node_modules/three/build /app/node_modules/three/build
COPY --from=docs-assets /assets/node_modules/three/examples/jsm /app/node_modules/three/examples/jsm
COPY --from=docs-assets /assets/node_modules/@pixiv/three-vrm/lib \
     /app/node_modules/@pixiv/three-vrm/lib
COPY --from=docs-assets /assets/node_modules/@pixiv/three-vrm-animation/lib \
     /app/node_modules/@pixiv/three-vrm-animation/lib
# Both services' host and port are set; each reads only its own prefix.
ENV PATH="/app/.venv/bin:${PATH}" \
    PYTHONUNBUFFERED=1 \
    PYTHONDONTWRITEBYTECODE=1 \
    SERVICE=${SERVICE} \
    SERVICE_PORT=${SERVICE_PORT} \
    APP_FACTORY=${APP_FACTORY} \
    NOVA_HOST=0.0.0.0 \
    NOVA_PORT=8001 \
    NOVA_DATA_DIR=/data \
    NOVA_DOCS_ASSETS_DIR=/app/node_modules \
    NOVA_VIEWER_ASSETS_DIR=/app/node_modules/three \
    ANIMATOR_DOCS_ASSETS_DIR=/app/node_modules \
    ANIMATOR_HOST=0.0.0.0 \
    ANIMATOR_PORT=8002
WORKDIR /app
USER gesture
EXPOSE ${SERVICE_PORT}
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s --retries=3 \
    CMD ["sh", "-c", "exec python -c \"import urllib.request; urllib.request.urlopen('http://127.0.0.1:${SERVICE_PORT}/readyz', timeout=2)\""]
CMD ["sh", "-c", "exec python -m service_common.serve \"${APP_FACTORY}\""]
