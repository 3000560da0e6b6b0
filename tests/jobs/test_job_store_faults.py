"""A job store that cannot write, over NOVA's real HTTP app (in process, no worker): SQLite's
own errors, made by SQLite itself on the store's file, become problems that say what failed
and what to do, and leave no job behind.

* locked: another connection holds the write lock beyond the store's busy timeout
  (`NOVA_JOB_STORE_BUSY_TIMEOUT_S`, short here): 503, `Retry-After`, type storage-busy;
* full: the file may not grow (`PRAGMA max_page_count` at its current size) and a job of 40
  items needs new pages: SQLITE_FULL, 507;
* read-only: the store's connections are `query_only`: SQLITE_READONLY, 500 storage-not-writable;
* a poll (`GET /v1/jobs/{id}`, `GET /v1/jobs`) while another connection holds the file in
  exclusive locking mode beyond the busy timeout: 503, `Retry-After`, storage-busy, "could not
  read".
"""

from __future__ import annotations

import contextlib
import sqlite3
from collections.abc import AsyncIterator, Callable, Iterator
from contextlib import AsyncExitStack
from pathlib import Path
from typing import Any

import httpx
import pytest
import sqlalchemy as sa
from fastapi import FastAPI

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from nova.api.app import create_app
from nova.settings import NovaSettings

from .bodies import LINES, script_body

TYPES = "https://schemas.gesture-nova.dev/problems/"
BUSY_TIMEOUT_S = 0.3

pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
async def app(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> AsyncIterator[FastAPI]:
    monkeypatch.setenv("NOVA_JOB_STORE_BUSY_TIMEOUT_S", str(BUSY_TIMEOUT_S))
    app = create_app(NovaSettings(data_dir=tmp_path, animator_url="http://127.0.0.1:9"))
    async with app.router.lifespan_context(app):
        yield app


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    async with AsyncExitStack() as stack:
        yield await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )


def _job_rows(tmp_path: Path) -> int:
    with contextlib.closing(sqlite3.connect(tmp_path / "jobs.sqlite")) as connection:
        count: int = connection.execute("SELECT count(*) FROM nova_jobs").fetchone()[0]
        return count


@contextlib.contextmanager
def _pragma_on_store(app: FastAPI, pragma: Callable[[sqlite3.Connection], str]) -> Iterator[None]:
    """Every connection the job store opens from now on runs `pragma(connection)` first."""
    engine: sa.engine.Engine = app.state.job_service.store.engine

    def on_connect(dbapi_connection: Any, _record: Any) -> None:
        dbapi_connection.execute(pragma(dbapi_connection))

    engine.dispose()
    sa.event.listen(engine, "connect", on_connect)
    try:
        yield
    finally:
        sa.event.remove(engine, "connect", on_connect)
        engine.dispose()


async def _submit(client: httpx.AsyncClient, items: int = 1) -> httpx.Response:
    body = {"items": [script_body(LINES[n % len(LINES)], n) for n in range(items)]}
    return await client.post("/v1/jobs", json=body)


async def test_a_store_locked_beyond_its_timeout_is_503_with_retry_after(
    client: httpx.AsyncClient, tmp_path: Path
) -> None:
    with contextlib.closing(sqlite3.connect(tmp_path / "jobs.sqlite")) as holder:
        holder.execute("BEGIN IMMEDIATE")  # the write lock, held by another connection
        response = await _submit(client)
        holder.rollback()
    assert response.status_code == 503, response.text
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    assert int(response.headers["retry-after"]) >= 1
    problem = response.json()
    assert problem["type"] == TYPES + "storage-busy" and problem["store"] == "job store"
    assert problem["cause"].startswith("SQLITE_BUSY")
    assert str(tmp_path) not in response.text
    assert _job_rows(tmp_path) == 0
    assert (await _submit(client)).status_code == 202  # the lock released, the same works


async def test_a_store_that_may_not_grow_is_507_and_keeps_no_job(
    app: FastAPI, client: httpx.AsyncClient, tmp_path: Path
) -> None:
    def no_growth(connection: sqlite3.Connection) -> str:
        pages = connection.execute("PRAGMA page_count").fetchone()[0]
        return f"PRAGMA max_page_count={pages}"

    with _pragma_on_store(app, no_growth):
        response = await _submit(client, items=40)  # more than the free room of its pages
    assert response.status_code == 507, response.text
    problem = response.json()
    assert problem["type"] == TYPES + "storage-full" and problem["cause"] == "SQLITE_FULL"
    assert _job_rows(tmp_path) == 0
    metrics = (await client.get("/metrics")).text.splitlines()
    assert any('"/v1/jobs"' in line and 'status="507"' in line for line in metrics)


async def test_a_read_only_store_is_a_typed_500_and_keeps_no_job(
    app: FastAPI, client: httpx.AsyncClient, tmp_path: Path
) -> None:
    with _pragma_on_store(app, lambda _connection: "PRAGMA query_only=ON"):
        response = await _submit(client)
    assert response.status_code == 500, response.text
    problem = response.json()
    assert problem["type"] == TYPES + "storage-not-writable"
    assert problem["cause"] == "SQLITE_READONLY"
    assert _job_rows(tmp_path) == 0


async def test_a_poll_of_a_store_locked_beyond_its_timeout_is_503_with_retry_after(
    app: FastAPI, client: httpx.AsyncClient, tmp_path: Path
) -> None:
    created = await _submit(client)
    assert created.status_code == 202, created.text
    location = created.headers["location"]
    # A WAL database is locked for readers only by a connection in exclusive locking mode,
    # which it can take once the store's own connections are closed.
    app.state.job_service.store.engine.dispose()
    with contextlib.closing(sqlite3.connect(tmp_path / "jobs.sqlite")) as holder:
        holder.isolation_level = None
        holder.execute("PRAGMA locking_mode=EXCLUSIVE")
        holder.execute("BEGIN EXCLUSIVE")
        polled = await client.get(location)
        listed = await client.get("/v1/jobs")
        holder.execute("COMMIT")
    for response in (polled, listed):
        assert response.status_code == 503, response.text
        assert int(response.headers["retry-after"]) >= 1
        problem = response.json()
        assert problem["type"] == TYPES + "storage-busy" and problem["store"] == "job store"
        assert "could not read" in problem["detail"] and str(tmp_path) not in response.text
    assert (await client.get(location)).status_code == 200  # the lock released, the same works


async def test_the_job_routes_document_their_storage_problems(client: httpx.AsyncClient) -> None:
    paths = (await client.get("/openapi.json")).json()["paths"]
    for responses in (paths["/v1/jobs"]["post"]["responses"],
                      paths["/v1/jobs/{job_id}"]["delete"]["responses"]):  # fmt: skip
        assert responses["507"]["content"][PROBLEM_MEDIA_TYPE]["example"]["status"] == 507
        assert "storage-busy" in responses["503"]["description"]
        assert "Retry-After" in responses["503"]["headers"]
    for path in ("/v1/jobs", "/v1/jobs/{job_id}", "/v1/jobs/{job_id}/items/{n}",
                 "/v1/jobs/{job_id}/results"):  # fmt: skip
        responses = paths[path]["get"]["responses"]
        assert "storage-busy" in responses["503"]["description"], path
        assert "Retry-After" in responses["503"]["headers"], path
        assert "storage-failed" in responses["500"]["description"], path
