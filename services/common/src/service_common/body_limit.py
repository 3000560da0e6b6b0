"""A cap on request body size: 413 problem+json for anything larger.

Two checks, because a client need not announce the size: a `Content-Length` over the limit is
refused before the application runs, and the bytes actually received are counted, so a chunked
body (no `Content-Length`) or one longer than it claimed is cut off as soon as it passes the limit.
"""

from __future__ import annotations

from collections.abc import Mapping

from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service_common.problems import problem_response
from service_common.settings import DEFAULT_MAX_BODY_BYTES


class BodyTooLargeError(HTTPException):
    """Raised from `receive` when the streamed body passes the limit.

    An `HTTPException`, so that FastAPI's body parsing lets it through unchanged.
    """

    def __init__(self, limit_bytes: int, declared_bytes: int | None = None) -> None:
        size = f" (Content-Length {declared_bytes})" if declared_bytes is not None else ""
        super().__init__(
            status_code=413,
            detail=f"The request body{size} is larger than the limit of {limit_bytes} bytes. "
            "Send a smaller body or split the request.",
        )
        self.limit_bytes = limit_bytes


class BodyLimitMiddleware:
    """Pure ASGI middleware enforcing `max_body_bytes` on every HTTP request body.

    `path_limits` gives single routes (exact paths, e.g. an upload) a limit of their own.
    """

    def __init__(
        self,
        app: ASGIApp,
        max_body_bytes: int = DEFAULT_MAX_BODY_BYTES,
        path_limits: Mapping[str, int] | None = None,
    ) -> None:
        limits = dict(path_limits or {})
        for limit in (max_body_bytes, *limits.values()):
            if limit <= 0:
                raise ValueError(f"body limits must be positive, got {limit}")
        self.app = app
        self.max_body_bytes = max_body_bytes
        self.path_limits = limits

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        path = scope["path"]
        limit = self.path_limits.get(path, self.max_body_bytes)
        try:
            declared = _declared_length(scope)
        except ValueError:
            response = problem_response(
                400, "The Content-Length header must be a non-negative integer.", instance=path
            )
            await response(scope, receive, send)
            return
        if declared is not None and declared > limit:
            error = BodyTooLargeError(limit, declared)
            await problem_response(413, error.detail, instance=path)(scope, receive, send)
            return

        received = 0
        started = False

        async def receive_limited() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > limit:
                    raise BodyTooLargeError(limit)
            return message

        async def send_tracking(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive_limited, send_tracking)
        except BodyTooLargeError as error:
            # Usually the app's exception handler already answered; this catches the rest.
            if started:
                raise
            await problem_response(413, error.detail, instance=path)(scope, receive, send)


def _declared_length(scope: Scope) -> int | None:
    """The Content-Length header's value; ValueError when it is not a non-negative integer."""
    for key, value in scope.get("headers", ()):
        if key == b"content-length":
            text = value.decode("latin-1").strip()
            if not (text.isascii() and text.isdigit()):
                raise ValueError(text)
            return int(text)
    return None
