"""`nova.jobs.execute.ItemExecutor` against a real HTTP server on loopback: what it sends, what
each answer becomes, and a kept connection that the server closed meanwhile (NOVA's keep-alive
ran out between two items) costing nothing but a new connection."""

from __future__ import annotations

import json
import socket
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, ClassVar

import pytest

from nova.jobs.execute import Failed, ItemExecutor, Succeeded, TransientError

CLIP = bytes(range(256)) * 4096  # 1 MiB, every byte value


class _Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    seen: ClassVar[list[dict[str, Any]]] = []
    status: ClassVar[int] = 200
    drop_after_answer: ClassVar[bool] = False
    """Close the connection after answering, without saying so (a keep-alive timeout)."""

    def do_POST(self) -> None:
        body = self.rfile.read(int(self.headers["Content-Length"]))
        _Handler.seen.append(
            {"path": self.path, "body": body, "headers": dict(self.headers.items()),
             "port": self.client_address[1]}
        )  # fmt: skip
        if _Handler.status == 200:
            content, media_type = CLIP, "model/gltf-binary"
        else:
            problem = {"type": "about:blank", "title": "x", "status": _Handler.status}
            content, media_type = json.dumps(problem).encode(), "application/problem+json"
        self.send_response(_Handler.status)
        self.send_header("Content-Type", media_type)
        self.send_header("Content-Length", str(len(content)))
        self.end_headers()
        self.wfile.write(content)
        self.wfile.flush()
        if _Handler.drop_after_answer:
            self.close_connection = True

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture
def server() -> Iterator[str]:
    _Handler.seen, _Handler.status, _Handler.drop_after_answer = [], 200, False
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), _Handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/prefix"
    finally:
        httpd.shutdown()
        httpd.server_close()


def test_a_clip_comes_back_whole_on_one_kept_connection(server: str) -> None:
    executor = ItemExecutor(server, "k3y", timeout_s=10)
    try:
        first = executor.run("clip", '{"a": 1}', "job-x-0")
        second = executor.run("script", '{"b": 2}', "job-x-1")
    finally:
        executor.close()
    assert isinstance(first, Succeeded) and first.content == CLIP
    assert first.media_type == "model/gltf-binary" and first.extension == "glb"
    assert isinstance(second, Succeeded)
    assert [s["path"] for s in _Handler.seen] == ["/prefix/v1/animate", "/prefix/v1/scripts"]
    assert _Handler.seen[0]["body"] == b'{"a": 1}'
    headers = _Handler.seen[0]["headers"]
    assert headers["Authorization"] == "Bearer k3y" and headers["X-Request-ID"] == "job-x-0"
    assert _Handler.seen[0]["port"] == _Handler.seen[1]["port"]  # the same connection


def test_a_connection_the_server_closed_meanwhile_is_replaced(server: str) -> None:
    _Handler.drop_after_answer = True
    executor = ItemExecutor(server, None, timeout_s=10)
    try:
        outcomes = [executor.run("clip", "{}", f"job-x-{n}") for n in range(3)]
    finally:
        executor.close()
    assert all(isinstance(o, Succeeded) and o.content == CLIP for o in outcomes)
    assert len({s["port"] for s in _Handler.seen}) == 3  # each on a new connection
    assert "Authorization" not in _Handler.seen[0]["headers"]


@pytest.mark.parametrize("status", [503, 429, 500])
def test_overload_and_server_errors_are_transient(server: str, status: int) -> None:
    _Handler.status = status
    executor = ItemExecutor(server, None, timeout_s=10)
    with pytest.raises(TransientError, match=str(status)):
        executor.run("clip", "{}", "job-x-0")
    executor.close()


def test_a_client_error_fails_the_item_with_its_problem(server: str) -> None:
    _Handler.status = 422
    executor = ItemExecutor(server, None, timeout_s=10)
    outcome = executor.run("clip", "{}", "job-x-0")
    executor.close()
    assert isinstance(outcome, Failed) and outcome.problem["status"] == 422


def test_nothing_listening_is_transient() -> None:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    executor = ItemExecutor(f"http://127.0.0.1:{port}", None, timeout_s=2)
    with pytest.raises(TransientError, match="failed"):
        executor.run("clip", "{}", "job-x-0")


def test_a_url_that_is_not_http_is_refused() -> None:
    with pytest.raises(ValueError, match="http"):
        ItemExecutor("ftp://nova", None, timeout_s=1)
