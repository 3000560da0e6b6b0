"""The clip streams from the animator through NOVA: passed on chunk by chunk with the animator's
Content-Length, the animator's connection released at the end, a break mid-body an error."""

from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator
from dataclasses import dataclass, field
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from nova.animator_client import (
    CLIP_READ_BYTES,
    AnimatorClient,
    AnimatorClientSettings,
    AnimatorProtocolError,
)

pytestmark = pytest.mark.anyio

CHUNKS = [bytes([n]) * 70_000 for n in range(5)]
"""A clip of five chunks, each bigger than a socket read: 350 kB."""


@dataclass
class ChunkStream(httpx.AsyncByteStream):
    """A response body that arrives in `chunks`, optionally breaking after `break_after`."""

    chunks: list[bytes]
    break_after: int | None = None
    sent: int = 0
    closed: bool = False

    async def __aiter__(self) -> AsyncIterator[bytes]:
        for n, chunk in enumerate(self.chunks):
            if self.break_after is not None and n >= self.break_after:
                raise httpx.ReadError("simulated reset mid-body")
            self.sent += 1
            yield chunk

    async def aclose(self) -> None:
        self.closed = True


@dataclass
class StreamingAnimator(httpx.AsyncBaseTransport):
    """Answers every `POST /v1/clips` with a .glb streamed from a fresh `ChunkStream`."""

    break_after: int | None = None
    streams: list[ChunkStream] = field(default_factory=list)

    async def handle_async_request(self, request: httpx.Request) -> httpx.Response:
        await request.aread()
        stream = ChunkStream(CHUNKS, self.break_after)
        self.streams.append(stream)
        headers = {
            "content-type": "model/gltf-binary",
            "content-length": str(sum(map(len, CHUNKS))),
            "content-disposition": 'attachment; filename="synthetic-kinematic.glb"',
            "server-timing": "realize;dur=12.5, app;dur=20.0",
        }
        return httpx.Response(200, headers=headers, stream=stream)


SETTINGS = AnimatorClientSettings(connect_attempts=1, retry_backoff_s=0.0)


async def test_nova_passes_a_chunked_clip_on_whole_with_its_length(
    nova_app: FastAPI, nova: httpx.AsyncClient, animate_body: dict[str, Any]
) -> None:
    animator = StreamingAnimator()
    async with AnimatorClient("http://animator.test", SETTINGS, transport=animator) as client:
        nova_app.state.animator_client = client
        response = await nova.post("/v1/animate", json=animate_body)
    assert response.status_code == 200, response.text
    assert response.content == b"".join(CHUNKS)
    assert response.headers["content-length"] == str(sum(map(len, CHUNKS)))
    assert response.headers["content-type"] == "model/gltf-binary"
    assert "animator-realize;dur=12.5" in response.headers["server-timing"]
    [stream] = animator.streams
    assert stream.sent == len(CHUNKS) and stream.closed


async def test_a_break_mid_body_is_a_protocol_error_and_releases_the_connection() -> None:
    animator = StreamingAnimator(break_after=2)
    async with AnimatorClient("http://animator.test", SETTINGS, transport=animator) as client:
        clip = await client.open_clip(b"{}", deadline_s=10.0)
        assert clip.content_length == str(sum(map(len, CHUNKS)))
        received = []
        with pytest.raises(AnimatorProtocolError, match="broke while it sent the clip"):
            async for chunk in clip.chunks():
                received.append(chunk)
    assert received == CHUNKS[:2]
    assert animator.streams[0].closed


async def test_a_clip_over_a_real_socket_is_read_in_pieces_larger_than_httpcores_default() -> None:
    """Each read of the body is a pass of NOVA's event loop: a clip that has piled up in the
    socket comes in pieces of up to `CLIP_READ_BYTES`, not httpcore's 64 KiB (module
    docstring, "Reads"), and every byte arrives in order."""
    body = bytes(range(256)) * 5_500  # 1.4 MB, as a 10 s .glb
    head = (
        b"HTTP/1.1 200 OK\r\ncontent-type: model/gltf-binary\r\n"
        b"content-length: %d\r\n\r\n" % len(body)
    )

    answered = asyncio.Event()

    async def answer(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        try:
            await reader.readuntil(b"\r\n\r\n")
            await reader.readexactly(2)  # the request body, b"{}"
            writer.write(head + body)  # all at once, as uvicorn writes a Content-Length body
            await writer.drain()
            await reader.read()  # until the client closes its connection
        finally:
            writer.close()
            await writer.wait_closed()
            answered.set()

    server = await asyncio.start_server(answer, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    async with server:
        async with AnimatorClient(f"http://127.0.0.1:{port}") as client:
            stream = await client.open_clip(b"{}", deadline_s=10.0)
            await asyncio.sleep(0.2)  # the clip piles up in the socket, as behind a busy GIL
            sizes, received = [], bytearray()
            async for chunk in stream.chunks():
                sizes.append(len(chunk))
                received += chunk
        await asyncio.wait_for(answered.wait(), 5.0)
    assert bytes(received) == body
    assert max(sizes) <= CLIP_READ_BYTES
    assert max(sizes) > 64 * 1024, sizes
