"""The animator app over in-process HTTP with a fresh avatar store, for the avatar route tests."""

from __future__ import annotations

from collections.abc import AsyncIterator
from pathlib import Path

import httpx
import pytest
from fastapi import FastAPI

from animator.api.app import create_app
from animator.settings import AnimatorSettings


@pytest.fixture
def settings(tmp_path: Path) -> AnimatorSettings:
    return AnimatorSettings(data_dir=tmp_path / "state", max_avatar_bytes=2_000_000)


@pytest.fixture
async def client(settings: AnimatorSettings) -> AsyncIterator[httpx.AsyncClient]:
    app: FastAPI = create_app(settings)
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://animator", timeout=120) as c,
    ):
        yield c
