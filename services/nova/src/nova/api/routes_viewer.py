"""The browser viewer: `GET /` (the page), its own files and three.js, all served by NOVA.

    GET /                          the viewer page (503 HTML page when three.js is missing)
    GET /viewer/static/{file}      the viewer's JavaScript and CSS (package data)
    GET /viewer/three/{path}       three.js from `settings.viewer_assets_dir` (npm package)

The page talks to this same origin's public API (`/v1/speakers`, `/v1/speech`, `/v1/scripts`,
`/v1/animate`); nothing comes from a CDN. Not in the OpenAPI document: these are not API routes.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, Request
from starlette.responses import FileResponse, HTMLResponse, Response

from nova.viewer.assets import MEDIA_TYPES, STATIC_DIR, file_below, three_installed
from service_common.errors import NotFoundError, ServiceUnavailableError

router = APIRouter(include_in_schema=False)

_MISSING_PAGE = """<!doctype html><html lang="en"><head><meta charset="utf-8">
<title>Viewer unavailable</title></head><body><h1>503: the viewer's three.js is missing</h1>
<p>NOVA serves three.js from <code>{where}</code>, which has no
<code>build/three.module.js</code>. Run <code>npm ci</code> in the repository, or point
<code>NOVA_VIEWER_ASSETS_DIR</code> at an installed npm package <code>three</code>.</p>
<p>The API itself works: see <a href="/docs">/docs</a>.</p></body></html>"""


def _three_dir(request: Request) -> Path:
    path: Path = request.app.state.settings.viewer_assets_dir
    return path


def _file(path: Path) -> FileResponse:
    return FileResponse(path, media_type=MEDIA_TYPES[path.suffix])


@router.get("/")
def viewer_page(request: Request) -> Response:
    """The viewer page, or a 503 page naming the missing three.js."""
    three_dir = _three_dir(request)
    if not three_installed(three_dir):
        return HTMLResponse(_MISSING_PAGE.format(where=three_dir), status_code=503)
    return _file(STATIC_DIR / "index.html")


@router.get("/viewer/static/{name:path}")
def viewer_static(name: str) -> Response:
    """One of the viewer's own files."""
    found = file_below(STATIC_DIR, name)
    if found is None:
        raise NotFoundError(f"The viewer has no file {name!r}.")
    return _file(found)


@router.get("/viewer/three/{name:path}")
def viewer_three(name: str, request: Request) -> Response:
    """A file of the three.js package (`build/...` or `examples/jsm/...`)."""
    three_dir = _three_dir(request)
    if not three_installed(three_dir):
        raise ServiceUnavailableError(
            f"three.js is not installed at {three_dir} (no build/three.module.js): run `npm ci` "
            "or set NOVA_VIEWER_ASSETS_DIR to the npm package three.",
            retry_after_s=60,
        )
    if not name.startswith(("build/", "examples/jsm/")):
        raise NotFoundError(f"The viewer serves three.js's build/ and examples/jsm/, not {name!r}.")
    found = file_below(three_dir, name)
    if found is None:
        raise NotFoundError(f"three.js has no file {name!r} at {three_dir}.")
    return _file(found)
