"""Self-hosted API docs: Swagger UI at `/docs`, ReDoc at `/redoc`, their assets, the favicon.

Everything the pages load comes from the service itself (`/docs/assets/<name>`, the files of
`service_common.docs_assets`), and each page's Content-Security-Policy allows nothing else: no
request of the page leaves the host, even where a bundle would like one (ReDoc's attribution
logo). The pages have no inline script; the start-up scripts take their settings from data
attributes.

When the npm assets are not installed, `/docs` and `/redoc` answer 503 with a page that names the
missing files and how to install them, never a blank page; `/openapi.json` works regardless.
"""

from __future__ import annotations

from html import escape
from typing import Final

from fastapi import APIRouter, Request
from starlette.responses import FileResponse, HTMLResponse, Response

from service_common.docs_assets import (
    INSTALL_HINT,
    REDOC_FILES,
    SWAGGER_FILES,
    DocsAssets,
)
from service_common.errors import NotFoundError

ASSETS_PATH: Final = "/docs/assets"

CONTENT_SECURITY_POLICY: Final = "; ".join(
    (
        "default-src 'self'",
        "script-src 'self'",
        # Swagger UI and ReDoc (styled-components) set style attributes and inject <style>.
        "style-src 'self' 'unsafe-inline'",
        "img-src 'self' data: blob:",
        "font-src 'self' data:",
        "connect-src 'self'",
        # ReDoc's search runs in a worker made from a blob URL.
        "worker-src 'self' blob:",
        "object-src 'none'",
        "base-uri 'self'",
        "form-action 'self'",
        "frame-ancestors 'self'",
    )
)
"""The docs pages may load and call only their own origin."""

_MEDIA_TYPES: Final = {
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".png": "image/png",
}


def _page(title: str, head: str, body: str) -> str:
    return (
        '<!doctype html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{escape(title)}</title>\n{head}</head>\n<body>\n{body}</body>\n</html>\n"
    )


def _missing_page(
    service_title: str, page: str, missing: tuple[str, ...], env_var: str, openapi: str
) -> HTMLResponse:
    items = "".join(f"<li><code>{escape(path)}</code></li>\n" for path in missing)
    body = (
        f"<h1>{escape(page)} of {escape(service_title)} is not installed</h1>\n"
        "<p>The documentation pages are served from the npm packages <code>swagger-ui-dist</code> "
        "and <code>redoc</code>, and these files are missing:</p>\n"
        f"<ul>\n{items}</ul>\n"
        f"<p>To install them, {escape(INSTALL_HINT)}, or set <code>{escape(env_var)}</code> to a "
        "folder holding <code>swagger-ui-dist/</code> and <code>redoc/bundles/</code>; then "
        "reload this page (no restart needed).</p>\n"
        f'<p>The OpenAPI document is available regardless: <a href="{escape(openapi)}">'
        f"{escape(openapi)}</a>.</p>\n"
    )
    return HTMLResponse(
        _page(f"{service_title} - {page} not installed", "", body),
        status_code=503,
        headers={"Content-Security-Policy": CONTENT_SECURITY_POLICY, "Retry-After": "60"},
    )


def docs_router(*, title: str, openapi_url: str, assets: DocsAssets, env_var: str) -> APIRouter:
    """The routes of the two pages, their assets and `/favicon.ico` (none in the schema).

    `env_var` is the environment variable of the assets setting, named on the 503 page.
    """
    router = APIRouter(include_in_schema=False)

    def root(request: Request) -> str:
        return str(request.scope.get("root_path", "")).rstrip("/")

    def page_or_missing(
        request: Request, page: str, needed: tuple[str, ...], head: str, body: str
    ) -> HTMLResponse:
        prefix = root(request)
        missing = assets.missing(needed)
        if missing:
            return _missing_page(
                title, page, tuple(str(p) for p in missing), env_var, prefix + openapi_url
            )
        filled = {
            "{assets}": escape(prefix + ASSETS_PATH),
            "{openapi}": escape(prefix + openapi_url),
        }
        for placeholder, value in filled.items():
            head, body = head.replace(placeholder, value), body.replace(placeholder, value)
        html = _page(f"{title} - {page}", head, body)
        return HTMLResponse(html, headers={"Content-Security-Policy": CONTENT_SECURITY_POLICY})

    @router.get("/docs")
    async def swagger_ui(request: Request) -> HTMLResponse:
        return page_or_missing(
            request,
            "Swagger UI",
            SWAGGER_FILES,
            '<link rel="icon" type="image/png" href="{assets}/favicon-32x32.png">\n'
            '<link rel="stylesheet" href="{assets}/swagger-ui.css">\n',
            '<div id="swagger-ui"></div>\n'
            '<script src="{assets}/swagger-ui-bundle.js"></script>\n'
            '<script src="{assets}/swagger-init.js" data-openapi-url="{openapi}"></script>\n',
        )

    @router.get("/redoc")
    async def redoc(request: Request) -> HTMLResponse:
        return page_or_missing(
            request,
            "ReDoc",
            REDOC_FILES,
            '<link rel="icon" type="image/png" href="{assets}/favicon-32x32.png">\n'
            "<style>body { margin: 0; padding: 0; }</style>\n",
            '<div id="redoc"></div>\n'
            '<script src="{assets}/redoc.standalone.js"></script>\n'
            '<script src="{assets}/redoc-init.js" data-openapi-url="{openapi}"></script>\n',
        )

    @router.get(ASSETS_PATH + "/{name}")
    async def asset(name: str) -> Response:
        path = assets.path(name)
        if path is None or not path.is_file():
            detail = (
                f"No docs asset {name!r}."
                if path is None
                else f"The docs asset {name!r} is not installed; {INSTALL_HINT}."
            )
            raise NotFoundError(detail)
        return FileResponse(path, media_type=_MEDIA_TYPES.get(path.suffix))

    @router.get("/favicon.ico")
    async def favicon() -> Response:
        return await asset("favicon-32x32.png")

    return router
