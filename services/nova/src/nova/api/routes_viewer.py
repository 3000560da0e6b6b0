"""The browser viewer: `GET /` (the page), its own files and three.js, all served by NOVA.

    GET /                          the viewer page (503 HTML page when three.js is missing)
    GET /viewer/static/{file}      the viewer's JavaScript and CSS (package data)
    GET /viewer/three/{path}       three.js from `settings.viewer_assets_dir` (npm package)
    GET /viewer/pixiv/{pkg}/{file} three-vrm's ES modules, from beside three.js (npm packages)

The page says whether three-vrm is installed (`<body data-three-vrm="yes|no">`). The npm files
are cached by the browser for a day (`Cache-Control`; their versions are the lock's), the
page's own files are revalidated (ETag). The page talks to this same origin's public API
(`/v1/speakers`, `/v1/characters`, `/v1/speech`, `/v1/scripts`, `/v1/animate`); nothing comes
from a CDN. Not in the OpenAPI document: these are not API routes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Final

from fastapi import APIRouter, Request
from starlette.responses import FileResponse, HTMLResponse, Response

from nova.viewer.assets import (
    MEDIA_TYPES,
    STATIC_DIR,
    VRM_MODULES,
    file_below,
    three_installed,
    three_vrm_installed,
    vrm_lib_dir,
)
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


NPM_CACHE_CONTROL: Final = "public, max-age=86400"
"""npm package files change only with the lock: the browser keeps them a day."""
OWN_CACHE_CONTROL: Final = "no-cache"
"""The viewer's own files: revalidated each load (ETag / Last-Modified), so an edit shows."""
THREE_VRM_FLAG: Final = 'data-three-vrm="no"'


def _file(path: Path, cache_control: str) -> FileResponse:
    return FileResponse(
        path, media_type=MEDIA_TYPES[path.suffix], headers={"Cache-Control": cache_control}
    )


@router.get("/")
def viewer_page(request: Request) -> Response:
    """The viewer page, or a 503 page naming the missing three.js."""
    three_dir = _three_dir(request)
    if not three_installed(three_dir):
        return HTMLResponse(_MISSING_PAGE.format(where=three_dir), status_code=503)
    page = (STATIC_DIR / "index.html").read_text(encoding="utf-8")
    if three_vrm_installed(three_dir):
        page = page.replace(THREE_VRM_FLAG, 'data-three-vrm="yes"', 1)
    return HTMLResponse(page, headers={"Cache-Control": OWN_CACHE_CONTROL})


@router.get("/viewer/static/{name:path}")
def viewer_static(name: str) -> Response:
    """One of the viewer's own files."""
    found = file_below(STATIC_DIR, name)
    if found is None:
        raise NotFoundError(f"The viewer has no file {name!r}.")
    return _file(found, OWN_CACHE_CONTROL)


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
    return _file(found, NPM_CACHE_CONTROL)


@router.get("/viewer/pixiv/{package}/{name:path}")
def viewer_three_vrm(package: str, name: str, request: Request) -> Response:
    """A file of `lib/` of @pixiv/three-vrm or @pixiv/three-vrm-animation."""
    if package not in VRM_MODULES:
        raise NotFoundError(
            f"The viewer serves the npm packages @pixiv/{' and @pixiv/'.join(VRM_MODULES)}, "
            f"not {package!r}."
        )
    lib = vrm_lib_dir(_three_dir(request), package)
    found = file_below(lib, name)
    if found is None:
        raise NotFoundError(
            f"@pixiv/{package} has no file {name!r} at {lib} (run `npm ci` to install it)."
        )
    return _file(found, NPM_CACHE_CONTROL)
