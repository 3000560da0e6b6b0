"""Liveness and readiness: `GET /healthz` and `GET /readyz`.

`/healthz` answers 200 whenever the process serves HTTP. `/readyz` asks the app's readiness check
what is not ready yet (data not loaded, say) and answers 200 when nothing is, else 503 with a
problem whose `not_ready` lists each missing piece. A service may also name dependencies that
are down but that only some of its routes need (NOVA's animator): they are listed as `degraded`
in a 200 answer, so the service keeps taking the requests it can serve alone.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Literal

from fastapi import APIRouter, FastAPI, Request
from pydantic import BaseModel, ConfigDict
from starlette.responses import Response

from service_common.problems import problem_response

ReadinessCheck = Callable[[FastAPI], Iterable[str]]
"""Given the app, what is not ready yet, one short phrase each ("speaker profiles not loaded");
nothing when ready. It runs on every `/readyz`, so it only looks (at `app.state`), never loads."""

RETRY_AFTER_S = 1


class HealthStatus(BaseModel):
    model_config = ConfigDict(frozen=True)

    status: Literal["ok", "degraded"] = "ok"
    degraded: tuple[str, ...] | None = None
    """Dependencies that are down, one phrase each; the routes that need them answer 503."""


def always_ready(app: FastAPI) -> Iterable[str]:
    return ()


def health_router(
    ready: ReadinessCheck = always_ready, degraded: ReadinessCheck | None = None
) -> APIRouter:
    router = APIRouter(tags=["operations"])

    @router.get(
        "/healthz",
        summary="Liveness: the process serves HTTP",
        response_model_exclude_none=True,
    )
    async def healthz() -> HealthStatus:
        return HealthStatus()

    @router.get(
        "/readyz",
        response_model=HealthStatus,
        response_model_exclude_none=True,
        summary="Readiness: data is loaded and requests can be served",
        responses={503: {"description": "Not ready; `not_ready` lists what is missing."}},
    )
    async def readyz(request: Request) -> HealthStatus | Response:
        not_ready = list(ready(request.app))
        if not_ready:
            return problem_response(
                503,
                f"Not ready yet: {'; '.join(not_ready)}.",
                instance=request.url.path,
                headers={"Retry-After": str(RETRY_AFTER_S)},
                not_ready=not_ready,
            )
        down = tuple(degraded(request.app)) if degraded is not None else ()
        return HealthStatus(status="degraded", degraded=down) if down else HealthStatus()

    return router
