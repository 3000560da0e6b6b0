"""Prometheus metrics on a registry that belongs to one app (tests build many apps).

`GET /metrics` serves the app's registry in the text exposition format. When the service runs
as several worker processes (`service_common.serve`), each worker writes its values to files in
`PROMETHEUS_MULTIPROC_DIR` (prometheus_client's multiprocess mode, chosen by that variable
before the worker imports prometheus_client) and `/metrics` adds up every worker's files, so any
worker answers for the whole service: counters and histograms summed, gauges of requests in
progress summed over the living workers. Services add their own metrics with
`registry=metrics_registry(app)`:

    clips = Counter("animator_clips_total", "Clips rendered.", ["mode"],
                    registry=metrics_registry(app))
"""

from __future__ import annotations

import os
import time

from fastapi import APIRouter, FastAPI, Request
from prometheus_client import CONTENT_TYPE_LATEST, CollectorRegistry, Counter, Gauge, Histogram
from prometheus_client.exposition import generate_latest
from prometheus_client.multiprocess import MultiProcessCollector
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service_common.routes import route_template

LATENCY_BUCKETS_S = (
    0.005,
    0.01,
    0.025,
    0.05,
    0.1,
    0.25,
    0.5,
    1.0,
    2.5,
    5.0,
    10.0,
    30.0,
    60.0,
    120.0,
)
"""Upper bounds in seconds; clip rendering takes up to minutes, so the buckets reach 120 s."""


class HttpMetrics:
    """The request metrics of one app, on its own `CollectorRegistry`."""

    def __init__(self, registry: CollectorRegistry | None = None) -> None:
        self.registry = registry if registry is not None else CollectorRegistry()
        self.requests = Counter(
            "http_requests_total",
            "HTTP requests by method, route template and status.",
            ["method", "route", "status"],
            registry=self.registry,
        )
        self.latency = Histogram(
            "http_request_duration_seconds",
            "Time from request to the end of the response, by method and route template.",
            ["method", "route"],
            buckets=LATENCY_BUCKETS_S,
            registry=self.registry,
        )
        self.in_progress = Gauge(
            "http_requests_in_progress",
            "Requests being served now.",
            registry=self.registry,
            multiprocess_mode="livesum",
        )


def metrics_registry(app: FastAPI) -> CollectorRegistry:
    """The registry of an app built by `build_app`, to register service metrics on."""
    metrics: HttpMetrics = app.state.metrics
    return metrics.registry


class MetricsMiddleware:
    """Pure ASGI middleware counting and timing each HTTP request."""

    def __init__(self, app: ASGIApp, metrics: HttpMetrics) -> None:
        self.app = app
        self.metrics = metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        status = 500
        started_s = time.perf_counter()

        async def send_recording(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = int(message["status"])
            await send(message)

        self.metrics.in_progress.inc()
        try:
            await self.app(scope, receive, send_recording)
        finally:
            self.metrics.in_progress.dec()
            method, route = scope["method"], route_template(scope)
            self.metrics.requests.labels(method, route, str(status)).inc()
            self.metrics.latency.labels(method, route).observe(time.perf_counter() - started_s)


MULTIPROCESS_DIR_ENV = "PROMETHEUS_MULTIPROC_DIR"


def exposed_registry(app: FastAPI) -> CollectorRegistry:
    """What `/metrics` serves: every worker's values in multiprocess mode, else the app's."""
    directory = os.environ.get(MULTIPROCESS_DIR_ENV)
    if directory:
        registry = CollectorRegistry()
        MultiProcessCollector(registry, path=directory)  # type: ignore[no-untyped-call]
        return registry
    return metrics_registry(app)


def metrics_router() -> APIRouter:
    """`GET /metrics`: the app's registry in the Prometheus text format."""
    router = APIRouter(tags=["operations"])

    @router.get(
        "/metrics",
        summary="Prometheus metrics",
        response_class=Response,
        responses={200: {"content": {CONTENT_TYPE_LATEST: {}}, "description": "Metrics."}},
    )
    async def metrics(request: Request) -> Response:
        return Response(
            generate_latest(exposed_registry(request.app)), media_type=CONTENT_TYPE_LATEST
        )

    return router
