"""The animator's app factory: `uvicorn --factory animator.api.app:create_app`.

To add a resource, write its router in `animator/api/<resource>.py` and append it to `ROUTERS`.
Data loaded at start-up (characters, the animation lexicon) goes on `app.state` in `lifespan`;
`not_ready` tells `/readyz` what is still missing, so add a check there for everything loaded.
"""

from __future__ import annotations

from collections.abc import AsyncIterator, Iterable
from contextlib import asynccontextmanager
from importlib.metadata import version

from fastapi import APIRouter, FastAPI

from animator.api import (
    routes_characters,
    routes_clips,
    routes_face,
    routes_lexicon,
    routes_mjcf,
)
from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.settings import AnimatorSettings
from service_common.app_factory import build_app

ROUTERS: tuple[APIRouter, ...] = (
    routes_characters.router,
    routes_mjcf.router,
    routes_lexicon.router,
    routes_face.router,
    routes_clips.router,
)
"""Every router the animator serves, in the order they appear in /docs."""

DESCRIPTION = (
    "The animator turns a GestureScript into motion of an 89-DOF character, kinematically or "
    "simulated in MuJoCo, and exports glTF, BVH or JSON (Neff, Kipp, Albrecht & Seidel, "
    "ACM TOG 27(1), 2008, §6). Every error is an RFC 9457 `application/problem+json`."
)


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Load the animator's data onto `app.state` before the first request (nothing yet)."""
    yield


def not_ready(app: FastAPI) -> Iterable[str]:
    """What `/readyz` reports as missing, one phrase each; nothing when ready."""
    return ()


def create_app(settings: AnimatorSettings | None = None) -> FastAPI:
    """Build the animator; `settings` default to the environment, read now (not at import)."""
    return build_app(
        title="Animator",
        version=version("animator"),
        description=DESCRIPTION,
        settings=settings if settings is not None else AnimatorSettings(),
        ready=not_ready,
        routers=ROUTERS,
        lifespan=lifespan,
        problem_map=ANIMATOR_PROBLEMS,
    )
