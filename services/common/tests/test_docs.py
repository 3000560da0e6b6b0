"""The self-hosted docs pages: what they load, what they allow, and what they say without assets."""

from __future__ import annotations

import re
from collections.abc import AsyncIterator
from pathlib import Path

import httpx
import pytest
from pydantic_settings import SettingsConfigDict

from service_common.app_factory import build_app
from service_common.docs import CONTENT_SECURITY_POLICY
from service_common.docs_assets import NPM_FILES, DocsAssets, default_docs_assets_dir
from service_common.settings import ServiceSettings

pytestmark = pytest.mark.anyio

REPO_NODE_MODULES = Path(__file__).resolve().parents[3] / "node_modules"


class ProbeSettings(ServiceSettings):
    model_config = SettingsConfigDict(env_prefix="PROBE_")


async def _client(assets_dir: Path) -> AsyncIterator[httpx.AsyncClient]:
    app = build_app(
        title="probe",
        version="0.0.0",
        description="Test app.",
        settings=ProbeSettings(docs_assets_dir=assets_dir, allowed_hosts=("svc",)),
        configure_logs=False,
    )
    async with httpx.AsyncClient(
        transport=httpx.ASGITransport(app=app), base_url="http://svc"
    ) as client:
        yield client


@pytest.fixture
async def installed() -> AsyncIterator[httpx.AsyncClient]:
    if DocsAssets(REPO_NODE_MODULES).missing(tuple(NPM_FILES)):
        pytest.skip("the npm packages swagger-ui-dist and redoc are not installed (npm ci)")
    async for client in _client(REPO_NODE_MODULES):
        yield client


@pytest.fixture
async def not_installed(tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    async for client in _client(tmp_path / "empty"):
        yield client


def test_default_assets_folder_is_the_checkouts_node_modules() -> None:
    assert default_docs_assets_dir() == REPO_NODE_MODULES
    assert ServiceSettings().docs_assets_dir == REPO_NODE_MODULES


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
async def test_pages_load_only_their_own_assets(installed: httpx.AsyncClient, page: str) -> None:
    response = await installed.get(page)
    assert response.status_code == 200
    assert response.headers["content-security-policy"] == CONTENT_SECURITY_POLICY
    html = response.text
    assert "<script>" not in html  # no inline script, so the CSP can forbid them
    sources = re.findall(r'(?:src|href)="([^"]+)"', html)
    assert sources and all(source.startswith("/docs/assets/") for source in sources)
    for source in sources:
        asset = await installed.get(source)
        assert asset.status_code == 200 and asset.content, source
    assert 'data-openapi-url="/openapi.json"' in html


async def test_policy_allows_only_the_pages_origin() -> None:
    directives = dict(part.split(" ", 1) for part in CONTENT_SECURITY_POLICY.split("; "))
    for name in ("default-src", "script-src", "connect-src", "img-src", "style-src"):
        sources = directives[name].split()
        assert "'self'" in sources
        assert all(s in ("'self'", "'unsafe-inline'", "data:", "blob:") for s in sources), name
    assert "'unsafe-inline'" not in directives["script-src"]


async def test_favicon_is_served(installed: httpx.AsyncClient) -> None:
    icon = await installed.get("/favicon.ico")
    assert icon.status_code == 200 and icon.headers["content-type"] == "image/png"
    assert icon.content.startswith(b"\x89PNG")


async def test_only_the_listed_files_are_served(installed: httpx.AsyncClient) -> None:
    for name in ("package.json", "..%2Fpackage.json", "swagger-ui-dist", "index.html"):
        response = await installed.get(f"/docs/assets/{name}")
        assert response.status_code == 404, name
        assert response.headers["content-type"] == "application/problem+json"


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
async def test_missing_assets_give_a_page_that_says_how_to_install_them(
    not_installed: httpx.AsyncClient, page: str, tmp_path: Path
) -> None:
    response = await not_installed.get(page)
    assert response.status_code == 503
    assert response.headers["content-type"].startswith("text/html")
    text = response.text
    assert "npm ci" in text and "PROBE_DOCS_ASSETS_DIR" in text
    assert str(tmp_path / "empty") in text  # names the files it looked for
    assert '<a href="/openapi.json">' in text
    assert (await not_installed.get("/openapi.json")).status_code == 200
    missing = await not_installed.get("/docs/assets/swagger-ui-bundle.js")
    assert missing.status_code == 404 and "npm ci" in missing.json()["detail"]
