"""NOVA's app factory: `uvicorn --factory nova.api.app:create_app`.

To add a resource, write its router in `nova/api/<resource>.py` and append it to `ROUTERS`.
Data loaded at start-up goes on `app.state` in `lifespan`; `not_ready` tells `/readyz` what is
still missing, so add a check there for everything `lifespan` loads.
"""

from __future__ import annotations

from collections.abc import AsyncIterator, Iterable
from contextlib import asynccontextmanager
from importlib.metadata import version

from fastapi import APIRouter, FastAPI

from nova.animator_client import open_animator_client
from nova.api import (
    routes_animate,
    routes_lexicon,
    routes_phonemes,
    routes_recreations,
    routes_scripts,
    routes_speakers,
    routes_speech,
    routes_viewer,
)
from nova.api.problem_map import NOVA_PROBLEMS
from nova.settings import NovaSettings
from service_common.app_factory import build_app

ROUTERS: tuple[APIRouter, ...] = (
    routes_speakers.router,
    routes_lexicon.router,
    routes_scripts.router,
    routes_speech.router,
    routes_phonemes.router,
    routes_recreations.router,
    routes_animate.router,
    routes_viewer.router,
)
"""Every router NOVA serves, in the order they appear in /docs."""

DESCRIPTION = (
    "NOVA plans gestures in a speaker's style from tagged speech (Neff, Kipp, Albrecht & Seidel, "
    "ACM TOG 27(1), 2008, §4–§5). Every error is an RFC 9457 `application/problem+json`. "
    "The [viewer](/) animates a line in the browser."
)


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Load NOVA's data onto `app.state` before the first request (nothing yet)."""
    async with open_animator_client(app.state.settings.animator_url) as animator_client:
        app.state.animator_client = animator_client
        yield


def not_ready(app: FastAPI) -> Iterable[str]:
    """What `/readyz` reports as missing, one phrase each; nothing when ready."""
    return ()


def create_app(settings: NovaSettings | None = None) -> FastAPI:
    """Build NOVA; `settings` default to the environment, read now (not at import)."""
    return build_app(
        title="NOVA gesture planner",
        version=version("nova"),
        description=DESCRIPTION,
        settings=settings if settings is not None else NovaSettings(),
        ready=not_ready,
        routers=ROUTERS,
        lifespan=lifespan,
        problem_map=NOVA_PROBLEMS,
    )
