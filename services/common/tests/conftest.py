"""A small app built by `build_app` with test-only routes that exercise every error path."""

from __future__ import annotations

import logging
from collections.abc import AsyncIterator, Callable, Iterable, Iterator
from typing import Annotated, Any

import httpx
import pytest
from fastapi import APIRouter, FastAPI, HTTPException, Query
from pydantic import BaseModel, ConfigDict, Field

from service_common import service_wide
from service_common.app_factory import build_app
from service_common.errors import ConflictError, NotFoundError, ServiceUnavailableError
from service_common.health import ReadinessCheck, always_ready
from service_common.service_wide import SharedCounts
from service_common.settings import ServiceSettings

SECRET = "do-not-leak-this-internal-detail"
TEST_LIMIT_BYTES = 1_000


class TimedWord(BaseModel):
    model_config = ConfigDict(extra="forbid")

    text: str
    start: float = Field(ge=0)
    end: float = Field(ge=0)


class Speech(BaseModel):
    model_config = ConfigDict(extra="forbid")

    words: list[TimedWord]


class ScriptRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    speaker: str
    speech: Speech


def probe_router() -> APIRouter:
    router = APIRouter(prefix="/test")
    log = logging.getLogger("tests.probe")

    @router.post("/scripts")
    async def scripts(body: ScriptRequest) -> dict[str, int]:
        return {"words": len(body.speech.words)}

    @router.get("/items/{item_id}")
    async def item(item_id: int, limit: Annotated[int, Query(ge=1)] = 10) -> dict[str, int]:
        return {"item_id": item_id, "limit": limit}

    @router.get("/boom")
    def boom() -> None:
        raise RuntimeError(SECRET)

    @router.get("/speakers/{speaker_id}")
    async def speaker(speaker_id: str) -> None:
        raise NotFoundError.unknown("speaker", speaker_id, ["mr", "jl"])

    @router.post("/conflict")
    async def conflict() -> None:
        raise ConflictError("Profile 'jl' is being rebuilt; try again when the build finishes.")

    @router.get("/busy")
    async def busy() -> None:
        raise ServiceUnavailableError("The simulator pool is full.", retry_after_s=2.5)

    @router.get("/teapot")
    async def teapot() -> None:
        raise HTTPException(status_code=418, detail="Short and stout.")

    @router.get("/shared")
    async def shared_get() -> dict[str, str]:
        return {"method": "GET"}

    @router.put("/shared")
    async def shared_put() -> dict[str, str]:
        return {"method": "PUT"}

    @router.get("/log")
    def log_line() -> dict[str, str]:
        log.info("planning for %s", "jl", extra={"speaker": "jl"})
        return {"ok": "yes"}

    return router


def make_app(
    *,
    max_body_bytes: int = TEST_LIMIT_BYTES,
    ready: ReadinessCheck = always_ready,
    routers: Iterable[APIRouter] = (),
) -> FastAPI:
    return build_app(
        title="probe",
        version="0.0.0",
        description="Test app.",
        settings=ServiceSettings(max_body_bytes=max_body_bytes),
        ready=ready,
        routers=[probe_router(), *routers],
    )


AppFactory = Callable[..., FastAPI]
ProblemCheck = Callable[[httpx.Response, int], dict[str, Any]]


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def app_factory() -> AppFactory:
    """`make_app`: the probe app with other limits, readiness checks or routers."""
    return make_app


@pytest.fixture
def problem() -> ProblemCheck:
    """`problem(response, status)`: assert an RFC 9457 problem with the request id; its body."""
    return assert_problem


@pytest.fixture
def app() -> FastAPI:
    return make_app()


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://svc") as c,
    ):
        yield c


def assert_problem(response: httpx.Response, status: int) -> dict[str, Any]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/problem+json"
    body: dict[str, Any] = response.json()
    assert body["status"] == status
    assert isinstance(body["title"], str) and body["title"]
    assert isinstance(body["detail"], str) and body["detail"]
    assert body["request_id"] == response.headers["x-request-id"]
    return body


@pytest.fixture
def two_workers() -> Iterator[SharedCounts]:
    """This process counts as worker 0 of a service of two (`service_common.service_wide`),
    the test playing the other worker by writing into slot 1."""
    counts = SharedCounts(workers=2)
    previous = service_wide._attached
    service_wide.attach(counts, 0)
    yield counts
    service_wide._attached = previous
