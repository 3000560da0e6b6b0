"""Bounds on reading a request body: its size (413), its JSON nesting (400), its pace (408).

Size: two checks, because a client need not announce the size: a `Content-Length` over the
limit is refused before the application runs, and the bytes actually received are counted, so a
chunked body (no `Content-Length`) or one longer than it claimed is cut off as soon as it passes
the limit.

Nesting: a JSON body (`application/json` or `application/*+json`) is scanned as it arrives
(`service_common.json_depth`), so a document nested a thousand deep is refused before a parser
recurses into it.

Pace: each piece of the body must arrive within `body_timeout_s` of the one before, so a client
that sends its body slowly (or stops) does not hold the connection; once the body is complete,
`receive` is passed through untouched (it then waits for the client to disconnect).
"""

from __future__ import annotations

import asyncio
from collections.abc import Mapping

from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service_common.json_depth import JsonDepthScanner, JsonTooDeepError
from service_common.problems import problem_response
from service_common.settings import DEFAULT_MAX_BODY_BYTES, DEFAULT_MAX_JSON_DEPTH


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


class JsonNestingError(HTTPException):
    """Raised from `receive` when a JSON body nests deeper than the limit."""

    def __init__(self, error: JsonTooDeepError) -> None:
        super().__init__(
            status_code=400,
            detail=f"The JSON body nests arrays and objects deeper than {error.limit} levels "
            f"(at byte {error.offset}); no request of this API needs more. Flatten the "
            "document.",
        )


class BodyTimeoutError(HTTPException):
    """Raised from `receive` when the next piece of the body does not come in time."""

    def __init__(self, timeout_s: float, received_bytes: int) -> None:
        super().__init__(
            status_code=408,
            detail=f"The request body stopped arriving: nothing came for {timeout_s:g} s after "
            f"{received_bytes} bytes. Send the whole body without pausing.",
        )


_BODY_ERRORS = (BodyTooLargeError, JsonNestingError, BodyTimeoutError)


class BodyLimitMiddleware:
    """Pure ASGI middleware enforcing `max_body_bytes`, `max_json_depth` and
    `body_timeout_s` on every HTTP request body.

    `path_limits` gives single routes (exact paths, e.g. an upload) a size limit of their own.
    """

    def __init__(
        self,
        app: ASGIApp,
        max_body_bytes: int = DEFAULT_MAX_BODY_BYTES,
        max_json_depth: int = DEFAULT_MAX_JSON_DEPTH,
        body_timeout_s: float | None = None,
        path_limits: Mapping[str, int] | None = None,
    ) -> None:
        limits = dict(path_limits or {})
        for limit in (max_body_bytes, *limits.values()):
            if limit <= 0:
                raise ValueError(f"body limits must be positive, got {limit}")
        self.app = app
        self.max_body_bytes = max_body_bytes
        self.path_limits = limits
        self.max_json_depth = max_json_depth
        self.body_timeout_s = body_timeout_s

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
        body_complete = False
        scanner = JsonDepthScanner(self.max_json_depth) if _is_json(scope) else None

        async def receive_limited() -> Message:
            nonlocal received, body_complete
            if body_complete or self.body_timeout_s is None:
                message = await receive()
            else:
                try:
                    message = await asyncio.wait_for(receive(), self.body_timeout_s)
                except TimeoutError:
                    raise BodyTimeoutError(self.body_timeout_s, received) from None
            if message["type"] == "http.request" and not body_complete:
                chunk = message.get("body", b"")
                received += len(chunk)
                if received > limit:
                    raise BodyTooLargeError(limit)
                if scanner is not None:
                    try:
                        scanner.feed(chunk)
                    except JsonTooDeepError as error:
                        raise JsonNestingError(error) from None
                body_complete = not message.get("more_body", False)
            return message

        async def send_tracking(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive_limited, send_tracking)
        except _BODY_ERRORS as error:
            # Usually the app's exception handler already answered; this catches the rest.
            if started:
                raise
            response = problem_response(error.status_code, error.detail, instance=path)
            await response(scope, receive, send)


def _is_json(scope: Scope) -> bool:
    for key, value in scope.get("headers", ()):
        if key == b"content-type":
            media = str(value.decode("latin-1")).split(";", 1)[0].strip().lower()
            return media == "application/json" or (
                media.startswith("application/") and media.endswith("+json")
            )
    return False


def _declared_length(scope: Scope) -> int | None:
    """The Content-Length header's value; ValueError when it is not a non-negative integer."""
    for key, value in scope.get("headers", ()):
        if key == b"content-length":
            text = value.decode("latin-1").strip()
            if not (text.isascii() and text.isdigit()):
                raise ValueError(text)
            return int(text)
    return None
