"""`Server-Timing`: every response says where the request's time went inside the app; a work
lane adds its wait and its run, an upstream's entries are passed on under a prefix."""

from __future__ import annotations

import time

import httpx
import pytest
from fastapi import APIRouter, FastAPI, Request

from service_common.app_factory import build_app
from service_common.server_timing import parse, record, record_upstream, timed
from service_common.settings import ServiceSettings
from service_common.work_lanes import LaneSpec, work_lane

pytestmark = pytest.mark.anyio

WORK_S = 0.05


def timed_app() -> FastAPI:
    router = APIRouter()

    @router.post("/work")
    async def work(request: Request) -> dict[str, str]:
        def busy() -> str:
            with timed("inner"):
                time.sleep(WORK_S)
            return "done"

        with timed("outer"):
            result = await work_lane(request, "cpu").run(request, busy)
        record_upstream("up", "parse;dur=1.5, broken, kinematic;dur=20")
        return {"result": result}

    return build_app(
        title="timed",
        version="0",
        description="Test app.",
        settings=ServiceSettings(allowed_hosts=("test",)),
        routers=[router],
        lanes=[LaneSpec("cpu", threads=1, max_queued=1)],
    )


async def test_phases_of_a_request_and_its_lane_are_in_the_header_in_milliseconds() -> None:
    app = timed_app()
    async with httpx.AsyncClient(
        transport=httpx.ASGITransport(app=app), base_url="http://test"
    ) as c:
        response = await c.post("/work")
    assert response.status_code == 200
    header = response.headers["server-timing"]
    names = [part.split(";")[0].strip() for part in header.split(",")]
    assert names == ["cpu-wait", "inner", "cpu", "outer", "up-parse", "up-kinematic", "app"]
    found = parse(header)
    assert WORK_S * 1000 <= found["inner"] <= found["cpu"] <= found["outer"] <= found["app"]
    assert found["up-parse"] == 1.5 and found["up-kinematic"] == 20.0


async def test_every_response_has_the_apps_own_time_even_an_error() -> None:
    app = timed_app()
    async with httpx.AsyncClient(
        transport=httpx.ASGITransport(app=app), base_url="http://test"
    ) as c:
        missing = await c.get("/nowhere")
    assert missing.status_code == 404
    assert list(parse(missing.headers["server-timing"])) == ["app"]


def test_recording_outside_a_request_is_a_no_op() -> None:
    record("loose", 1.0)  # no request: nothing to record into, nothing raised
    with timed("loose"):
        pass
    assert parse(None) == {} and parse("a;dur=x, b;dur=2") == {"b": 2.0}
