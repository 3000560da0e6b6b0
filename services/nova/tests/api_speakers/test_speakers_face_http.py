"""POST /v1/speakers with a face track: the profile's face style is learned and says so; a bad
face annotation is a 422 problem naming the tier and the annotation; without a face track the
demo values are used and the provenance says so."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import AsyncExitStack
from pathlib import Path

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from gesture_schemas.profile import GestureProfile
from nova.api.app import create_app
from nova.face.rules import face_rules
from nova.settings import NovaSettings

TINY = (Path(__file__).parents[1] / "corpus" / "fixtures" / "tiny.anvil").read_text("utf-8")
FACE = """    <track name="Face.brows" type="primary">
      <el index="0" start="0.80" end="1.60"><attribute name="amplitude">0.5</attribute></el>
      <el index="1" start="2.00" end="2.90"><attribute name="amplitude">{amplitude}</attribute></el>
    </track>
    <track name="Face.blinks" type="primary">
      <el index="0" start="0.40" end="0.60" />
    </track>
"""

pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def app(tmp_path: Path) -> FastAPI:
    return create_app(NovaSettings(data_dir=tmp_path, profile_dir=tmp_path / "profiles"))


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    async with AsyncExitStack() as stack:
        await stack.enter_async_context(app.router.lifespan_context(app))
        yield await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )


def _anvil(amplitude: str | None) -> bytes:
    tracks = "" if amplitude is None else FACE.format(amplitude=amplitude)
    return TINY.replace("  </body>", tracks + "  </body>").encode("utf-8")


async def _upload(client: httpx.AsyncClient, data: bytes, speaker: str) -> httpx.Response:
    return await client.post(
        "/v1/speakers", files={"corpus": ("face.anvil", data)}, data={"speaker": speaker}
    )


async def _face(client: httpx.AsyncClient, speaker: str) -> dict[str, object]:
    profile = (await client.get(f"/v1/speakers/{speaker}/profile")).json()
    face = GestureProfile.model_validate(profile).face
    assert face is not None
    return face.model_dump(mode="json")


async def test_a_face_track_is_learned_and_its_provenance_says_so(
    client: httpx.AsyncClient,
) -> None:
    response = await _upload(client, _anvil("0.9"), "brows")
    assert response.status_code == 201, response.text
    face = await _face(client, "brows")
    minutes = 7.3 / 60.0  # the last element (a retraction) ends at 7.30 s
    assert face["eyebrow_raise_rate_per_min"] == round(2 / minutes, 6)
    assert face["eyebrow_amplitude_mean"] == pytest.approx(0.7)
    assert face["blink_rate_per_min"] == round(1 / minutes, 6)
    assert face["provenance"]["source"] == "corpus-face-track"  # type: ignore[index]
    assert face["provenance"]["raise_count"] == 2  # type: ignore[index]


async def test_without_a_face_track_the_demo_values_are_used(client: httpx.AsyncClient) -> None:
    assert (await _upload(client, _anvil(None), "plain")).status_code == 201
    face = await _face(client, "plain")
    assert face == face_rules().neutral_style.model_dump(mode="json")
    assert face["provenance"]["source"] == "demo-constant"  # type: ignore[index]


async def test_a_bad_face_annotation_is_a_422_naming_tier_and_annotation(
    client: httpx.AsyncClient, tmp_path: Path
) -> None:
    response = await _upload(client, _anvil("loud"), "bad-brows")
    assert response.status_code == 422
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    problem = response.json()
    assert "track 'Face.brows', element 1" in problem["detail"]
    assert "a number from 0 to 1" in problem["detail"]  # what would have been right
    assert (problem["track"], problem["element"], problem["value"]) == ("Face.brows", "1", "loud")
    assert (await client.get("/v1/speakers/bad-brows")).status_code == 404
