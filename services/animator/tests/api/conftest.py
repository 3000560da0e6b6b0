"""Fixtures of the animator's HTTP tests: an app whose kinematic realizer records its calls and
returns a synthetic motion with a marker per stroke end, so that these tests see the HTTP layer
alone (`test_clips_with_the_planner.py` runs the real realizers), and a client."""

from __future__ import annotations

import json
import threading
from collections.abc import AsyncIterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from animator.api.app import create_app
from animator.api.routes_clips import Realizers, get_realizers
from animator.character.character import Character
from animator.motion.sampled import Marker, SampledMotion
from animator.settings import AnimatorSettings
from gesture_schemas import GestureScript, RealizationMode
from gesture_tools.synthetic.motion import demo_motion

EXAMPLE = Path(__file__).parents[4] / "api-schemas" / "examples" / "clip-request.appendix.json"


@dataclass
class RecordingRealizer:
    """Stands in for realize_kinematic: records its calls and the thread it ran on."""

    calls: list[dict[str, Any]] = field(default_factory=list)

    def __call__(
        self, script: GestureScript, character: Character, *, fps: int, seed: int
    ) -> SampledMotion:
        self.calls.append(
            {
                "speaker": script.speaker,
                "character": character.id,
                "fps": fps,
                "seed": seed,
                "thread": threading.current_thread(),
            }
        )
        end_s = max([script.duration] + [u.retraction.start for u in script.units])
        motion = demo_motion(min(end_s, 2.0), fps, seed=seed % 1000, skeleton=character.skeleton)
        markers = tuple(
            Marker(min(g.stroke.end, motion.duration_s), g.lexeme)
            for g in script.gestures()
            if g.stroke is not None
        )
        return replace(motion, markers=markers)


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def realizer() -> RecordingRealizer:
    return RecordingRealizer()


@pytest.fixture
def settings() -> AnimatorSettings:
    return AnimatorSettings(max_clip_s=60.0)


@pytest.fixture
def app(realizer: RecordingRealizer, settings: AnimatorSettings) -> FastAPI:
    app = create_app(settings)
    app.dependency_overrides[get_realizers] = lambda: Realizers(
        {RealizationMode.KINEMATIC: realizer}
    )
    return app


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://animator", timeout=120) as c,
    ):
        yield c


@pytest.fixture
def clip_request() -> dict[str, Any]:
    """The appendix example ClipRequest (jl, kinematic, glb, 30 fps, seed 7)."""
    document: dict[str, Any] = json.loads(EXAMPLE.read_text("utf-8"))
    return document
