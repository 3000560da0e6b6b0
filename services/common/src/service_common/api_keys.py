"""API keys: who may write (and, optionally, read), and whom a request acts for.

With keys configured (`api_keys`, `api_keys_file`), every write (any method but GET, HEAD and
OPTIONS) needs one, as `Authorization: Bearer KEY` or `X-API-Key: KEY`; with `keys_for_reads`
reads need one too. A missing or unknown key is 401 with `WWW-Authenticate: Bearer`. The
operations routes (`/healthz`, `/readyz`, `/metrics`) and the API's documentation never need a
key. With no keys configured (`make run`'s default, for local use) nothing is asked.

A request's owner (`request_owner`) is `key-` and the start of the SHA-256 of its key (the key
itself is never stored or logged), or `local` when no keys are configured: what a request
creates belongs to its owner (`service_common.ownership`).

A browser write from a page of another origin is refused (403) unless its `Origin` is one of
`cors_origins` or the service's own: a form post is a CORS "simple request" that a browser
sends without asking, so CORS alone would not stop it.
"""

from __future__ import annotations

import hashlib
import hmac
from collections.abc import Iterable
from urllib.parse import urlsplit

from starlette.requests import Request
from starlette.types import ASGIApp, Receive, Scope, Send

from service_common.ownership import LOCAL_OWNER
from service_common.problems import problem_response

READ_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
OPEN_PATHS = frozenset({"/healthz", "/readyz", "/metrics", "/docs", "/redoc", "/openapi.json"})
OWNER_STATE_KEY = "owner"


def owner_of_key(key: str) -> str:
    """The owner id of an API key: stable, and not the key."""
    return "key-" + hashlib.sha256(key.encode("utf-8")).hexdigest()[:16]


def request_owner(request: Request) -> str:
    """Whom the request acts for (set by ApiKeyMiddleware; `local` without keys)."""
    owner = request.scope.get("state", {}).get(OWNER_STATE_KEY)
    return owner if isinstance(owner, str) else LOCAL_OWNER


def _header(scope: Scope, name: bytes) -> str | None:
    for key, value in scope.get("headers", ()):
        if key == name:
            return str(value.decode("latin-1"))
    return None


def presented_key(scope: Scope) -> str | None:
    """The key a request carries (Bearer token or X-API-Key), if any."""
    authorization = _header(scope, b"authorization")
    if authorization is not None:
        scheme, _, token = authorization.strip().partition(" ")
        if scheme.lower() == "bearer" and token.strip():
            return token.strip()
    api_key = _header(scope, b"x-api-key")
    return api_key.strip() if api_key and api_key.strip() else None


class ApiKeyMiddleware:
    """Pure ASGI middleware: the key check, the owner, and the cross-origin write check."""

    def __init__(
        self,
        app: ASGIApp,
        keys: Iterable[str],
        *,
        keys_for_reads: bool = False,
        allowed_origins: Iterable[str] = (),
    ) -> None:
        self.app = app
        self.keys = tuple(keys)
        self.keys_for_reads = keys_for_reads
        self.allowed_origins = frozenset(o.rstrip("/").lower() for o in allowed_origins)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        path, method = scope["path"], scope["method"]
        is_write = method not in READ_METHODS
        if is_write and not self._origin_allowed(scope):
            origin = _header(scope, b"origin")
            response = problem_response(
                403,
                f"Writes from pages of origin {origin!r} are refused; allowed origins: "
                f"{', '.join(sorted(self.allowed_origins)) or 'none but this service'} "
                "(setting cors_origins).",
                instance=path,
            )
            await response(scope, receive, send)
            return
        state = scope.setdefault("state", {})
        key = presented_key(scope)
        if self.keys and key is not None and self._known(key):
            state[OWNER_STATE_KEY] = owner_of_key(key)
        elif not self.keys:
            state[OWNER_STATE_KEY] = LOCAL_OWNER
        elif (is_write or self.keys_for_reads) and not _is_open(path):
            what = "an unknown API key" if key is not None else "no API key"
            response = problem_response(
                401,
                f"{method} {path} needs an API key and the request has {what}; send "
                "`Authorization: Bearer KEY` or `X-API-Key: KEY`.",
                instance=path,
                headers={"WWW-Authenticate": 'Bearer realm="api"'},
            )
            await response(scope, receive, send)
            return
        await self.app(scope, receive, send)

    def _known(self, key: str) -> bool:
        presented = key.encode("utf-8")
        return any(hmac.compare_digest(presented, k.encode("utf-8")) for k in self.keys)

    def _origin_allowed(self, scope: Scope) -> bool:
        origin = _header(scope, b"origin")
        if origin is None:
            return True  # not a browser, or a same-origin GET-like navigation
        normalized = origin.strip().rstrip("/").lower()
        if normalized in self.allowed_origins:
            return True
        host = (_header(scope, b"host") or "").strip().lower()
        return bool(host) and urlsplit(normalized).netloc == host


def _is_open(path: str) -> bool:
    return path in OPEN_PATHS or path.startswith("/docs")
