"""`Server-Timing` on every response: where a request's time went inside the server.

`ServerTimingMiddleware` (pure ASGI, the outermost of `build_app`) starts a record when the app
receives a request and adds the header when the response starts: each phase the request passed
(`record(name, duration_s)` or `with timed(name):`), in the order they ended, then `app`, the
time from the app's first sight of the request to its response head. A work lane records
`<lane>-wait` (queued for a thread) and `<lane>` (running); NOVA's `/v1/animate` records
`animator` (its whole call) and passes on the animator's own entries as `animator-<name>`.

What the header cannot show is the time before the app saw the request: the connection waiting
to be accepted, the request bytes waiting for the worker's event loop. A client's latency minus
`app` is that time plus the client's own (so `bench/admission.py` reports both). Durations are in
milliseconds (RFC: W3C Server Timing, `name;dur=12.3`). The record lives in a context variable,
so the lanes' code records without being handed anything, and child tasks share it.
"""

from __future__ import annotations

import contextlib
import re
import time
from collections.abc import Iterator
from contextvars import ContextVar
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # standard library only at run time: clients in a pure core's layer record too
    from starlette.types import ASGIApp, Message, Receive, Scope, Send

SERVER_TIMING_HEADER = "Server-Timing"
APP_ENTRY = "app"
"""The entry of the whole request inside the app."""

_HEADER_KEY = SERVER_TIMING_HEADER.lower().encode("latin-1")
_ENTRY = re.compile(r"\s*([!#$%&'*+\-.^_`|~0-9A-Za-z]+)\s*;\s*dur=([0-9.]+)\s*")
_record: ContextVar[list[tuple[str, float]] | None] = ContextVar(
    "service_common_server_timing", default=None
)


def record(name: str, duration_s: float) -> None:
    """Add `name` (an HTTP token) taking `duration_s` to the current request's timing; outside
    a request (a test, the CLI) nothing."""
    entries = _record.get()
    if entries is not None:
        entries.append((name, duration_s * 1000.0))


@contextlib.contextmanager
def timed(name: str) -> Iterator[None]:
    """Record the enclosed block as `name`, also when it raises."""
    start_s = time.perf_counter()
    try:
        yield
    finally:
        record(name, time.perf_counter() - start_s)


def record_upstream(prefix: str, header: str | None) -> None:
    """Record another server's `Server-Timing` entries as `<prefix>-<name>` (unparsable
    entries are skipped: the header is for people and tools, never a reason to fail)."""
    for part in (header or "").split(","):
        match = _ENTRY.fullmatch(part)
        if match is not None:
            record(f"{prefix}-{match[1]}", float(match[2]) / 1000.0)


def parse(header: str | None) -> dict[str, float]:
    """`{name: milliseconds}` of a `Server-Timing` header (the last entry of a name wins)."""
    found: dict[str, float] = {}
    for part in (header or "").split(","):
        match = _ENTRY.fullmatch(part)
        if match is not None:
            found[match[1]] = float(match[2])
    return found


def _header(entries: list[tuple[str, float]]) -> bytes:
    return ", ".join(f"{name};dur={ms:.1f}" for name, ms in entries).encode("latin-1")


class ServerTimingMiddleware:
    """Pure ASGI middleware adding `Server-Timing` (module docstring) to every HTTP response."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start_s = time.perf_counter()
        entries: list[tuple[str, float]] = []

        async def send_with_timing(message: Message) -> None:
            if message["type"] == "http.response.start":
                total = [(APP_ENTRY, (time.perf_counter() - start_s) * 1000.0)]
                headers = [(k, v) for k, v in message.get("headers", ()) if k != _HEADER_KEY]
                timing = (_HEADER_KEY, _header(entries + total))
                message = {**message, "headers": [*headers, timing]}
            await send(message)

        token = _record.set(entries)
        try:
            await self.app(scope, receive, send_with_timing)
        finally:
            _record.reset(token)
