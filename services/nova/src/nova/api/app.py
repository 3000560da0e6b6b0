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
    routes_lexicon,
    routes_recreations,
    routes_scripts,
    routes_speakers,
)
from nova.settings import NovaSettings
from service_common.app_factory import build_app

ROUTERS: tuple[APIRouter, ...] = (
    routes_speakers.router,
    routes_lexicon.router,
    routes_scripts.router,
    routes_recreations.router,
    routes_animate.router,
)
"""Every router NOVA serves, in the order they appear in /docs."""

DESCRIPTION = (
    "NOVA plans gestures in a speaker's style from tagged speech (Neff, Kipp, Albrecht & Seidel, "
    "ACM TOG 27(1), 2008, §4–§5). Every error is an RFC 9457 `application/problem+json`."
)


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Open the animator client and probe the animator in the background; at the end, stop
    both and the work lanes' threads."""
    settings: NovaSettings = app.state.settings
    client_settings = AnimatorClientSettings()
    if settings.animator_api_key:
        client_settings = client_settings.model_copy(update={"api_key": settings.animator_api_key})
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


async def _probe_forever(client: AnimatorClient) -> None:
    while True:
        await client.probe()
        await asyncio.sleep(client.settings.probe_interval_s)


def not_ready(app: FastAPI) -> Iterable[str]:
    """What `/readyz` reports as missing, one phrase each; nothing when ready."""
    return ()


def degraded(app: FastAPI) -> Iterable[str]:
    """Dependencies that are down. The animator is one: without it `/v1/animate` answers 503,
    but scripts, speakers and recreations need no animator, so NOVA stays ready (a readiness
    probe that failed would take those routes out of service too)."""
    client: AnimatorClient | None = getattr(app.state, "animator_client", None)
    if client is not None and client.reachable is False:
        return ("animator unreachable: POST /v1/animate answers 503 until it is back",)
    return ()


PRELOAD_TEXT = {"en": "Good evening, and welcome.", "de": "Guten Abend und willkommen."}
"""Planned once per language before the workers start, so that their first request is fast."""


def preload() -> None:
    """Load what every request needs (analyzer, lemma tables, shipped profiles) into this
    process: `service_common.serve` calls it before it forks the workers, which then share it
    and answer their first request as fast as their hundredth."""
    from nova.planner.generate import generate_script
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
        route_gates={("POST", "/v1/animate"): settings.animate_gate()},
    )
