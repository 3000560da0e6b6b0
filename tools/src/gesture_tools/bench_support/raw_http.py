"""A load generator's HTTP/1.1 client: one keep-alive connection per simulated client, on
asyncio streams, a request's bytes built once.

Why not httpx: in the 64-client admission figure the httpx `AsyncClient` was the bottleneck it
meant to measure. Its connection pool held requests for up to 4.6 s before their first byte was
written (httpcore's trace: its first event, `connect_tcp` or `send_request_headers`, up to
5.2 s after the call, while NOVA's own `Server-Timing` `app` of those requests stayed under
0.5 s), and it spent 3.1 to 4.8 CPU-s per 10 s run, 9 to 15 ms per request, on the two cores the
services share. This client spent 0.35 CPU-s on 700 requests of the same run: one `write` per
request, one `readuntil` for the head, one `readexactly` for the body. It speaks only what the
figures need: requests with a body and `Content-Length` answers (uvicorn sends one for every
non-streamed response); anything else raises `RawHttpError` rather than being misread.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

MAX_HEAD_BYTES = 64 * 1024


class RawHttpError(Exception):
    """An answer this client does not read (chunked, no Content-Length, malformed)."""


@dataclass(frozen=True)
class RawResponse:
    status: int
    headers: Mapping[str, str]
    """Lower-case names; a repeated header keeps its last value."""
    body: bytes = field(repr=False)


def post_request_bytes(
    host: str, port: int, path: str, body: Any, headers: Mapping[str, str] | None = None
) -> bytes:
    """The bytes of `POST path` with `body` as JSON (built once, sent as often as needed)."""
    payload = json.dumps(body).encode("utf-8")
    lines = [
        f"POST {path} HTTP/1.1",
        f"Host: {host}:{port}",
        "Content-Type: application/json",
        f"Content-Length: {len(payload)}",
        *(f"{name}: {value}" for name, value in (headers or {}).items()),
    ]
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1") + payload


def _head(raw: bytes) -> tuple[int, dict[str, str]]:
    status_line, *header_lines = raw.decode("latin-1").rstrip("\r\n").split("\r\n")
    parts = status_line.split(" ", 2)
    if len(parts) < 2 or not parts[0].startswith("HTTP/1.") or not parts[1].isdigit():
        raise RawHttpError(f"not an HTTP/1.x status line: {status_line[:80]!r}")
    headers: dict[str, str] = {}
    for line in header_lines:
        name, sep, value = line.partition(":")
        if not sep:
            raise RawHttpError(f"malformed header line: {line[:80]!r}")
        headers[name.strip().lower()] = value.strip()
    return int(parts[1]), headers


class RawConnection:
    """One keep-alive connection to `host:port`, reopened when the server closes it."""

    def __init__(self, host: str, port: int) -> None:
        self.host, self.port = host, port
        self._reader: asyncio.StreamReader | None = None
        self._writer: asyncio.StreamWriter | None = None
        self.connections_opened = 0

    async def send(self, request: bytes) -> RawResponse:
        """Send one request's bytes and read its whole answer."""
        if self._writer is None or self._writer.is_closing():
            self._reader, self._writer = await asyncio.open_connection(
                self.host, self.port, limit=MAX_HEAD_BYTES
            )
            self.connections_opened += 1
        assert self._reader is not None
        self._writer.write(request)
        try:
            status, headers = _head(await self._reader.readuntil(b"\r\n\r\n"))
        except asyncio.LimitOverrunError as error:
            raise RawHttpError(f"a response head over {MAX_HEAD_BYTES} bytes") from error
        if "content-length" not in headers:
            await self.close()
            raise RawHttpError(f"a {status} answer without Content-Length: {headers}")
        body = await self._reader.readexactly(int(headers["content-length"]))
        if headers.get("connection", "").lower() == "close":
            await self.close()
        return RawResponse(status, headers, body)

    async def close(self) -> None:
        writer, self._reader, self._writer = self._writer, None, None
        if writer is not None:
            writer.close()
            with contextlib.suppress(ConnectionError):  # the server may have closed first
                await writer.wait_closed()
