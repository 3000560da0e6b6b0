"""Round trips through the real realizers (kinematic, MuJoCo): each format read by its consumer."""

from __future__ import annotations

import json
from collections.abc import AsyncIterator, Callable
from typing import Any

import httpx
import numpy as np
import pytest
from bvh import Bvh

from animator.api.app import create_app
from animator.api.examples import CLIP_EXAMPLES
from animator.settings import AnimatorSettings
from gesture_schemas import CLIP_MEDIA_TYPES, ClipFormat

pytestmark = pytest.mark.anyio


@pytest.fixture
async def planner_client() -> AsyncIterator[httpx.AsyncClient]:
    app = create_app(AnimatorSettings())
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(
        transport=transport, base_url="http://animator", timeout=300
    ) as client:
        yield client


@pytest.mark.parametrize("mode", ["kinematic", "dynamic"])
async def test_clip_in_every_exported_format(
    mode: str,
    planner_client: httpx.AsyncClient,
    clip_request: dict[str, Any],
    gltf_validator: Callable[[bytes], dict[str, Any]],
) -> None:
    clip_request = {**clip_request, "mode": mode}
    headers = {"content-type": "application/json"}
    glb = await planner_client.post("/v1/clips", content=json.dumps(clip_request), headers=headers)
    assert glb.status_code == 200, glb.text
    issues = gltf_validator(glb.content)["issues"]
    assert issues["numErrors"] == 0 and issues["numWarnings"] == 0
    bvh = await planner_client.post(
        "/v1/clips", content=json.dumps({**clip_request, "format": "bvh"}), headers=headers
    )
    assert bvh.status_code == 200, bvh.text
    assert Bvh(bvh.text).nframes > 30
    doc = (
        await planner_client.post(
            "/v1/clips", content=json.dumps({**clip_request, "format": "json"}), headers=headers
        )
    ).json()
    assert np.all(np.isfinite(np.array(doc["world_positions_m"])))
    assert doc["frame_count"] == len(doc["world_positions_m"])


@pytest.mark.parametrize("name", sorted(CLIP_EXAMPLES))
async def test_every_swagger_example_makes_a_clip(
    planner_client: httpx.AsyncClient, name: str
) -> None:
    body = CLIP_EXAMPLES[name]["value"]
    response = await planner_client.post("/v1/clips", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == CLIP_MEDIA_TYPES[ClipFormat(body["format"])]
    schema = (await planner_client.get("/openapi.json")).json()
    content = schema["paths"]["/v1/clips"]["post"]["requestBody"]["content"]["application/json"]
    assert set(content["examples"]) == set(CLIP_EXAMPLES)


async def test_the_papers_dynamic_timing_is_selectable(
    planner_client: httpx.AsyncClient, clip_request: dict[str, Any]
) -> None:
    base = {**clip_request, "mode": "dynamic", "format": "json", "fps": 20}
    lag = await planner_client.post("/v1/clips", json=base)
    paper = await planner_client.post("/v1/clips", json={**base, "dynamic_timing": "paper"})
    assert lag.status_code == paper.status_code == 200, (lag.text, paper.text)
    assert lag.json()["frame_count"] == paper.json()["frame_count"]
    assert lag.content != paper.content  # §6.6's shortening moves the poses
    default = await planner_client.post("/v1/clips", json={**base, "dynamic_timing": "lag"})
    assert default.content == lag.content
    bad = await planner_client.post("/v1/clips", json={**base, "dynamic_timing": "soon"})
    assert bad.status_code == 422
    assert bad.json()["errors"][0]["pointer"] == "/dynamic_timing"


async def test_the_working_tension_is_selectable(
    planner_client: httpx.AsyncClient, clip_request: dict[str, Any]
) -> None:
    """`tension`: absent means the character's default ('medium' for the shipped ones); a
    softer tension moves the arms differently; a bad value is named with what would do."""
    base = {**clip_request, "mode": "dynamic", "format": "json", "fps": 20}
    default = await planner_client.post("/v1/clips", json=base)
    medium = await planner_client.post("/v1/clips", json={**base, "tension": "medium"})
    low = await planner_client.post("/v1/clips", json={**base, "tension": "low"})
    factor = await planner_client.post("/v1/clips", json={**base, "tension": 0.5})
    assert default.status_code == medium.status_code == low.status_code == 200, low.text
    assert default.content == medium.content
    assert low.content != medium.content
    assert factor.content == low.content  # 'low' is the spec's factor 0.5
    kinematic = {**base, "mode": "kinematic"}
    assert (await planner_client.post("/v1/clips", json={**kinematic, "tension": "low"})).content \
        == (await planner_client.post("/v1/clips", json=kinematic)).content  # fmt: skip
    for bad_value in ("soft", 10.0):
        bad = await planner_client.post("/v1/clips", json={**base, "tension": bad_value})
        assert bad.status_code == 422, bad.text
        assert any(e["pointer"].startswith("/tension") for e in bad.json()["errors"])
