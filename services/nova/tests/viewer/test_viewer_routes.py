"""The viewer's static routes in-process: the page, three.js and three-vrm from beside it (the
setting), a 503 without three.js, the page's flag for three-vrm."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

import httpx
import pytest

from nova.api.app import create_app
from nova.settings import NovaSettings
from nova.viewer.assets import default_three_dir, three_installed, three_vrm_installed

pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@asynccontextmanager
async def _client(tmp_path: Path, assets: Path) -> AsyncIterator[httpx.AsyncClient]:
    app = create_app(NovaSettings(data_dir=tmp_path, viewer_assets_dir=assets))
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://nova") as client:
        yield client


@pytest.fixture
def three_dir(tmp_path: Path) -> Path:
    """A minimal three.js package layout."""
    root = tmp_path / "three"
    (root / "build").mkdir(parents=True)
    (root / "build" / "three.module.js").write_text("export const REVISION = 'x';\n")
    (root / "examples" / "jsm" / "loaders").mkdir(parents=True)
    (root / "examples" / "jsm" / "loaders" / "GLTFLoader.js").write_text("export {};\n")
    (root / "package.json").write_text("{}")
    return root


def _install_three_vrm(three_dir: Path) -> None:
    for package in ("three-vrm", "three-vrm-animation"):
        lib = three_dir.parent / "@pixiv" / package / "lib"
        lib.mkdir(parents=True)
        (lib / f"{package}.module.min.js").write_text(f"export const NAME = '{package}';\n")


async def test_the_page_and_its_files_are_served(tmp_path: Path, three_dir: Path) -> None:
    async with _client(tmp_path, three_dir) as client:
        page = await client.get("/")
        assert page.status_code == 200
        assert page.headers["content-type"].startswith("text/html")
        assert 'data-testid="animate"' in page.text
        script = await client.get("/viewer/static/viewer.js")
        assert script.headers["content-type"].startswith("text/javascript")
        assert "window.viewer" in script.text
        three = await client.get("/viewer/three/build/three.module.js")
        assert three.text == "export const REVISION = 'x';\n"
        assert (
            await client.get("/viewer/three/examples/jsm/loaders/GLTFLoader.js")
        ).status_code == 200
        assert "/" not in (await client.get("/openapi.json")).json()["paths"]
        assert 'data-three-vrm="no"' in page.text  # no three-vrm beside three.js here
        assert page.headers["cache-control"] == "no-cache"
        assert three.headers["cache-control"] == "public, max-age=86400"
        assert (
            await client.get("/viewer/pixiv/three-vrm/three-vrm.module.min.js")
        ).status_code == 404


async def test_three_vrm_beside_three_js_is_served_and_flagged(
    tmp_path: Path, three_dir: Path
) -> None:
    _install_three_vrm(three_dir)
    async with _client(tmp_path, three_dir) as client:
        page = await client.get("/")
        assert 'data-three-vrm="yes"' in page.text
        for package in ("three-vrm", "three-vrm-animation"):
            module = await client.get(f"/viewer/pixiv/{package}/{package}.module.min.js")
            assert module.status_code == 200
            assert module.text == f"export const NAME = '{package}';\n"
            assert module.headers["content-type"].startswith("text/javascript")
        other = await client.get("/viewer/pixiv/three-vrm-core/x.js")
        assert other.status_code == 404 and "@pixiv/three-vrm" in other.json()["detail"]
        escape = await client.get("/viewer/pixiv/three-vrm/%2e%2e/%2e%2e/%2e%2e/three/package.json")
        assert escape.status_code == 404


async def test_files_outside_the_served_folders_are_not_found(
    tmp_path: Path, three_dir: Path
) -> None:
    (tmp_path / "secret.js").write_text("no")
    async with _client(tmp_path, three_dir) as client:
        assert (await client.get("/viewer/three/package.json")).status_code == 404
        assert (await client.get("/viewer/three/build/../../secret.js")).status_code == 404
        assert (await client.get("/viewer/three/build/%2e%2e/%2e%2e/secret.js")).status_code == 404
        missing = await client.get("/viewer/static/nothing.js")
        assert missing.status_code == 404
        assert missing.headers["content-type"] == "application/problem+json"


async def test_without_three_js_the_page_is_a_clear_503(tmp_path: Path) -> None:
    async with _client(tmp_path, tmp_path / "no-three") as client:
        page = await client.get("/")
        assert page.status_code == 503
        assert "NOVA_VIEWER_ASSETS_DIR" in page.text and "npm ci" in page.text
        asset = await client.get("/viewer/three/build/three.module.js")
        assert asset.status_code == 503
        assert "NOVA_VIEWER_ASSETS_DIR" in asset.json()["detail"]


def test_the_default_assets_are_the_repositorys_npm_package() -> None:
    assert default_three_dir().parts[-2:] == ("node_modules", "three")
    assert three_installed(default_three_dir())  # `npm ci` ran (the repository's bootstrap)
    assert three_vrm_installed(default_three_dir())  # package.json's @pixiv/three-vrm*
