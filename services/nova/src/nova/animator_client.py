"""NOVA's client of the animator's `POST /v1/clips`: one `httpx.AsyncClient` per app.

The client is opened in NOVA's `lifespan` (`open_animator_client`) and kept on
`app.state.animator_client`; every request passes the current request id on as `X-Request-ID`.

Retries: only a failure to *connect* (`httpx.ConnectError`, `httpx.ConnectTimeout`) is retried,
at most `connect_attempts` attempts in all, sleeping `retry_backoff_s * 2**k` before attempt
k + 1. Such a request never reached the animator, so repeating it cannot do the work twice. A
request the animator answered (any status) is never retried, nor is one that timed out or broke
after it was sent (the animator may be working on it).

The errors, one root::

    AnimatorError                    the animator did not deliver a clip
    ├── AnimatorUnreachableError     no connection after every attempt (NOVA answers 503)
    ├── AnimatorTimeoutError         connected, but no complete answer in time (504)
    ├── AnimatorProtocolError        the connection broke or the answer was not HTTP (502)
    └── AnimatorRejectedError        the animator answered with an error status; `status` and
                                     `problem` (its RFC 9457 body, or a stand-in) say what
"""

from __future__ import annotations

import asyncio
import json
import logging
from collections.abc import AsyncIterator, Mapping
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from typing import Any, Final

import httpx
from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from service_common.request_id import REQUEST_ID_HEADER, current_request_id

logger = logging.getLogger(__name__)

CLIPS_PATH: Final = "/v1/clips"
MAX_ECHOED_BODY_CHARS: Final = 500
"""How much of a non-problem error body is kept for the caller."""
RETRIED_ERRORS: Final = (httpx.ConnectError, httpx.ConnectTimeout)
"""Failures before the request was sent: the only ones that are retried."""


class AnimatorClientSettings(BaseSettings):
    """How NOVA talks to the animator; `NOVA_ANIMATOR_CONNECT_TIMEOUT_S` and so on.

    The animator's address itself is `NovaSettings.animator_url` (`ANIMATOR_URL`).
    """

    model_config = SettingsConfigDict(env_prefix="NOVA_ANIMATOR_", extra="ignore", frozen=True)

    connect_timeout_s: float = Field(
        default=2.0, gt=0, le=60, allow_inf_nan=False, description="Seconds to open a connection."
    )
    read_timeout_s: float = Field(
        default=120.0,
        gt=0,
        le=3600,
        allow_inf_nan=False,
        description="Seconds to wait for each read of the answer (a long dynamic clip takes time).",
    )
    write_timeout_s: float = Field(
        default=30.0, gt=0, le=600, allow_inf_nan=False, description="Seconds to send the request."
    )
    pool_timeout_s: float = Field(
        default=10.0,
        gt=0,
        le=600,
        allow_inf_nan=False,
        description="Seconds to wait for a free connection of the pool.",
    )
    connect_attempts: int = Field(
        default=3, ge=1, le=10, description="Attempts in all when the connection fails."
    )
    retry_backoff_s: float = Field(
        default=0.1,
        ge=0,
        le=10,
        allow_inf_nan=False,
        description="Sleep before the second attempt; doubled before each further one.",
    )
    retry_after_s: float = Field(
        default=5.0,
        ge=0,
        le=3600,
        allow_inf_nan=False,
        description="Retry-After sent to NOVA's caller when the animator is unreachable.",
    )

    def timeout(self) -> httpx.Timeout:
        return httpx.Timeout(
            connect=self.connect_timeout_s,
            read=self.read_timeout_s,
            write=self.write_timeout_s,
            pool=self.pool_timeout_s,
        )


class AnimatorError(Exception):
    """The animator did not deliver a clip; `detail` says why, for a person."""

    def __init__(self, detail: str) -> None:
        super().__init__(detail)
        self.detail = detail


class AnimatorUnreachableError(AnimatorError):
    """No connection to the animator after `attempts` attempts."""

    def __init__(self, detail: str, *, attempts: int) -> None:
        super().__init__(detail)
        self.attempts = attempts


class AnimatorTimeoutError(AnimatorError):
    """Connected, but the animator did not answer completely in time."""


class AnimatorProtocolError(AnimatorError):
    """The connection broke mid-answer, or what came back was not valid HTTP."""


class AnimatorRejectedError(AnimatorError):
    """The animator answered with an error status.

    `problem` is its RFC 9457 body when it sent one, else a stand-in with `status`, `title` and
    the start of the body as `body`. `retry_after` is its Retry-After header, if any.
    """

    def __init__(
        self, detail: str, *, status: int, problem: Mapping[str, Any], retry_after: str | None
    ) -> None:
        super().__init__(detail)
        self.status = status
        self.problem = dict(problem)
        self.retry_after = retry_after


@dataclass(frozen=True)
class Clip:
    """A clip as the animator sent it."""

    content: bytes = field(repr=False)
    media_type: str
    content_disposition: str | None
    attempts: int
    """Attempts it took (1 unless connecting failed first)."""


def _problem_of(response: httpx.Response) -> dict[str, Any]:
    """The animator's problem body, or a stand-in naming the status and the body's start."""
    media_type = response.headers.get("content-type", "").split(";", 1)[0].strip().lower()
    if media_type in (PROBLEM_MEDIA_TYPE, "application/json"):
        try:
            document = json.loads(response.content)
        except (json.JSONDecodeError, UnicodeDecodeError):
            document = None
        if isinstance(document, dict) and isinstance(document.get("detail"), str):
            return document
    return {
        "status": response.status_code,
        "title": response.reason_phrase or "Error",
        "detail": f"The animator answered {response.status_code} without a problem body.",
        "body": response.text[:MAX_ECHOED_BODY_CHARS],
    }


class AnimatorClient:
    """Posts clip requests to the animator at `base_url` (see the module docstring)."""

    def __init__(
        self,
        base_url: str,
        settings: AnimatorClientSettings | None = None,
        *,
        transport: httpx.AsyncBaseTransport | None = None,
    ) -> None:
        """`transport` replaces the network (tests mount a fake animator with it)."""
        self.base_url = base_url.rstrip("/")
        self.settings = settings if settings is not None else AnimatorClientSettings()
        # trust_env=False: a proxy named in the environment must not sit between the services.
        self._http = httpx.AsyncClient(
            base_url=self.base_url,
            timeout=self.settings.timeout(),
            transport=transport,
            trust_env=False,
        )

    async def aclose(self) -> None:
        await self._http.aclose()

    async def __aenter__(self) -> AnimatorClient:
        return self

    async def __aexit__(self, *_exc: object) -> None:
        await self.aclose()

    async def create_clip(self, clip_request_json: bytes) -> Clip:
        """POST a ClipRequest (its JSON bytes) to `/v1/clips`; the clip, or an AnimatorError."""
        headers = {"content-type": "application/json", "accept": "*/*"}
        request_id = current_request_id()
        if request_id is not None:
            headers[REQUEST_ID_HEADER] = request_id
        response, attempts = await self._send_with_connect_retries(clip_request_json, headers)
        if response.is_success:
            return Clip(
                content=response.content,
                media_type=response.headers.get("content-type", "application/octet-stream"),
                content_disposition=response.headers.get("content-disposition"),
                attempts=attempts,
            )
        problem = _problem_of(response)
        raise AnimatorRejectedError(
            str(problem["detail"]),
            status=response.status_code,
            problem=problem,
            retry_after=response.headers.get("retry-after"),
        )

    async def _send_with_connect_retries(
        self, content: bytes, headers: Mapping[str, str]
    ) -> tuple[httpx.Response, int]:
        attempts = self.settings.connect_attempts
        attempt = 0
        while True:
            attempt += 1
            try:
                response = await self._http.post(CLIPS_PATH, content=content, headers=headers)
                return response, attempt
            except RETRIED_ERRORS as error:
                if attempt == attempts:
                    raise AnimatorUnreachableError(
                        f"The animator at {self.base_url} cannot be reached "
                        f"({type(error).__name__}: {error or 'no detail'}) after {attempts} "
                        f"attempt{'s' if attempts > 1 else ''}; is it running, and is "
                        "ANIMATOR_URL right?",
                        attempts=attempts,
                    ) from error
                delay_s = self.settings.retry_backoff_s * 2 ** (attempt - 1)
                logger.warning(
                    "Connecting to the animator failed (attempt %d of %d): %s; retrying in %.2f s",
                    attempt,
                    attempts,
                    type(error).__name__,
                    delay_s,
                    extra={"animator_url": self.base_url, "attempt": attempt},
                )
                await asyncio.sleep(delay_s)
            except httpx.TimeoutException as error:
                raise AnimatorTimeoutError(
                    f"The animator at {self.base_url} did not answer in time "
                    f"({type(error).__name__}; read timeout {self.settings.read_timeout_s:g} s, "
                    "setting NOVA_ANIMATOR_READ_TIMEOUT_S). A shorter clip, or kinematic mode, "
                    "is faster."
                ) from error
            except httpx.TransportError as error:
                raise AnimatorProtocolError(
                    f"The connection to the animator at {self.base_url} failed after the "
                    f"request was sent ({type(error).__name__}: {error or 'no detail'})."
                ) from error

    async def fetch(self, path: str, accept: str) -> Clip:
        """GET `path` (a character list, an avatar's .vrm) from the animator: the body as it
        sent it, or an AnimatorError as for `create_clip`. Connect failures are retried the
        same way (a GET is safe to repeat)."""
        headers = {"accept": accept}
        request_id = current_request_id()
        if request_id is not None:
            headers[REQUEST_ID_HEADER] = request_id
        attempt = 0
        while True:
            attempt += 1
            try:
                response = await self._http.get(path, headers=headers)
                break
            except RETRIED_ERRORS as error:
                if attempt == self.settings.connect_attempts:
                    raise AnimatorUnreachableError(
                        f"The animator cannot be reached ({type(error).__name__}) after "
                        f"{attempt} attempt{'s' if attempt > 1 else ''}; is it running, and is "
                        "ANIMATOR_URL right?",
                        attempts=attempt,
                    ) from error
                await asyncio.sleep(self.settings.retry_backoff_s * 2 ** (attempt - 1))
            except httpx.TimeoutException as error:
                raise AnimatorTimeoutError(
                    f"The animator did not answer GET {path} in time ({type(error).__name__})."
                ) from error
            except httpx.TransportError as error:
                raise AnimatorProtocolError(
                    f"The connection to the animator failed during GET {path} "
                    f"({type(error).__name__})."
                ) from error
        if response.is_success:
            return Clip(
                content=response.content,
                media_type=response.headers.get("content-type", "application/octet-stream"),
                content_disposition=response.headers.get("content-disposition"),
                attempts=attempt,
            )
        problem = _problem_of(response)
        raise AnimatorRejectedError(
            str(problem["detail"]),
            status=response.status_code,
            problem=problem,
            retry_after=response.headers.get("retry-after"),
        )


@asynccontextmanager
async def open_animator_client(
    base_url: str,
    settings: AnimatorClientSettings | None = None,
    *,
    transport: httpx.AsyncBaseTransport | None = None,
) -> AsyncIterator[AnimatorClient]:
    """An AnimatorClient that is closed on exit (use in the app's lifespan)."""
    client = AnimatorClient(base_url, settings, transport=transport)
    try:
        yield client
    finally:
        await client.aclose()
