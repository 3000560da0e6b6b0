"""NOVA's app factory: `uvicorn --factory nova.api.app:create_app`.

To add a resource, write its router in `nova/api/<resource>.py` and append it to `ROUTERS`.
Data loaded at start-up goes on `app.state` in `lifespan`; `not_ready` tells `/readyz` what is
still missing, so add a check there for everything `lifespan` loads.
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import AsyncIterator, Iterable
from contextlib import asynccontextmanager
from importlib.metadata import version

from fastapi import APIRouter, FastAPI

from nova.animator_client import AnimatorClient, AnimatorClientSettings, open_animator_client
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
from nova.jobs.health import jobs_down
from nova.jobs.queue import make_celery
from nova.jobs.service import JobService
from nova.jobs.settings import JobSettings
from nova.jobs.store import JobStore
from nova.settings import NovaSettings
from service_common.admission import RequestGate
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
    """Open the animator client and the job service (store and queue) onto `app.state`, and
    probe the animator and the job service's store, result store and broker in the background;
    at the end, stop the probes, the work lanes' threads and the job store's connections."""
    settings: NovaSettings = app.state.settings
    job_settings = JobSettings(data_dir=settings.data_dir)
    store = JobStore(
        job_settings.effective_job_store_url,
        busy_timeout_s=job_settings.job_store_busy_timeout_s,
    )
    job_service = JobService(job_settings, store, make_celery(job_settings))
    app.state.job_service = job_service
    app.state.jobs_down = ()
    probing_jobs = asyncio.create_task(_probe_jobs_forever(app, job_service))
    client_settings = AnimatorClientSettings()
    if settings.animator_api_key:
        client_settings = client_settings.model_copy(update={"api_key": settings.animator_api_key})
    try:
        async with open_animator_client(settings.animator_url, client_settings) as animator_client:
            app.state.animator_client = animator_client
            probing = asyncio.create_task(_probe_forever(animator_client))
            try:
                yield
            finally:
                probing.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await probing
                app.state.work_lanes.shutdown()
    finally:
        probing_jobs.cancel()
        with contextlib.suppress(asyncio.CancelledError):
            await probing_jobs
        store.engine.dispose()


async def _probe_forever(client: AnimatorClient) -> None:
    while True:
        await client.probe()
        await asyncio.sleep(client.settings.probe_interval_s)


JOB_PROBE_TIMEOUT_S = 10.0
"""A job probe that has not answered by then reports everything it checks as not answering."""


async def _probe_jobs_forever(app: FastAPI, service: JobService) -> None:
    """Check the job store, the result store and the broker every `probe_interval_s`, in a
    thread (their clients block), and keep the answer on `app.state.jobs_down` for /readyz."""
    while True:
        try:
            app.state.jobs_down = await asyncio.wait_for(
                asyncio.to_thread(jobs_down, service.store, service.results, service.celery),
                timeout=JOB_PROBE_TIMEOUT_S,
            )
        except TimeoutError:
            app.state.jobs_down = (
                f"job store, result store or broker: no answer within {JOB_PROBE_TIMEOUT_S:g} s",
            )
        await asyncio.sleep(service.settings.probe_interval_s)


def not_ready(app: FastAPI) -> Iterable[str]:
    """What `/readyz` reports as missing, one phrase each; nothing when ready."""
    return ()


def degraded(app: FastAPI) -> Iterable[str]:
    """Dependencies that are down. The animator is one: without it `/v1/animate` answers 503,
    but scripts, speakers and recreations need no animator, so NOVA stays ready (a readiness
    probe that failed would take those routes out of service too). The job store, the result
    store and the broker are the others: only `/v1/jobs` needs them (the last background check,
    `_probe_jobs_forever`)."""
    down: list[str] = []
    client: AnimatorClient | None = getattr(app.state, "animator_client", None)
    if client is not None and client.reachable is False:
        down.append("animator unreachable: POST /v1/animate answers 503 until it is back")
    for phrase in getattr(app.state, "jobs_down", ()):
        down.append(f"{phrase} (/v1/jobs cannot take or run jobs until it answers)")
    return down


PRELOAD_TEXT = {"en": "Good evening, and welcome.", "de": "Guten Abend und willkommen."}
"""Planned once per language before the workers start, so that their first request is fast."""


def preload() -> None:
    """Load what every request needs (analyzer, lemma tables, shipped profiles) into this
    process: `service_common.serve` calls it before it forks the workers, which then share it
    and answer their first request as fast as their hundredth."""
    from nova.pipeline import generate_script
    from nova.profile.shipped import shipped_profiles
    from nova.speech import SpeechAnalyzer
    from nova.speech_input import convert
    from nova.speech_input.request import TextInput

    analyzer = SpeechAnalyzer.load()
    for profile in shipped_profiles().values():
        for language, text in PRELOAD_TEXT.items():
            speech, _ = convert(TextInput(format="text", language=language, document=text))
            generate_script(speech, profile, analyzer, seed=0)


def create_app(settings: NovaSettings | None = None) -> FastAPI:
    """Build NOVA; `settings` default to the environment, read now (not at import)."""
    settings = settings if settings is not None else NovaSettings()
    return build_app(
        title="NOVA gesture planner",
        version=version("nova"),
        description=DESCRIPTION,
        settings=settings,
        lanes=settings.lanes(),
        ready=not_ready,
        extra_health=degraded,
        routers=ROUTERS,
        lifespan=lifespan,
        route_gates={
            ("POST", "/v1/animate"): RequestGate(
                "animate",
                settings.animate_limit(),
                running=settings.animate_turns(),
                overload_in_flight=settings.animate_overload_limit(),
            )
        },
        problem_map=NOVA_PROBLEMS,
        tags=TAGS,
    )
