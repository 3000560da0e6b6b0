"""Run one item: ask NOVA's public API for it over HTTP.

The worker sends the item's body to `POST /v1/animate` (a clip) or `POST /v1/scripts` (a
script) of the NOVA at `NOVA_URL`, exactly as a client would, so an item is validated, planned
and animated by the same code as a direct request and gives the same bytes; the worker needs no
profile volume and no animator address of its own.

Outcomes: `Succeeded` (the bytes and their media type), `Failed` (a problem the caller must
fix: any 4xx but 408 and 429), or `TransientError` raised (NOVA or the animator overloaded,
down or slow: 408, 429, 5xx, a connection failure), which the task retries with backoff.

The client is the standard library's `http.client`, one keep-alive connection per worker
thread: an item's answer is a whole clip (1.4 MB for 10 s of speech) that the worker only stores,
and httpx spent 3.0 ms of CPU reading such an answer where `http.client` spends 0.5 ms (100
posts of a 1.4 MB answer on loopback, in one run); the job worker's CPU per item above a direct
request was 8-11 ms. A request on a kept connection that the server closed meanwhile (its
keep-alive ran out) is sent once more on a new connection: the items are deterministic, so
sending one twice gives the same bytes.
"""

from __future__ import annotations

import http.client
import json
import threading
import urllib.parse
from dataclasses import dataclass
from typing import Any, Final

from nova.jobs.store import ItemKind

PATHS: Final[dict[str, str]] = {"clip": "/v1/animate", "script": "/v1/scripts"}
RETRIED_STATUSES: Final = frozenset({408, 429, 500, 502, 503, 504})
EXTENSIONS: Final[dict[str, str]] = {
    "model/gltf-binary": "glb",
    "application/json": "json",
    "text/x-gesture-script": "txt",
    "application/x-bvh": "bvh",
    "image/png": "png",
    "video/mp4": "mp4",
}


@dataclass(frozen=True)
class Succeeded:
    content: bytes
    media_type: str
    content_disposition: str | None

    @property
    def extension(self) -> str:
        return EXTENSIONS.get(self.media_type, "bin")


@dataclass(frozen=True)
class Failed:
    problem: dict[str, Any]


class TransientError(Exception):
    """NOVA or the animator could not do the item now; trying again later may succeed."""


CONNECT_TIMEOUT_S: Final = 5.0


@dataclass(frozen=True)
class _Answer:
    status: int
    headers: http.client.HTTPMessage
    content: bytes

    @property
    def text(self) -> str:
        return self.content.decode("utf-8", errors="replace")


class ItemExecutor:
    """The worker's HTTP client to NOVA: one keep-alive connection per thread (the worker's
    threads pool runs items on several), never through a proxy (NOVA is on our own network).

    `timeout_s` bounds each wait for NOVA (connecting: at most `CONNECT_TIMEOUT_S`)."""

    def __init__(self, nova_url: str, api_key: str | None, timeout_s: float) -> None:
        url = urllib.parse.urlsplit(nova_url.rstrip("/"))
        if url.scheme not in ("http", "https") or not url.hostname:
            raise ValueError(f"NOVA_URL must be an http(s) URL, got {nova_url!r}")
        self.base_url = nova_url.rstrip("/")
        self._https = url.scheme == "https"
        self._host, self._port, self._prefix = url.hostname, url.port, url.path
        self._timeout_s = timeout_s
        self._headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self._local = threading.local()
        self._lock = threading.Lock()
        self._connections: list[http.client.HTTPConnection] = []

    def run(self, kind: ItemKind, body_json: str, request_id: str) -> Succeeded | Failed:
        headers = {
            **self._headers,
            "Content-Type": "application/json",
            "X-Request-ID": request_id,
        }
        answer = self._post(self._prefix + PATHS[kind], body_json.encode("utf-8"), headers)
        if answer.status == 200:
            media_type = answer.headers.get("content-type", "application/octet-stream")
            return Succeeded(
                answer.content,
                media_type.split(";")[0].strip(),
                answer.headers.get("content-disposition"),
            )
        if answer.status in RETRIED_STATUSES:
            raise TransientError(f"NOVA answered {answer.status}: {answer.text[:300]}")
        return Failed(_problem(answer))

    def _post(self, path: str, body: bytes, headers: dict[str, str]) -> _Answer:
        connection: http.client.HTTPConnection | None = getattr(self._local, "connection", None)
        reused = connection is not None
        for _attempt in range(2):
            if connection is None:
                connection = self._connect()
            try:
                connection.request("POST", path, body=body, headers=headers)
                response = connection.getresponse()
                answer = _Answer(response.status, response.headers, response.read())
            except (OSError, http.client.HTTPException) as error:
                self._drop(connection)
                connection = None
                if reused and isinstance(error, _STALE_CONNECTION):
                    reused = False  # the server closed the kept connection: once more, anew
                    continue
                raise TransientError(f"NOVA at {self.base_url} failed: {error!r}") from error
            if response.will_close:
                self._drop(connection)
            return answer
        raise AssertionError("unreachable: the second attempt returns or raises")

    def _connect(self) -> http.client.HTTPConnection:
        kind = http.client.HTTPSConnection if self._https else http.client.HTTPConnection
        connection = kind(self._host, self._port, timeout=CONNECT_TIMEOUT_S)
        try:
            connection.connect()
        except OSError as error:
            connection.close()
            raise TransientError(f"NOVA at {self.base_url} failed: {error!r}") from error
        assert connection.sock is not None
        connection.sock.settimeout(self._timeout_s)
        self._local.connection = connection
        with self._lock:
            self._connections.append(connection)
        return connection

    def _drop(self, connection: http.client.HTTPConnection) -> None:
        connection.close()
        if getattr(self._local, "connection", None) is connection:
            self._local.connection = None
        with self._lock:
            if connection in self._connections:
                self._connections.remove(connection)

    def close(self) -> None:
        with self._lock:
            connections, self._connections = self._connections, []
        for connection in connections:
            connection.close()


_STALE_CONNECTION: Final = (
    http.client.RemoteDisconnected,
    ConnectionResetError,
    BrokenPipeError,
    ConnectionAbortedError,
)
"""What a request on a kept connection the server has closed meets."""


def _problem(answer: _Answer) -> dict[str, Any]:
    try:
        problem = json.loads(answer.content)
    except ValueError:
        problem = None
    if not isinstance(problem, dict):
        problem = {"title": "Item failed", "detail": answer.text[:500]}
    problem.setdefault("status", answer.status)
    return problem
