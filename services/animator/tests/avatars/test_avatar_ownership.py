"""Uploaded avatars per API key: owned by the key that uploaded them, quotas per key (count
and bytes), deletion only by the owner, and listings and 404s that show no other key's uploads."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import httpx
import pytest

from animator.api.app import create_app
from animator.settings import AnimatorSettings

pytestmark = pytest.mark.anyio

ALICE, BOB = "alice-key", "bob-key"


def _auth(key: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {key}"}


@pytest.fixture
def settings(tmp_path: Path) -> AnimatorSettings:
    return AnimatorSettings(
        data_dir=tmp_path / "state",
        max_avatar_bytes=2_000_000,
        api_keys=(ALICE, BOB),
        max_avatars_per_key=2,
    )


async def upload(
    client: httpx.AsyncClient, data: bytes, key: str | None, **fields: str
) -> httpx.Response:
    return await client.post(
        "/v1/characters",
        files={"avatar": ("a.vrm", data, "model/gltf-binary")},
        data=fields,
        headers=_auth(key) if key else {},
    )


async def test_an_upload_needs_a_key_and_belongs_to_it(
    client: httpx.AsyncClient, make_vrm: Callable[..., bytes]
) -> None:
    data = make_vrm(name="Mine")
    assert (await upload(client, data, None, id="mine")).status_code == 401
    assert (await upload(client, data, ALICE, id="mine")).status_code == 201

    ids = {
        key: [c["id"] for c in (await client.get("/v1/characters", headers=_auth(key))).json()[
            "characters"
        ]]
        for key in (ALICE, BOB)
    }  # fmt: skip
    assert "mine" in ids[ALICE] and "mine" not in ids[BOB]
    missing = (await client.get("/v1/characters/nobody", headers=_auth(BOB))).json()
    assert "mine" not in missing["valid"] and "mine" not in missing["detail"]

    # Another key cannot replace it (ids are never overwritten) nor delete it.
    assert (await upload(client, make_vrm(name="Theirs"), BOB, id="mine")).status_code == 409
    refused = await client.delete("/v1/characters/mine", headers=_auth(BOB))
    assert refused.status_code == 403, refused.text
    assert refused.headers["content-type"] == "application/problem+json"
    assert "another API key" in refused.json()["detail"]
    assert (await client.get("/v1/characters/mine", headers=_auth(ALICE))).status_code == 200

    deleted = await client.delete("/v1/characters/mine", headers=_auth(ALICE))
    assert deleted.status_code == 204
    assert (await client.get("/v1/characters/mine", headers=_auth(ALICE))).status_code == 404
    assert (await client.delete("/v1/characters/mine", headers=_auth(ALICE))).status_code == 404
    shipped = await client.delete("/v1/characters/jl", headers=_auth(ALICE))
    assert shipped.status_code == 409


async def test_the_count_quota_is_per_key_and_names_its_limit(
    client: httpx.AsyncClient, make_vrm: Callable[..., bytes]
) -> None:
    for n in range(2):
        response = await upload(client, make_vrm(name=f"A{n}"), ALICE, id=f"a{n}")
        assert response.status_code == 201, response.text
    over = await upload(client, make_vrm(name="A2"), ALICE, id="a2")
    assert over.status_code == 403
    problem = over.json()
    assert problem["limit"] == "ANIMATOR_MAX_AVATARS_PER_KEY" and problem["max_count"] == 2
    assert "ANIMATOR_MAX_AVATARS_PER_KEY" in problem["detail"]
    assert (await client.get("/v1/characters/a2", headers=_auth(ALICE))).status_code == 404
    # Bob's quota is his own; deleting one of Alice's makes room for her again.
    assert (await upload(client, make_vrm(name="B0"), BOB, id="b0")).status_code == 201
    assert (await client.delete("/v1/characters/a0", headers=_auth(ALICE))).status_code == 204
    assert (await upload(client, make_vrm(name="A2"), ALICE, id="a2")).status_code == 201


async def test_the_bytes_quota_counts_the_files(
    tmp_path: Path, make_vrm: Callable[..., bytes]
) -> None:
    first, second = make_vrm(name="One"), make_vrm(name="Two")
    settings = AnimatorSettings(
        data_dir=tmp_path / "state",
        max_avatar_bytes=2_000_000,
        api_keys=(ALICE,),
        max_avatar_bytes_per_key=len(first) + len(second) - 1,
    )
    app = create_app(settings)
    async with httpx.AsyncClient(
        transport=httpx.ASGITransport(app=app), base_url="http://animator", timeout=120
    ) as client:
        assert (await upload(client, first, ALICE, id="one")).status_code == 201
        over = await upload(client, second, ALICE, id="two")
        assert over.status_code == 403
        assert over.json()["limit"] == "ANIMATOR_MAX_AVATAR_BYTES_PER_KEY"
    assert not (settings.avatar_dir / "two.vrm").exists()
