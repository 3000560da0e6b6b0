"""A profile store that cannot write, over HTTP: the operating system's own error (ENOSPC,
EROFS, EACCES) raised where the disk raises it (the fsync of the new file, its rename into
place) becomes a problem that says what failed and what to do (507 for a full disk, 500 with a
storage type otherwise), names no path, leaves the directory as it was (no temporary file, the
old profile still served) and is counted in /metrics."""

from __future__ import annotations

import errno
import os
from collections.abc import AsyncIterator, Callable
from contextlib import AsyncExitStack
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from nova.api.app import create_app
from nova.settings import NovaSettings

FIXTURES = Path(__file__).parents[1] / "corpus" / "fixtures"
TYPES = "https://schemas.gesture-nova.dev/problems/"

pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def profile_dir(tmp_path: Path) -> Path:
    return tmp_path / "profiles"


@pytest.fixture
async def client(tmp_path: Path, profile_dir: Path) -> AsyncIterator[httpx.AsyncClient]:
    app: FastAPI = create_app(NovaSettings(data_dir=tmp_path, profile_dir=profile_dir))
    async with AsyncExitStack() as stack:
        await stack.enter_async_context(app.router.lifespan_context(app))
        yield await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )


async def _upload(
    client: httpx.AsyncClient, speaker: str, name: str, headers: dict[str, str] | None = None
) -> httpx.Response:
    return await client.post(
        "/v1/speakers",
        files={"corpus": (name, (FIXTURES / name).read_bytes())},
        data={"speaker": speaker},
        headers=headers or {},
    )


def _files(directory: Path) -> dict[str, bytes]:
    """Every file of the store but its lock files (which exist once a write was tried)."""
    return {
        p.name: p.read_bytes()
        for p in directory.iterdir()
        if p.is_file() and not p.name.endswith(".lock")
    }


def _failing(code: int) -> Callable[..., Any]:
    def fail(*_args: Any, **_kwargs: Any) -> Any:
        raise OSError(code, os.strerror(code), "/srv/nova/profiles/.tiny.x1y2.tmp")

    return fail


FAULTS = [
    # (where the disk fails, errno, status, problem type)
    ("fsync", errno.ENOSPC, 507, "storage-full"),
    ("replace", errno.ENOSPC, 507, "storage-full"),
    ("replace", errno.EROFS, 500, "storage-not-writable"),
    ("fsync", errno.EACCES, 500, "storage-not-writable"),
    ("replace", errno.EIO, 500, "storage-failed"),
]


@pytest.mark.parametrize(("where", "code", "status", "kind"), FAULTS)
async def test_a_replacement_the_disk_refuses_is_a_problem_and_changes_nothing(
    client: httpx.AsyncClient,
    profile_dir: Path,
    monkeypatch: pytest.MonkeyPatch,
    where: str,
    code: int,
    status: int,
    kind: str,
) -> None:
    created = await _upload(client, "tiny", "tiny.anvil")
    assert created.status_code == 201, created.text
    etag = created.headers["etag"]
    before = _files(profile_dir)
    with monkeypatch.context() as patch:
        patch.setattr(os, where, _failing(code))
        response = await _upload(client, "tiny", "tiny.eaf", headers={"If-Match": etag})
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    problem = response.json()
    assert problem["type"] == TYPES + kind
    assert problem["store"] == "profile store"
    assert problem["cause"] == errno.errorcode[code]
    assert "profile store could not write" in problem["detail"]
    assert "Nothing was changed" in problem["detail"]
    assert "/srv" not in response.text and str(profile_dir) not in response.text  # no path
    assert _files(profile_dir) == before  # no temporary file, the old bytes and the old ledger
    served = await client.get("/v1/speakers/tiny/profile")
    assert served.headers["etag"] == etag
    assert served.content == before["tiny.json"]


async def test_a_create_on_a_full_disk_is_507_and_leaves_no_file_and_is_counted(
    client: httpx.AsyncClient, profile_dir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    profile_dir.mkdir(parents=True)
    with monkeypatch.context() as patch:
        patch.setattr(os, "fsync", _failing(errno.ENOSPC))
        response = await _upload(client, "tiny", "tiny.anvil")
    assert response.status_code == 507, response.text
    assert response.json()["title"] == "Insufficient Storage"
    assert "retry-after" not in response.headers
    assert _files(profile_dir) == {}
    assert (await client.get("/v1/speakers/tiny")).status_code == 404
    metrics = (await client.get("/metrics")).text.splitlines()
    counted = [line for line in metrics if line.startswith("http_requests_total{")]
    assert any('"/v1/speakers"' in line and 'status="507"' in line for line in counted), counted
    # Once the disk has room again the same request succeeds.
    again = await _upload(client, "tiny", "tiny.anvil")
    assert again.status_code == 201, again.text


async def test_the_speaker_route_documents_its_storage_problems(
    client: httpx.AsyncClient,
) -> None:
    document = (await client.get("/openapi.json")).json()
    responses = document["paths"]["/v1/speakers"]["post"]["responses"]
    example = responses["507"]["content"][PROBLEM_MEDIA_TYPE]["example"]
    assert example["type"] == TYPES + "storage-full" and example["status"] == 507
    assert "storage-not-writable" in responses["500"]["description"]
