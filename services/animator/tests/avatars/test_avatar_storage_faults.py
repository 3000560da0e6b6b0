"""An avatar store that cannot write, over HTTP: the operating system's own error raised where
the disk raises it (the fsync of the uploaded bytes) makes an upload a 507 (full disk) or a 500
with a storage type (read-only), naming no path, with no file left behind; a delete the disk
refuses keeps the avatar."""

from __future__ import annotations

import errno
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import httpx
import pytest

from animator.settings import AnimatorSettings
from gesture_schemas.problem import PROBLEM_MEDIA_TYPE

TYPES = "https://schemas.gesture-nova.dev/problems/"

pytestmark = pytest.mark.anyio


def _failing(code: int) -> Callable[..., Any]:
    def fail(*_args: Any, **_kwargs: Any) -> Any:
        raise OSError(code, os.strerror(code), "/srv/animator/avatars/.a.part")

    return fail


def _files(directory: Path) -> dict[str, bytes]:
    if not directory.exists():
        return {}
    return {
        p.name: p.read_bytes()
        for p in directory.iterdir()
        if p.is_file() and not p.name.endswith(".lock")
    }


async def _upload(client: httpx.AsyncClient, data: bytes, avatar_id: str) -> httpx.Response:
    return await client.post(
        "/v1/characters", files={"avatar": ("a.vrm", data, "model/gltf-binary")},
        data={"id": avatar_id},
    )  # fmt: skip


@pytest.mark.parametrize(
    ("code", "status", "kind"),
    [(errno.ENOSPC, 507, "storage-full"), (errno.EROFS, 500, "storage-not-writable")],
)
async def test_an_upload_the_disk_refuses_is_a_problem_and_leaves_nothing(
    client: httpx.AsyncClient,
    make_vrm: Callable[..., bytes],
    settings: AnimatorSettings,
    monkeypatch: pytest.MonkeyPatch,
    code: int,
    status: int,
    kind: str,
) -> None:
    data = make_vrm(height_m=1.6, arm_factor=1.0, fingers=False, name="Full")
    with monkeypatch.context() as patch:
        patch.setattr(os, "fsync", _failing(code))
        response = await _upload(client, data, "full")
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    problem = response.json()
    assert problem["type"] == TYPES + kind and problem["store"] == "avatar store"
    assert problem["cause"] == errno.errorcode[code]
    assert "/srv" not in response.text and str(settings.data_dir) not in response.text
    assert _files(settings.avatar_dir) == {}
    assert (await client.get("/v1/characters/full")).status_code == 404
    assert (await _upload(client, data, "full")).status_code == 201  # the disk has room again


async def test_a_delete_the_disk_refuses_keeps_the_avatar(
    client: httpx.AsyncClient,
    make_vrm: Callable[..., bytes],
    settings: AnimatorSettings,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    data = make_vrm(height_m=1.6, arm_factor=1.0, fingers=False, name="Kept")
    assert (await _upload(client, data, "kept")).status_code == 201
    before = _files(settings.avatar_dir)
    with monkeypatch.context() as patch:
        patch.setattr(os, "fsync", _failing(errno.EROFS))
        response = await client.delete("/v1/characters/kept")
    assert response.status_code == 500, response.text
    assert response.json()["type"] == TYPES + "storage-not-writable"
    assert _files(settings.avatar_dir) == before
    assert (await client.get("/v1/characters/kept")).status_code == 200
