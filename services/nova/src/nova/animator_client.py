"""NOVA's client of the animator's `POST /v1/clips`: one `httpx.AsyncClient` per app.

The client is opened in NOVA's `lifespan` (`open_animator_client`) and kept on
`app.state.animator_client`; every request passes the current request id on as `X-Request-ID`.

Deadline: each clip request has one (`deadline_s`, from `nova.animator_deadline`: it follows
the clip's length, mode, format and fps), covering every attempt; when it passes, the call
fails with AnimatorTimeoutError (NOVA answers 504), so a hung animator holds no caller longer
than its clip deserves.

Retries: a failure to *connect* (`httpx.ConnectError`, `httpx.ConnectTimeout`) is retried, at
most `connect_attempts` attempts in all, sleeping `retry_backoff_s * 2**k` before attempt
k + 1: such a request never reached the animator. A connection that was reset before any answer
came (`httpx.ReadError`, `httpx.RemoteProtocolError`, `httpx.WriteError`: the animator worker
died, say) is retried once more: `POST /v1/clips` is deterministic (same request, same bytes),
so doing it twice is harmless. A request the animator answered (any status) is never retried,
nor is one that timed out.

Streaming: `open_clip` returns once the animator's response head is in (`ClipStream`); its
body is passed on chunk by chunk (`ClipStream.chunks`) as it arrives, never held whole: a 10 s
.glb is 1.4 MB, and reading it into one bytes object, then writing that to NOVA's client, cost
NOVA a copy and a burst of event-loop time per request. The clip's deadline covers the head; each
read of the body has the rest of it. Once the head has gone on to NOVA's client, a break in the
body can only end that response early (its Content-Length tells the client it is short).

Reads: the body is read up to `CLIP_READ_BYTES` at a time rather than httpcore's 64 KiB. Each
read is a pass of NOVA's event loop that, while a plan thread of the same worker runs, first
waits for the GIL; a 1.4 MB clip took 22 or more of them. Alternated runs of `python -m bench
--only animate` (session 8), four clients, 64 KiB against larger reads: three pairs at 256 KiB,
500-507 against 511-557 clip s per wall s (the services' CPU per request 34.8-35.3 against
32.3-35.5 ms); three pairs at 1 MiB, 504-540 against 550-598 (32.5-35.8 against 30.5-31.0 ms).

Errors name the animator's address only in the log, never in what NOVA's callers see.

Probe: `probe()` asks the animator's `/readyz` (NOVA's lifespan calls it every
`probe_interval_s`); `reachable` says what the last probe found, for NOVA's `/readyz`.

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
import time
from collections.abc import AsyncIterator, Mapping
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from typing import Any, Final

import httpcore
import httpx
from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from service_common import server_timing
from service_common.request_id import REQUEST_ID_HEADER, current_request_id

logger = logging.getLogger(__name__)

CLIPS_PATH: Final = "/v1/clips"
MAX_ECHOED_BODY_CHARS: Final = 500
"""How much of a non-problem error body is kept for the caller."""
RETRIED_ERRORS: Final = (httpx.ConnectError, httpx.ConnectTimeout)
"""Failures before the request was sent: retried up to `connect_attempts` times."""
RESET_ERRORS: Final = (httpx.ReadError, httpx.WriteError, httpx.RemoteProtocolError)
"""The connection broke before an answer: retried once (the call is idempotent)."""
RESET_RETRIES: Final = 1
PROBE_TIMEOUT_S: Final = 2.0


class AnimatorClientSettings(BaseSettings):
    """How NOVA talks to the animator; `NOVA_ANIMATOR_CONNECT_TIMEOUT_S` and so on.

    The animator's address itself is `NovaSettings.animator_url` (`ANIMATOR_URL`).
    """

    model_config = SettingsConfigDict(env_prefix="NOVA_ANIMATOR_", extra="ignore", frozen=True)

    connect_timeout_s: float = Field(
        default=2.0, gt=0, le=60, allow_inf_nan=False, description="Seconds to open a connection."
    )
    read_timeout_s: float = Field(
        default=600.0,
        gt=0,
        le=3600,
        allow_inf_nan=False,
        description="The longest deadline of any clip: each clip's own deadline follows its "
        "length, mode, format and fps (`nova.animator_deadline`) and is capped here.",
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
    api_key: str | None = Field(
        default=None, description="API key NOVA presents to the animator (its api_keys)."
    )
    probe_interval_s: float = Field(
        default=2.0, gt=0, le=600, allow_inf_nan=False, description="Seconds between probes."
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


@dataclass(frozen=True)
class ClipStream:
    """A clip whose head has come from the animator and whose body is still arriving."""

    media_type: str
    content_disposition: str | None
    content_length: str | None
    """The animator's Content-Length, passed on so NOVA's client can tell a short body."""
    attempts: int
    response: httpx.Response = field(repr=False)
    deadline_at_s: float = field(repr=False)
    """`time.monotonic()` by which the whole body must have come."""

    async def chunks(self) -> AsyncIterator[bytes]:
        """The body's bytes as they arrive; the connection goes back to the pool at the end
        (also when the caller stops early). A break is AnimatorProtocolError, a stall past the
        deadline AnimatorTimeoutError."""
        try:
            async for chunk in self.response.aiter_raw():
                # Checked before a chunk goes on, never after the last: a client that has every
                # byte may already be sending its next request on the connection, which an
                # error here would close under it.
                if time.monotonic() > self.deadline_at_s:
                    raise AnimatorTimeoutError(
                        "The animator did not deliver the whole clip within its deadline."
                    )
                yield chunk
        except httpx.TimeoutException as error:
            raise AnimatorTimeoutError(
                f"The animator stalled while sending the clip ({type(error).__name__})."
            ) from error
        except httpx.TransportError as error:
            raise AnimatorProtocolError(
                f"The connection to the animator broke while it sent the clip "
                f"({type(error).__name__})."
            ) from error
        finally:
            await self.response.aclose()

    async def read(self) -> bytes:
        """The whole body (for callers that need it at once)."""
        return b"".join([chunk async for chunk in self.chunks()])

    async def aclose(self) -> None:
        await self.response.aclose()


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


CLIP_READ_BYTES: Final = 256 * 1024
"""Most bytes one read of the animator's answer takes (module docstring, "Reads"): asyncio's
own largest read of a socket (`selector_events._SelectorTransport.max_size`); 1 MiB and 4 MiB
measured the same."""


def read_in_large_pieces() -> None:
    """Make httpcore's HTTP/1.1 connections read up to `CLIP_READ_BYTES` at a time. httpcore
    has no option for it, only the class attribute its connections read; every httpx client of
    this process then reads so, which costs nothing but the size of one read's buffer."""
    connection = httpcore.AsyncHTTP11Connection
    connection.READ_NUM_BYTES = max(connection.READ_NUM_BYTES, CLIP_READ_BYTES)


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
        read_in_large_pieces()
        # trust_env=False: a proxy named in the environment must not sit between the services.
        self._http = httpx.AsyncClient(
            base_url=self.base_url,
            timeout=self.settings.timeout(),
            transport=transport,
            trust_env=False,
        )
        self.reachable: bool | None = None
        """What the last `probe()` found; None before the first."""

    async def probe(self) -> bool:
        """Whether the animator's `/readyz` answers 200 now (also stored in `reachable`)."""
        try:
            response = await self._http.get(
                "/readyz", headers=self._auth_headers(), timeout=PROBE_TIMEOUT_S
            )
            self.reachable = response.status_code == 200
        except httpx.HTTPError:
            self.reachable = False
        return self.reachable

    def _auth_headers(self) -> dict[str, str]:
        key = self.settings.api_key
        return {"authorization": f"Bearer {key}"} if key else {}

    async def aclose(self) -> None:
        await self._http.aclose()

    async def __aenter__(self) -> AnimatorClient:
        return self

    async def __aexit__(self, *_exc: object) -> None:
        await self.aclose()

    async def open_clip(
        self, clip_request_json: bytes, *, deadline_s: float | None = None
    ) -> ClipStream:
        """POST a ClipRequest (its JSON bytes) to `/v1/clips`: the clip as it streams in
        (module docstring), or an AnimatorError.

        `deadline_s` bounds the whole call, every attempt included (default `read_timeout_s`).
        """
        headers = {"content-type": "application/json", "accept": "*/*", **self._auth_headers()}
        request_id = current_request_id()
        if request_id is not None:
            headers[REQUEST_ID_HEADER] = request_id
        deadline_s = min(deadline_s or self.settings.read_timeout_s, self.settings.read_timeout_s)
        deadline_at_s = time.monotonic() + deadline_s
        try:
            async with asyncio.timeout(deadline_s):
                response, attempts = await self._send_with_retries(
                    clip_request_json, headers, deadline_s
                )
                if not response.is_success:  # a problem: small, read whole to map it
                    try:
                        await response.aread()
                    except httpx.TransportError as error:
                        raise AnimatorProtocolError(
                            f"The connection to the animator broke while it sent its error "
                            f"({type(error).__name__})."
                        ) from error
                    finally:
                        await response.aclose()
        except TimeoutError:
            logger.warning(
                "The animator at %s gave no clip within %.1f s", self.base_url, deadline_s,
                extra={"animator_url": self.base_url, "deadline_s": deadline_s},
            )  # fmt: skip
            raise AnimatorTimeoutError(
                f"The animator did not deliver the clip within its deadline of {deadline_s:.1f} s "
                "(it follows the clip's length, mode, format and fps). A shorter clip, or "
                "kinematic mode, is faster."
            ) from None
        # Where the animator's time went (queue, realize, encode) joins this request's timing.
        server_timing.record_upstream("animator", response.headers.get("server-timing"))
        if not response.is_success:
            raise _rejected(response)
        return ClipStream(
            media_type=response.headers.get("content-type", "application/octet-stream"),
            content_disposition=response.headers.get("content-disposition"),
            content_length=response.headers.get("content-length"),
            attempts=attempts,
            response=response,
            deadline_at_s=deadline_at_s,
        )

    async def _send_with_retries(
        self, content: bytes, headers: Mapping[str, str], deadline_s: float
    ) -> tuple[httpx.Response, int]:
        attempts = self.settings.connect_attempts
        attempt = resets = 0
        timeout = httpx.Timeout(
            connect=self.settings.connect_timeout_s,
            read=deadline_s,
            write=self.settings.write_timeout_s,
            pool=self.settings.pool_timeout_s,
        )
        while True:
            attempt += 1
            try:
                request = self._http.build_request(
                    "POST", CLIPS_PATH, content=content, headers=headers, timeout=timeout
                )
                # stream=True: back at the response head, the body is read as it is passed on.
                return await self._http.send(request, stream=True), attempt
            except RETRIED_ERRORS as error:
                self._log_failure(error, attempt)
                if attempt >= attempts + resets:
                    raise AnimatorUnreachableError(
                        f"The animator cannot be reached ({type(error).__name__}) after "
                        f"{attempt} attempt{'s' if attempt > 1 else ''}; it may be restarting. "
                        "If this lasts, check that it runs and that ANIMATOR_URL is right.",
                        attempts=attempt,
                    ) from error
                await asyncio.sleep(self.settings.retry_backoff_s * 2 ** (attempt - 1 - resets))
            except httpx.TimeoutException as error:
                self._log_failure(error, attempt)
                raise AnimatorTimeoutError(
                    f"The animator did not answer in time ({type(error).__name__}; deadline "
                    f"{deadline_s:.1f} s). A shorter clip, or kinematic mode, is faster."
                ) from error
            except RESET_ERRORS as error:
                self._log_failure(error, attempt)
                if resets >= RESET_RETRIES:
                    raise AnimatorProtocolError(
                        f"The connection to the animator broke before it answered "
                        f"({type(error).__name__}), also when the request was repeated."
                    ) from error
                resets += 1
            except httpx.TransportError as error:
                self._log_failure(error, attempt)
                raise AnimatorProtocolError(
                    f"The connection to the animator failed after the request was sent "
                    f"({type(error).__name__})."
                ) from error

    def _log_failure(self, error: Exception, attempt: int) -> None:
        logger.warning(
            "Calling the animator at %s failed (attempt %d): %s: %s",
            self.base_url,
            attempt,
            type(error).__name__,
            error or "no detail",
            extra={"animator_url": self.base_url, "attempt": attempt},
        )

    async def fetch(self, path: str, accept: str) -> Clip:
        """GET `path` (a character list, an avatar's .vrm) from the animator: the body as it
        sent it, or an AnimatorError as for `create_clip`. Connect failures are retried the
        same way (a GET is safe to repeat)."""
        headers = {"accept": accept, **self._auth_headers()}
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
        return _clip_of(response, attempt)


def _clip_of(response: httpx.Response, attempts: int) -> Clip:
    """The animator's answer as a Clip, or its problem raised as AnimatorRejectedError."""
    if response.is_success:
        return Clip(
            content=response.content,
            media_type=response.headers.get("content-type", "application/octet-stream"),
            content_disposition=response.headers.get("content-disposition"),
            attempts=attempts,
        )
    raise _rejected(response)


def _rejected(response: httpx.Response) -> AnimatorRejectedError:
    """The animator's error answer (its body read) as an AnimatorRejectedError."""
    problem = _problem_of(response)
    return AnimatorRejectedError(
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
