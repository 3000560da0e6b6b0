"""`gesture_tools.bench_support.raw_http`, the load generator's client: it reads what a server
sends, keeps the connection alive, reopens it after `Connection: close`, and refuses what it
cannot read."""

from __future__ import annotations

import asyncio
import json

import pytest

from gesture_tools.bench_support.raw_http import (
    RawConnection,
    RawHttpError,
    post_request_bytes,
)


async def _serve(answers: list[bytes]) -> tuple[asyncio.Server, list[bytes], list[int]]:
    """A server answering each request (head + Content-Length body) with the next of
    `answers`; it records the requests and counts the connections."""
    requests: list[bytes] = []
    connections = [0]

    async def handle(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        connections[0] += 1
        try:
            while answers:
                head = await reader.readuntil(b"\r\n\r\n")
                length = next(
                    int(line.split(b":")[1])
                    for line in head.split(b"\r\n")
                    if line.lower().startswith(b"content-length:")
                )
                requests.append(head + await reader.readexactly(length))
                answer = answers.pop(0)
                writer.write(answer)
                await writer.drain()
                if b"connection: close" in answer.lower():
                    break
        except asyncio.IncompleteReadError:
            pass
        writer.close()

    server = await asyncio.start_server(handle, "127.0.0.1", 0)
    return server, requests, connections


def _answer(status: int, body: bytes, *extra: str) -> bytes:
    head = [f"HTTP/1.1 {status} X", f"Content-Length: {len(body)}", "Server-Timing: app;dur=1.5"]
    return ("\r\n".join([*head, *extra]) + "\r\n\r\n").encode() + body


def test_answers_are_read_whole_on_one_connection_until_the_server_closes_it() -> None:
    async def scenario() -> None:
        big = bytes(range(256)) * 8000  # 2 MB: read across many socket reads
        answers = [_answer(200, big), _answer(503, b"{}", "Retry-After: 1", "Connection: close"),
                   _answer(200, b"ok")]  # fmt: skip
        server, requests, connections = await _serve(answers)
        port = server.sockets[0].getsockname()[1]
        connection = RawConnection("127.0.0.1", port)
        request = post_request_bytes("127.0.0.1", port, "/v1/animate", {"seed": 7})
        first, second, third = [await connection.send(request) for _ in range(3)]
        await connection.close()
        server.close()
        assert (first.status, first.body) == (200, big)
        assert first.headers["server-timing"] == "app;dur=1.5"
        assert (second.status, second.headers["retry-after"]) == (503, "1")
        assert (third.status, third.body) == (200, b"ok")
        assert connections[0] == 2 and connection.connections_opened == 2
        head, _, payload = requests[0].partition(b"\r\n\r\n")
        assert head.startswith(b"POST /v1/animate HTTP/1.1\r\n")
        assert json.loads(payload) == {"seed": 7}

    asyncio.run(scenario())


def test_an_answer_without_content_length_is_refused_not_misread() -> None:
    async def scenario() -> None:
        chunked = b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n2\r\nok\r\n0\r\n\r\n"
        server, _, _ = await _serve([chunked])
        port = server.sockets[0].getsockname()[1]
        connection = RawConnection("127.0.0.1", port)
        with pytest.raises(RawHttpError, match="without Content-Length"):
            await connection.send(post_request_bytes("127.0.0.1", port, "/", {}))
        server.close()

    asyncio.run(scenario())
