"""Fixtures of the `/v1/animate` tests: NOVA with a fake animator behind its client.

The fake animator is a real `build_app` service (problem+json errors and request ids like the
animator's) whose `POST /v1/clips` records each request and answers what the test asks for. It
is mounted with `httpx.ASGITransport` under a `FlakyTransport` that can refuse connections or
time out a given number of times before the request gets through, and counts every attempt.
"""

from __future__ import annotations

import json
from collections.abc import AsyncIterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import APIRouter, FastAPI, Request
from starlette.responses import Response

from gesture_schemas.problem import FieldError
from gesture_schemas.speech import TaggedSpeech
from gesture_tools.synthetic.profile import synthetic_profile
from gesture_tools.synthetic.speech import bench_speech
from nova.animator_client import AnimatorClient, AnimatorClientSettings
from nova.api.app import create_app
from nova.profile.store import ProfileStore
from nova.settings import NovaSettings
from service_common.app_factory import build_app
from service_common.errors import ServiceError, UnprocessableError
from service_common.request_id import REQUEST_ID_HEADER
from service_common.settings import ServiceSettings

ANIMATOR_URL = "http://animator.test"
CLIP_BYTES = b"glTF\x02\x00\x00\x00 a fake clip"
CLIP_MEDIA_TYPE = "model/gltf-binary"
CLIP_DISPOSITION = 'attachment; filename="synthetic-kinematic.glb"'
SPEAKER = "synthetic"


@dataclass
class FakeAnimator:
    """What the fake `POST /v1/clips` saw and what it answers next (`answer`)."""

    clip_bytes: bytes = CLIP_BYTES
    clip_media_type: str = CLIP_MEDIA_TYPE
    clip_disposition: str = CLIP_DISPOSITION
    answer: str = "clip"
    """'clip', 'unprocessable' (422 naming /character) or 'failure' (500)."""
    requests: list[dict[str, Any]] = field(default_factory=list)
    request_ids: list[str | None] = field(default_factory=list)
    unprocessable_detail: str = "Unknown character 'robot'; valid values: 'default', 'jl', 'mr'."
    failure_detail: str = "The simulation diverged at t = 3.2 s (mjWARN_BADQACC)."

    def app(self) -> FastAPI:
        router = APIRouter(prefix="/v1")

        @router.post("/clips")
        async def clips(request: Request) -> Response:
            self.requests.append(json.loads(await request.body()))
            self.request_ids.append(request.headers.get(REQUEST_ID_HEADER))
            if self.answer == "unprocessable":
                raise UnprocessableError(
                    self.unprocessable_detail,
                    errors=[FieldError(pointer="/character", detail="valid: default, jl, mr")],
                    valid=["default", "jl", "mr"],
                )
            if self.answer == "failure":
                raise ServiceError(self.failure_detail, title="Simulation failed")
            return Response(
                content=self.clip_bytes,
                media_type=self.clip_media_type,
                headers={"Content-Disposition": self.clip_disposition},
            )

        return build_app(
            title="fake animator",
            version="0",
            description="Stands in for the animator in NOVA's tests.",
            settings=ServiceSettings(),
            routers=[router],
            configure_logs=False,
        )


@dataclass
class FlakyTransport(httpx.AsyncBaseTransport):
    """Raises `failure` on the first `failures` attempts, then passes on to `inner`."""

    inner: httpx.AsyncBaseTransport
    failures: int = 0
    failure: type[httpx.TransportError] = httpx.ConnectError
    attempts: int = 0

    async def handle_async_request(self, request: httpx.Request) -> httpx.Response:
        self.attempts += 1
        if self.attempts <= self.failures:
            raise self.failure(f"simulated {self.failure.__name__}", request=request)
        return await self.inner.handle_async_request(request)


FAST_RETRIES = AnimatorClientSettings(connect_attempts=3, retry_backoff_s=0.0, retry_after_s=7)


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def fake_animator() -> FakeAnimator:
    return FakeAnimator()


@pytest.fixture
def transport(fake_animator: FakeAnimator) -> FlakyTransport:
    return FlakyTransport(httpx.ASGITransport(app=fake_animator.app()))


@pytest.fixture
def nova_app(tmp_path: Path) -> FastAPI:
    return create_app(NovaSettings(data_dir=tmp_path, animator_url=ANIMATOR_URL))


@pytest.fixture
async def nova(
    nova_app: FastAPI, tmp_path: Path, transport: FlakyTransport
) -> AsyncIterator[httpx.AsyncClient]:
    """A client of NOVA whose animator client talks to the fake animator through `transport`.

    The speaker is `synthetic` (`gesture_tools.synthetic.profile.synthetic_profile`), so the
    tests do not depend on which profiles are shipped.
    """
    async with nova_app.router.lifespan_context(nova_app):
        nova_app.state.profile_store = ProfileStore(
            tmp_path / "profiles", {SPEAKER: synthetic_profile()}
        )
        async with (
            AnimatorClient(ANIMATOR_URL, FAST_RETRIES, transport=transport) as animator,
            httpx.AsyncClient(
                transport=httpx.ASGITransport(app=nova_app), base_url="http://nova", timeout=60
            ) as client,
        ):
            nova_app.state.animator_client = animator
            yield client


@pytest.fixture(scope="session")
def speech() -> TaggedSpeech:
    return bench_speech()


@pytest.fixture
def animate_body(speech: TaggedSpeech) -> dict[str, Any]:
    return {
        "speaker": SPEAKER,
        "speech": speech.model_dump(mode="json"),
        "seed": 11,
        "animation": {"mode": "kinematic", "format": "glb", "fps": 25, "character": "default"},
    }
