"""/v1/speakers and /v1/recreations against hostile clients: profiles owned by the key that
built them, quotas per key, a paginated listing, and ELAN nested a thousand deep."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import AsyncExitStack
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from nova.api.app import create_app
from nova.profile.shipped import shipped_profiles
from nova.settings import NovaSettings

FIXTURES = Path(__file__).parents[1] / "corpus" / "fixtures"
ALICE, BOB = "alice-key-0123456789", "bob-key-9876543210"

pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def app_with(tmp_path: Path, **settings: Any) -> FastAPI:
    return create_app(NovaSettings(data_dir=tmp_path, api_keys=(ALICE, BOB), **settings))


@pytest.fixture
async def client(tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    async with open_client(app_with(tmp_path, max_profiles_per_key=2)) as client:
        yield client


def open_client(app: FastAPI) -> Any:
    stack = AsyncExitStack()

    class Opened:
        async def __aenter__(self) -> httpx.AsyncClient:
            await stack.enter_async_context(app.router.lifespan_context(app))
            transport = httpx.ASGITransport(app=app)
            return await stack.enter_async_context(
                httpx.AsyncClient(transport=transport, base_url="http://127.0.0.1")
            )

        async def __aexit__(self, *exc: object) -> None:
            await stack.aclose()

    return Opened()


async def upload(
    client: httpx.AsyncClient, speaker: str, key: str | None, **headers: str
) -> httpx.Response:
    return await client.post(
        "/v1/speakers",
        files={"corpus": ("tiny.anvil", (FIXTURES / "tiny.anvil").read_bytes())},
        data={"speaker": speaker},
        headers={**({"authorization": f"Bearer {key}"} if key else {}), **headers},
    )


async def test_building_a_profile_needs_a_key(client: httpx.AsyncClient) -> None:
    response = await upload(client, "lab", None)
    assert response.status_code == 401 and "API key" in response.json()["detail"]
    assert (await client.get("/v1/speakers")).status_code == 200


async def test_another_key_cannot_replace_a_profile_even_with_if_match_star(
    client: httpx.AsyncClient,
) -> None:
    created = await upload(client, "lab", ALICE)
    assert created.status_code == 201, created.text
    stolen = await upload(client, "lab", BOB, **{"if-match": "*"})
    assert stolen.status_code == 403 and "another API key" in stolen.json()["detail"]
    current = await client.get("/v1/speakers/lab")
    assert current.headers["etag"] == created.headers["etag"]
    replaced = await upload(client, "lab", ALICE, **{"if-match": "*"})
    assert replaced.status_code == 200


async def test_each_key_has_its_own_count_quota(client: httpx.AsyncClient) -> None:
    assert (await upload(client, "a-one", ALICE)).status_code == 201
    assert (await upload(client, "a-two", ALICE)).status_code == 201
    over = await upload(client, "a-three", ALICE)
    assert over.status_code == 403 and "quota" in over.json()["detail"]
    assert (await upload(client, "b-one", BOB)).status_code == 201
    assert (await client.get("/v1/speakers/a-three")).status_code == 404


async def test_a_byte_quota_refuses_a_profile_that_would_pass_it(tmp_path: Path) -> None:
    async with open_client(app_with(tmp_path, max_profile_bytes_per_key=1000)) as client:
        over = await upload(client, "big", ALICE)
        assert over.status_code == 403 and "1000 bytes" in over.json()["detail"]


async def test_the_listing_comes_in_pages(client: httpx.AsyncClient) -> None:
    await upload(client, "a-one", ALICE)
    await upload(client, "b-one", BOB)
    everyone = sorted({*shipped_profiles(), "a-one", "b-one"})
    seen: list[str] = []
    after: str | None = None
    while True:
        params = {"limit": 2, **({"after": after} if after else {})}
        page = (await client.get("/v1/speakers", params=params)).json()
        assert len(page["speakers"]) <= 2
        seen += [summary["speaker"] for summary in page["speakers"]]
        after = page["next"]
        if after is None:
            break
    assert seen == everyone
    assert (await client.get("/v1/speakers", params={"limit": 0})).status_code == 422


def deep_elan(depth: int) -> bytes:
    """tiny.eaf with `depth` nested elements inside its header."""
    text = (FIXTURES / "tiny.eaf").read_text(encoding="utf-8")
    nest = "<X>" * depth + "</X>" * depth
    return text.replace("</HEADER>", nest + "</HEADER>", 1).encode("utf-8")


@pytest.mark.parametrize("route", ["/v1/speakers", "/v1/recreations"])
async def test_elan_nested_a_thousand_deep_is_a_4xx(client: httpx.AsyncClient, route: str) -> None:
    response = await client.post(
        route,
        files={"corpus": ("deep.eaf", deep_elan(1000))},
        data={"speaker": "deep", "start": "0", "end": "2"},
        headers={"authorization": f"Bearer {ALICE}"},
    )
    assert 400 <= response.status_code < 500, response.text
    assert "deep" in response.json()["detail"]


async def test_json_nested_a_thousand_deep_is_a_400(client: httpx.AsyncClient) -> None:
    body = b'{"corpus": ' + b"[" * 1000 + b"]" * 1000 + b"}"
    response = await client.post(
        "/v1/speakers",
        content=body,
        headers={"content-type": "application/json", "authorization": f"Bearer {ALICE}"},
    )
    assert response.status_code == 400 and "levels" in response.json()["detail"]
