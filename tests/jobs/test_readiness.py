"""NOVA's `/readyz` reports the job store, the result store and the broker: a background check
every `NOVA_PROBE_INTERVAL_S`, cached, so `/readyz` never waits on them. They are `degraded`
(200), not unready: only `/v1/jobs` needs them. NOVA runs in-process here; the broker is a real
redis-server, stopped and started again under it."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import httpx
import pytest

from nova.api.app import create_app
from nova.settings import NovaSettings

from .conftest import Redis, free_port

pytestmark = [pytest.mark.timeout(120)]


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


async def _job_phrases(client: httpx.AsyncClient) -> list[str]:
    answer = await client.get("/readyz")
    assert answer.status_code == 200, answer.text
    return [
        phrase
        for phrase in answer.json().get("degraded", [])
        if phrase.startswith(("job store", "result store", "job broker"))
    ]


async def _until(predicate: Callable[[list[str]], bool], client: httpx.AsyncClient) -> list[str]:
    deadline = time.monotonic() + 30
    while True:
        phrases = await _job_phrases(client)
        if predicate(phrases):
            return phrases
        if time.monotonic() > deadline:
            raise AssertionError(f"/readyz still says {phrases} after 30 s")
        await asyncio.sleep(0.1)


def _nova(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, **env: str) -> Any:
    monkeypatch.setenv("NOVA_PROBE_INTERVAL_S", "0.2")
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    # No animator listens there: /readyz says so too, which these tests leave aside.
    return create_app(
        NovaSettings(data_dir=tmp_path, animator_url=f"http://127.0.0.1:{free_port()}")
    )


@pytest.mark.anyio
async def test_readyz_follows_the_broker_down_and_back(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, redis_server: Redis
) -> None:
    app = _nova(tmp_path, monkeypatch, NOVA_BROKER_URL=redis_server.url)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova") as client,
    ):
        assert await _until(lambda phrases: not phrases, client) == []
        redis_server.stop()
        try:
            down = await _until(bool, client)
            assert len(down) == 1 and down[0].startswith("job broker: "), down
            assert "/v1/jobs" in down[0]
        finally:
            redis_server.start()
        assert await _until(lambda phrases: not phrases, client) == []


@pytest.mark.anyio
async def test_readyz_names_a_result_store_it_cannot_write(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "a-file").write_text("not a folder")
    app = _nova(tmp_path, monkeypatch, NOVA_RESULTS_URL=f"file://{tmp_path}/a-file/results")
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova") as client,
    ):
        down = await _until(bool, client)
        assert [phrase.split(":")[0] for phrase in down] == ["result store"], down
