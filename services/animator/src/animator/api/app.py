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
    routes_avatars,
    routes_characters,
    routes_clips,
    routes_face,
    routes_lexicon,
    routes_mjcf,
)
from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.character.avatar_store import AvatarStore
from animator.character.vrm_document import AvatarLimits
from animator.settings import AnimatorSettings
from service_common.app_factory import build_app

ROUTERS: tuple[APIRouter, ...] = (
    routes_characters.router,
    routes_avatars.router,
    routes_mjcf.router,
    routes_lexicon.router,
    routes_face.router,
    routes_clips.router,
)
"""Every router the animator serves, in the order they appear in /docs."""

DESCRIPTION = (
    "The animator turns a GestureScript into motion of an 89-DOF character, kinematically or "
    "simulated in MuJoCo, and exports glTF, BVH or JSON (Neff, Kipp, Albrecht & Seidel, "
    "ACM TOG 27(1), 2008, §6). Every error is an RFC 9457 `application/problem+json`. "
    "Every operation below has a ready example: *Try it out*, then *Execute*. The same document "
    "as ReDoc: [/redoc](/redoc); as JSON: [/openapi.json](/openapi.json)."
)

TAGS: tuple[dict[str, str], ...] = (
    {
        "name": "clips",
        "description": "Animate a gesture script: a ClipRequest (the script and how to realize "
        "it: mode kinematic or dynamic in MuJoCo, format glb, bvh, json, png or mp4, fps, "
        "character, seed) or the script's text form with the options as query parameters; the "
        "answer is the file, to download (§6). README: section *HTTP surface* (the animator).",
    },
    {
        "name": "characters",
        "description": "The bodies clips are animated on: each character's skeleton (VRM joint "
        "names, 89 DOF with their limits), its parameters (§6.2–6.3), and its MuJoCo model "
        "(MJCF) to load in your own tools. README: section *HTTP surface* (the animator).",
    },
    {
        "name": "face",
        "description": "The face the clips animate: its morph targets (ARKit names) and how they "
        "map to VRM expressions, driven by the phonemes, eyebrow raises and blinks of a script "
        "(contract 1.1). README: section *The face (animator): lip-sync, eyebrows, blinks*.",
    },
    {
        "name": "lexicon",
        "description": "The animation lexicon (§4.1.3, Table VI): the lexemes the animator "
        "animates, with hand orientations, posture variants, after-stroke timing, progressive "
        "form and tension, for a character's lexicon layers. README: section *HTTP surface*.",
    },
)
"""The animator's OpenAPI tags, in the order /docs shows them."""


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Load the animator's data onto `app.state` before the first request (nothing yet); stop
    the work lanes' threads at the end."""
    try:
        yield
    finally:
        app.state.work_lanes.shutdown()


def not_ready(app: FastAPI) -> Iterable[str]:
    """What `/readyz` reports as missing, one phrase each; nothing when ready."""
    return ()


PRELOAD_SCRIPT = {
    "speaker": "preload",
    "generator": {"name": "animator.preload", "version": "1", "seed": 0},
    "duration": 1.0,
}
"""A second of rest: realizing and exporting it loads every module and table a clip needs."""


def preload() -> None:
    """Load what every clip needs (characters, the body mesh, the lexicon) and run one small
    kinematic clip in this process: `service_common.serve` calls it before it forks the workers,
    which then share it and answer their first request as fast as their hundredth."""
    from animator.character.character import character_ids, load_character
    from animator.character.mesh import body_mesh
    from animator.export.clip_formats import encode_clip
    from animator.planning import realize_kinematic
    from gesture_schemas import ClipFormat, GestureScript, lexeme_registry

    lexeme_registry()
    body_mesh()
    script = GestureScript.model_validate(PRELOAD_SCRIPT)
    for character_id in character_ids():
        motion = realize_kinematic(script, load_character(character_id), fps=30, seed=0)
        for clip_format in (ClipFormat.GLB, ClipFormat.BVH):
            encode_clip(motion, clip_format)


def create_app(settings: AnimatorSettings | None = None) -> FastAPI:
    """Build the animator; `settings` default to the environment, read now (not at import)."""
    settings = settings if settings is not None else AnimatorSettings()
    app = build_app(
        title="Animator",
        version=version("animator"),
        description=DESCRIPTION,
        settings=settings,
        lanes=settings.lanes(),
        ready=not_ready,
        routers=ROUTERS,
        lifespan=lifespan,
        problem_map=ANIMATOR_PROBLEMS,
        body_limits_by_path={
            routes_avatars.UPLOAD_PATH: routes_avatars.upload_body_limit(settings)
        },
        tags=TAGS,
    )
    app.state.avatars = AvatarStore(
        settings.avatar_dir,
        AvatarLimits(
            max_bytes=settings.max_avatar_bytes,
            max_vertices=settings.max_avatar_vertices,
            max_joints=settings.max_avatar_joints,
            max_accessors=settings.max_avatar_accessors,
        ),
        settings.avatar_quota(),
    )
    return app
