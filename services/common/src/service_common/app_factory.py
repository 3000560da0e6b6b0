"""`build_app`: a FastAPI app with the shared plumbing that both services use.

Middleware, outermost first: request id, access log, metrics, the Host allow-list, CORS (only
when `cors_origins` lists origins), API keys (and the cross-origin write check), the in-flight
limit, body limits (size, JSON nesting, pace), unhandled errors. CPU-bound work runs in the
app's work lanes (`app.state.work_lanes`, `service_common.work_lanes`).

Routes: `/healthz`, `/readyz`, `/metrics`, Swagger UI at `/docs` and ReDoc at `/redoc`
(self-hosted, `service_common.docs`), OpenAPI at `/openapi.json`, then the service's routers.
Every error is `application/problem+json`, and the OpenAPI document says so
(`service_common.openapi`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from contextlib import AbstractAsyncContextManager
from typing import Any

from fastapi import APIRouter, FastAPI
from starlette.middleware import Middleware
from starlette.middleware.cors import CORSMiddleware

from service_common.access_log import AccessLogMiddleware
from service_common.admission import InFlightLimitMiddleware, RouteGates
from service_common.api_keys import ApiKeyMiddleware
from service_common.body_limit import BodyLimitMiddleware
from service_common.docs import docs_router
from service_common.docs_assets import DocsAssets
from service_common.health import ReadinessCheck, always_ready, health_router
from service_common.host_allow_list import HostAllowListMiddleware
from service_common.logging import configure_logging
from service_common.metrics import HttpMetrics, MetricsMiddleware, metrics_router
from service_common.openapi import document_problems
from service_common.problems import ProblemMap, UnhandledErrorMiddleware, install_problem_handlers
from service_common.request_id import RequestIdMiddleware
from service_common.server_timing import ServerTimingMiddleware
from service_common.settings import ServiceSettings
from service_common.work_lanes import LaneSpec, WorkLanes

Lifespan = Callable[[FastAPI], AbstractAsyncContextManager[None]]

OPERATIONS_TAG: dict[str, str] = {
    "name": "operations",
    "description": "Liveness (`/healthz`), readiness (`/readyz`) and Prometheus metrics "
    "(`/metrics`), the same on both services, for probes and monitoring. Every error of every "
    "route is an RFC 9457 `application/problem+json` body with a `detail` and the `request_id`. "
    'README: section *HTTP surface* ("Both services also have").',
}
"""The tag of the shared operational routes (`service_common.health`, `.metrics`)."""


class ServiceApp(FastAPI):
    """FastAPI whose OpenAPI document describes the problem+json error bodies."""

    _documented: dict[str, Any] | None = None

    def openapi(self) -> dict[str, Any]:
        schema = super().openapi()
        # FastAPI regenerates the schema when routes change; rewrite each new one once.
        if schema is not self._documented:
            self._documented = document_problems(schema)
        return schema


def build_app(
    *,
    title: str,
    version: str,
    description: str,
    settings: ServiceSettings,
    ready: ReadinessCheck = always_ready,
    routers: Sequence[APIRouter] = (),
    lifespan: Lifespan | None = None,
    problem_map: ProblemMap | None = None,
    configure_logs: bool = True,
    lanes: Sequence[LaneSpec] = (),
    extra_health: ReadinessCheck | None = None,
    route_gates: RouteGates | None = None,
    body_limits_by_path: Mapping[str, int] | None = None,
    tags: Sequence[Mapping[str, str]] = (),
) -> FastAPI:
    """Build a service app. Settings are stored at `app.state.settings`, metrics at
    `app.state.metrics` (see `metrics_registry`), the work lanes `lanes` at
    `app.state.work_lanes`; `route_gates` bound whole requests of some routes (before
    their body is read, see `service_common.admission`); `ready(app)` backs `/readyz`, and
    `extra_health(app)` names dependencies that are down without making the service unready
    (`degraded`).

    `problem_map` says which problem each of the core's `DomainError` classes becomes.
    `body_limits_by_path` raises (or lowers) the body limit of single routes, e.g. an upload.
    `tags` name and describe the service's OpenAPI tags, in the order /docs shows them (the
    `operations` tag of the shared routes comes last).

    `configure_logs` installs the JSON log handler at `settings.log_level` (the default; an
    embedding program that configures logging itself passes False).
    """
    if configure_logs:
        configure_logging(settings.log_level)
    metrics = HttpMetrics()
    cors = (
        [
            Middleware(
                CORSMiddleware,
                allow_origins=list(settings.cors_origins),
                allow_methods=["GET", "POST", "PUT", "DELETE"],
                allow_headers=["Authorization", "X-API-Key", "Content-Type", "If-Match",
                               "If-None-Match", "X-Request-ID"],
                expose_headers=["ETag", "Location", "Retry-After", "X-Request-ID"],
            )
        ]
        if settings.cors_origins
        else []
    )  # fmt: skip
    app = ServiceApp(
        title=title,
        version=version,
        description=description,
        lifespan=lifespan,
        # Served by `docs_router` from local files, not FastAPI's pages that load a CDN.
        docs_url=None,
        redoc_url=None,
        openapi_url="/openapi.json",
        openapi_tags=[dict(tag) for tag in tags] + [OPERATIONS_TAG],
        middleware=[
            Middleware(ServerTimingMiddleware),
            Middleware(RequestIdMiddleware),
            Middleware(AccessLogMiddleware),
            Middleware(MetricsMiddleware, metrics=metrics),
            Middleware(HostAllowListMiddleware, allowed_hosts=settings.allowed_hosts),
            *cors,
            Middleware(
                ApiKeyMiddleware,
                keys=settings.all_api_keys(),
                keys_for_reads=settings.keys_for_reads,
                allowed_origins=settings.cors_origins,
            ),
            Middleware(
                InFlightLimitMiddleware,
                max_in_flight=settings.max_in_flight,
                route_gates=route_gates,
            ),
            Middleware(
                BodyLimitMiddleware,
                max_body_bytes=settings.max_body_bytes,
                max_json_depth=settings.max_json_depth,
                body_timeout_s=settings.body_timeout_s,
                path_limits=body_limits_by_path,
            ),
            Middleware(UnhandledErrorMiddleware),
        ],
    )
    app.state.settings = settings
    app.state.metrics = metrics
    app.state.work_lanes = WorkLanes(tuple(lanes), metrics.registry)
    install_problem_handlers(app, problem_map)
    app.include_router(health_router(ready, extra_health))
    app.include_router(metrics_router())
    app.include_router(
        docs_router(
            title=title,
            openapi_url="/openapi.json",
            assets=DocsAssets(settings.docs_assets_dir),
            env_var=f"{settings.model_config.get('env_prefix', '')}DOCS_ASSETS_DIR".upper(),
        )
    )
    for router in routers:
        app.include_router(router)
    return app
