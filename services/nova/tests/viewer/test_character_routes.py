"""NOVA's `GET /v1/characters` and `/v1/characters/{id}/vrm`: the animator's, through NOVA.

NOVA runs in process with its animator client on the real animator app (in process too), to
which the test uploads a VRM avatar built by the animator tests' `make_vrm`.
"""

from __future__ import annotations

import importlib.util
import socket
from collections.abc import AsyncIterator, Callable
from pathlib import Path

import httpx
import pytest

from animator.api.app import create_app as create_animator
from animator.settings import AnimatorSettings
from nova.animator_client import AnimatorClient, AnimatorClientSettings
from nova.api.app import create_app as create_nova
from nova.settings import NovaSettings

pytestmark = pytest.mark.anyio

MAKE_VRM = Path(__file__).resolve().parents[2].parent / "animator/tests/tools/make_vrm.py"


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def _make_vrm() -> Callable[..., bytes]:
    spec = importlib.util.spec_from_file_location("nova_test_make_vrm", MAKE_VRM)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    make: Callable[..., bytes] = module.make_vrm
    return make


@pytest.fixture
async def clients(tmp_path: Path) -> AsyncIterator[tuple[httpx.AsyncClient, httpx.AsyncClient]]:
    """(NOVA, the animator), NOVA's animator client on the in-process animator."""
    animator = create_animator(AnimatorSettings(data_dir=tmp_path / "animator"))
    nova = create_nova(NovaSettings(data_dir=tmp_path / "nova"))
    async with (
        animator.router.lifespan_context(animator),
        nova.router.lifespan_context(nova),
        httpx.AsyncClient(
            transport=httpx.ASGITransport(app=animator), base_url="http://animator"
        ) as animator_http,
        httpx.AsyncClient(
            transport=httpx.ASGITransport(app=nova), base_url="http://nova"
        ) as nova_http,
        AnimatorClient("http://animator", transport=httpx.ASGITransport(app=animator)) as client,
    ):
        nova.state.animator_client = client
        yield nova_http, animator_http


async def test_the_list_is_the_animators_and_shows_an_upload_with_its_vrm(
    clients: tuple[httpx.AsyncClient, httpx.AsyncClient],
) -> None:
    nova, animator = clients
    before = await nova.get("/v1/characters")
    assert before.status_code == 200
    assert before.json() == (await animator.get("/v1/characters")).json()
    assert not any(c["uploaded"] for c in before.json()["characters"])
    avatar = _make_vrm()(height_m=1.6, name="Listed")
    up = await animator.post(
        "/v1/characters", files={"avatar": ("a.vrm", avatar)}, data={"id": "mine"}
    )
    assert up.status_code == 201, up.text
    listed = (await nova.get("/v1/characters")).json()["characters"]
    assert [(c["id"], c["name"]) for c in listed if c["uploaded"]] == [("mine", "Listed")]
    assert [c["id"] for c in listed][: len(before.json()["characters"])] == [
        c["id"] for c in before.json()["characters"]
    ]
    vrm = await nova.get("/v1/characters/mine/vrm")
    assert vrm.status_code == 200 and vrm.content == avatar
    assert vrm.headers["content-type"] == "model/gltf-binary"
    shipped = await nova.get("/v1/characters/jl/vrm")
    assert shipped.content == (await animator.get("/v1/characters/jl/vrm")).content


async def test_an_unknown_id_is_the_animators_404_and_a_bad_one_a_422(
    clients: tuple[httpx.AsyncClient, httpx.AsyncClient],
) -> None:
    nova, _ = clients
    missing = await nova.get("/v1/characters/robot/vrm")
    assert missing.status_code == 404
    assert missing.headers["content-type"] == "application/problem+json"
    assert "'robot'" in missing.json()["detail"] and "jl" in missing.json()["detail"]
    assert "jl" in missing.json()["upstream"]["valid"]
    bad = await nova.get("/v1/characters/Not%20An%20Id/vrm")
    assert bad.status_code == 422


def _closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
    return port


async def test_an_unreachable_animator_is_a_503_with_retry_after(tmp_path: Path) -> None:
    nova = create_nova(NovaSettings(data_dir=tmp_path))
    async with (
        nova.router.lifespan_context(nova),
        httpx.AsyncClient(transport=httpx.ASGITransport(app=nova), base_url="http://nova") as http,
        AnimatorClient(
            f"http://127.0.0.1:{_closed_port()}",
            AnimatorClientSettings(connect_attempts=2, retry_backoff_s=0.0, retry_after_s=7),
        ) as client,
    ):
        nova.state.animator_client = client
        for path in ("/v1/characters", "/v1/characters/jl/vrm"):
            answer = await http.get(path)
            assert answer.status_code == 503, answer.text
            assert answer.headers["retry-after"] == "7"
            assert "2 attempts" in answer.json()["detail"]
