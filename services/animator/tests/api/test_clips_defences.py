"""POST /v1/clips against hostile clients: JSON nested a thousand deep, a video cap that counts
frames, a foreign Host."""

from __future__ import annotations

import json
from pathlib import Path

import httpx
import pytest

from animator.api.app import create_app
from animator.settings import AnimatorSettings

EXAMPLE = Path(__file__).parents[4] / "api-schemas" / "examples" / "gesture-script.appendix.json"

pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def client(host: str = "127.0.0.1") -> httpx.AsyncClient:
    app = create_app(AnimatorSettings())
    return httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url=f"http://{host}")


async def test_json_nested_a_thousand_deep_is_a_400_not_a_recursion_error() -> None:
    body = b'{"script": ' + b'{"a": ' * 1000 + b"1" + b"}" * 1000 + b"}"
    async with client() as http:
        response = await http.post(
            "/v1/clips", content=body, headers={"content-type": "application/json"}
        )
    assert response.status_code == 400
    assert "64 levels" in response.json()["detail"]


async def test_the_video_cap_counts_frames_not_seconds() -> None:
    script = json.loads(EXAMPLE.read_text())
    max_frames = AnimatorSettings().max_video_frames
    fps = int(max_frames / script["duration"]) + 1
    assert fps <= 120, "the example script is too short to pass the frame cap"
    assert script["duration"] < AnimatorSettings().max_video_s  # within the seconds cap
    async with client() as http:
        response = await http.post(
            "/v1/clips", json={"script": script, "format": "mp4", "fps": fps}
        )
    assert response.status_code == 422, response.text
    problem = response.json()
    assert "max_video_frames" in problem["detail"]
    assert {e["pointer"] for e in problem["errors"]} == {"/fps", "/script/duration"}


async def test_a_foreign_host_is_refused() -> None:
    async with client("rebound.example") as http:
        response = await http.get("/v1/characters")
    assert response.status_code == 421
