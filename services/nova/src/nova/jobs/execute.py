"""Run one item: ask NOVA's public API for it over HTTP.

The worker sends the item's body to `POST /v1/animate` (a clip) or `POST /v1/scripts` (a
script) of the NOVA at `NOVA_URL`, exactly as a client would, so an item is validated, planned
and animated by the same code as a direct request and gives the same bytes; the worker needs no
profile volume and no animator address of its own.

Outcomes: `Succeeded` (the bytes and their media type), `Failed` (a problem the caller must
fix: any 4xx but 408 and 429), or `TransientError` raised (NOVA or the animator overloaded,
down or slow: 408, 429, 5xx, a connection failure), which the task retries with backoff.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Final

import httpx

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


class ItemExecutor:
    """One HTTP client to NOVA per worker process (thread-safe, connections pooled)."""

    def __init__(self, nova_url: str, api_key: str | None, timeout_s: float) -> None:
        headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self.client = httpx.Client(
            base_url=nova_url.rstrip("/"),
            headers=headers,
            timeout=httpx.Timeout(timeout_s, connect=5.0),
            trust_env=False,  # NOVA is on our own network: never through a proxy
        )

    def run(self, kind: ItemKind, body_json: str, request_id: str) -> Succeeded | Failed:
        try:
            response = self.client.post(
                PATHS[kind],
                content=body_json.encode("utf-8"),
                headers={"Content-Type": "application/json", "X-Request-ID": request_id},
            )
        except httpx.TransportError as error:
            raise TransientError(f"NOVA at {self.client.base_url} failed: {error!r}") from error
        if response.status_code == 200:
            media_type = response.headers.get("content-type", "application/octet-stream")
            return Succeeded(
                response.content,
                media_type.split(";")[0].strip(),
                response.headers.get("content-disposition"),
            )
        if response.status_code in RETRIED_STATUSES:
            raise TransientError(f"NOVA answered {response.status_code}: {response.text[:300]}")
        return Failed(_problem(response))

    def close(self) -> None:
        self.client.close()


def _problem(response: httpx.Response) -> dict[str, Any]:
    try:
        problem = json.loads(response.content)
    except ValueError:
        problem = None
    if not isinstance(problem, dict):
        problem = {"title": "Item failed", "detail": response.text[:500]}
    problem.setdefault("status", response.status_code)
    return problem
