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
    routes_characters,
    routes_jobs,
    routes_lexicon,
    routes_phonemes,
    routes_recreations,
    routes_scripts,
    routes_speakers,
    routes_speech,
    routes_viewer,
)
from nova.api.problem_map import NOVA_PROBLEMS
from nova.jobs.queue import make_celery
from nova.jobs.service import JobService
from nova.jobs.settings import JobSettings
from nova.jobs.store import JobStore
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
    routes_characters.router,
    routes_jobs.router,
    routes_viewer.router,
)
"""Every router NOVA serves, in the order they appear in /docs."""

DESCRIPTION = (
    "NOVA plans gestures in a speaker's style from tagged speech (Neff, Kipp, Albrecht & Seidel, "
    "ACM TOG 27(1), 2008, §4–§5). Every error is an RFC 9457 `application/problem+json`. "
    "Every operation below has a ready example: *Try it out*, then *Execute*. The same document "
    "as ReDoc: [/redoc](/redoc); as JSON: [/openapi.json](/openapi.json). The [viewer](/) "
    "animates a line in the browser."
)

TAGS: tuple[dict[str, str], ...] = (
    {
        "name": "scripts",
        "description": "Plan a gesture script: a speaker's profile and tagged speech (words with "
        "timings, theme/rheme/focus) in, the gestures, head and body rotations out (§5), as JSON "
        "or, with `Accept: text/x-gesture-script`, in the text form of the paper's appendix. "
        "`speech` may be a TaggedSpeech, a TTS or aligner document, or plain text. README: "
        "sections *HTTP surface* and *Speech input*.",
    },
    {
        "name": "animate",
        "description": "Text in, clip out: NOVA plans the script as `POST /v1/scripts` does and "
        "has the animator realize it (kinematic or simulated in MuJoCo) as glTF, BVH, JSON, PNG "
        "or MP4; the answer is the file, to download. README: sections *Quick start* and *HTTP "
        "surface*.",
    },
    {
        "name": "speakers",
        "description": "Speaker profiles (§4.2): build one from an annotated corpus (ANVIL, "
        "ELAN or native JSON, uploaded as a file or sent as JSON), list them, fetch a summary or "
        "the full GestureProfile with an ETag. The shipped `jl` and `mr` are read-only. README: "
        "sections *HTTP surface* and *Demo speakers `jl` and `mr`*.",
    },
    {
        "name": "recreations",
        "description": "Re-create an annotated corpus segment as a gesture script (Fig. 2, the "
        "bottom path): the annotated gestures of the segment, timed and placed as the paper's "
        "re-creation does, optionally named after a stored profile. README: section *HTTP "
        "surface*.",
    },
    {
        "name": "speech",
        "description": "Speech for the face: speak text with the local espeak-ng synthesis (the "
        "WAV and the TaggedSpeech with phonemes that matches it), and the phoneme inventory of "
        "contract 1.1 with the languages NOVA can turn into phonemes. README: sections *HTTP "
        "surface* and *The face (animator): lip-sync, eyebrows, blinks*.",
    },
    {
        "name": "lexicon",
        "description": "The shared gesture lexicon (§3.1): every lexeme with its description, "
        "category, whether the animator models it, and the handshapes NOVA may give it "
        "(§5.2.2). README: section *HTTP surface*.",
    },
    {
        "name": "jobs",
        "description": "Batch jobs for many lines at once: submit /v1/animate (or /v1/scripts) "
        "bodies as one job that Celery workers run, watch its progress, fetch one result or a "
        "zip of all, cancel what has not run; Idempotency-Key and signed webhooks. README: "
        "section *Batch jobs*.",
    },
)
"""NOVA's OpenAPI tags, in the order /docs shows them."""


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Open the animator client and the job service (store and queue) onto `app.state`."""
    settings: NovaSettings = app.state.settings
    job_settings = JobSettings(data_dir=settings.data_dir)
    store = JobStore(job_settings.effective_job_store_url)
    app.state.job_service = JobService(job_settings, store, make_celery(job_settings))
    try:
        async with open_animator_client(settings.animator_url) as animator_client:
            app.state.animator_client = animator_client
            yield
    finally:
        store.engine.dispose()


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
        tags=TAGS,
    )
