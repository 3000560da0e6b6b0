"""`POST /v1/animate`: text in, clip out. NOVA plans the script, the animator realizes it.

Planning is `POST /v1/scripts`' own work (`routes_scripts.plan_script`, in the `plan` lane), so
both routes check, default and plan a request the same way. The script then goes to the animator's
`POST /v1/clips` through the client on `app.state.animator_client` (`nova.animator_client`), with
this request's id as `X-Request-ID`. The clip comes back streamed as the animator sends it (never
held whole in NOVA), with the animator's content type, Content-Length and Content-Disposition,
and the planning step's headers (`X-Speech-Format`, `X-Timing-Source`, ...):
`speech` may be plain text (`{"format": "text", ...}`), as for `/v1/scripts`.

Errors besides those of `/v1/scripts` (each RFC 9457 problem+json):

* the animator refused the request (4xx): the same status, title and detail, since the cause is
  the caller's input; `errors` points at `/animation/...` where the animator named an option,
  and the animator's whole problem is the extension member `upstream`;
* the animator failed (5xx): 502, the upstream detail quoted and its problem in `upstream`;
* the animator answered nothing within the clip's deadline (`nova.animator_deadline`): 504;
  the connection broke before the clip's head, also when repeated once: 502 (once the head
  has gone on, a break can only end the streamed clip short of its Content-Length);
* the animator cannot be reached (after the client's connect retries), or is busy (its own 503):
  503 with Retry-After. Errors never name the animator's address.
"""

from __future__ import annotations

import json
from typing import Annotated, Any, Final

from fastapi import APIRouter, Body, Request
from pydantic import Field
from starlette.background import BackgroundTask
from starlette.responses import Response, StreamingResponse

from gesture_schemas.clip import AnimationOptions
from gesture_schemas.problem import FieldError
from nova.animator_client import (
    AnimatorClient,
    AnimatorError,
    AnimatorProtocolError,
    AnimatorRejectedError,
    AnimatorTimeoutError,
    AnimatorUnreachableError,
)
from nova.animator_deadline import clip_deadline_s
from nova.api import routes_scripts
from nova.api.examples import ANIMATE_EXAMPLES
from nova.api.routes_scripts import JSON_MEDIA_TYPE, PLAN_LANE, ScriptRequest
from nova.api.routes_speakers import UNKNOWN_SPEAKER_DOC
from service_common import server_timing
from service_common.errors import ServiceError, ServiceUnavailableError
from service_common.openapi_media import CONTENT_DISPOSITION_HEADER, clip_content
from service_common.work_lanes import work_lane

ANIMATION_POINTER: Final = "/animation"
"""Where the animation options sit in NOVA's request body."""
_ENTITY_HEADERS: Final = frozenset({"content-type", "content-length", "content-disposition"})
OPTION_POINTERS: Final = frozenset(f"/{name}" for name in AnimationOptions.model_fields)
"""Pointers of a ClipRequest that are the caller's animation options."""


class AnimateRequest(ScriptRequest):
    """A request for a clip: what `/v1/scripts` takes, plus how to animate it."""

    animation: AnimationOptions = Field(
        default_factory=AnimationOptions,
        description="Realization mode, format, fps, character and the animator's seed.",
    )


class AnimatorUnavailableError(ServiceUnavailableError):
    title = "Animator Unavailable"


class BadGatewayError(ServiceError):
    status = 502
    title = "Bad Gateway"


class GatewayTimeoutError(ServiceError):
    status = 504
    title = "Gateway Timeout"


def clip_request_json(script_json: bytes, animation: AnimationOptions) -> bytes:
    """The ClipRequest JSON of a script's JSON bytes and the animation options.

    The script's bytes are spliced in as they are, not parsed and dumped again: a long script
    is tens of kilobytes. The options always serialize to a non-empty object (`mode`, `format`,
    `fps` and `character` have defaults), so its opening brace can be replaced by the script.
    """
    options = animation.model_dump_json(exclude_none=True).encode("utf-8")
    return b'{"script":' + script_json + b"," + options[1:]


def _caller_errors(problem: dict[str, Any]) -> list[FieldError] | None:
    """The animator's field errors that point at the caller's options, as NOVA pointers."""
    found = []
    for error in problem.get("errors") or ():
        if not isinstance(error, dict):
            continue
        pointer, detail = error.get("pointer"), error.get("detail")
        if not isinstance(pointer, str) or not isinstance(detail, str):
            continue
        head = "/" + pointer.lstrip("/").split("/", 1)[0]
        if head in OPTION_POINTERS:
            found.append(FieldError(pointer=ANIMATION_POINTER + pointer, detail=detail))
    return found or None


def as_problem(error: AnimatorError, client: AnimatorClient) -> ServiceError:
    """The problem NOVA answers for an animator failure (module docstring)."""
    if isinstance(error, AnimatorUnreachableError):
        return AnimatorUnavailableError(
            error.detail, retry_after_s=client.settings.retry_after_s, attempts=error.attempts
        )
    if isinstance(error, AnimatorTimeoutError):
        return GatewayTimeoutError(error.detail)
    if isinstance(error, AnimatorProtocolError):
        return BadGatewayError(error.detail)
    if isinstance(error, AnimatorRejectedError):
        headers = {"Retry-After": error.retry_after} if error.retry_after else None
        if error.status == 503:
            return AnimatorUnavailableError(
                f"The animator is busy: {error.detail}",
                headers={"Retry-After": error.retry_after or "1"},
            )
        if error.status >= 500:
            return BadGatewayError(
                f"The animator failed to animate the script ({error.status}): {error.detail}",
                headers=headers,
                upstream=error.problem,
            )
        title = error.problem.get("title")
        return ServiceError(
            error.detail,
            status=error.status,
            title=title if isinstance(title, str) and title else None,
            errors=_caller_errors(error.problem),
            headers=headers,
            upstream=error.problem,
        )
    return BadGatewayError(error.detail)


def _animator_client(request: Request) -> AnimatorClient:
    client: AnimatorClient | None = getattr(request.app.state, "animator_client", None)
    if client is None:
        raise ServiceUnavailableError("The animator client is not set up yet.", retry_after_s=1)
    return client


router = APIRouter(prefix="/v1", tags=["animate"])

_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The clip with the animator's content type, as a file to save.",
        "content": clip_content(),
        "headers": {"Content-Disposition": CONTENT_DISPOSITION_HEADER},
    },
    404: UNKNOWN_SPEAKER_DOC,
    413: {"description": "More words or a longer speech than the server accepts."},
    422: {"description": "Invalid speech or options, or the animator refused them."},
    502: {"description": "The animator failed; its problem is in `upstream`."},
    503: {
        "description": "The animator cannot be reached or is busy, or planning is at its "
        "limit; try again after Retry-After."
    },
    504: {"description": "The animator did not deliver the clip within its deadline."},
}


@router.post(
    "/animate",
    response_class=Response,
    responses=_RESPONSES,
    summary="Plan gestures for tagged speech and animate them: text in, clip out (§5, §6)",
)
async def animate(
    body: Annotated[AnimateRequest, Body(openapi_examples=ANIMATE_EXAMPLES)], request: Request
) -> Response:
    """Plan a script as `POST /v1/scripts` does, then have the animator realize it."""
    # The number of these requests in flight is bounded before their body is read (the
    # `animate` gate of `nova.api.app`); the plan lane bounds the planning part.
    client = _animator_client(request)
    planned = await work_lane(request, PLAN_LANE).run(
        request, routes_scripts.plan_script, body, request, JSON_MEDIA_TYPE
    )
    script_json = bytes(planned.body)
    deadline_s = clip_deadline_s(
        float(json.loads(script_json)["duration"]),
        body.animation,
        cap_s=client.settings.read_timeout_s,
    )
    try:
        with server_timing.timed("animator"):  # to the clip's head: its body streams after
            clip = await client.open_clip(
                clip_request_json(script_json, body.animation), deadline_s=deadline_s
            )
    except AnimatorError as error:
        raise as_problem(error, client) from error
    # The planning step's own headers (which speech input, estimated or measured timing).
    headers = {
        name: value
        for name, value in planned.headers.items()
        if name.lower() not in _ENTITY_HEADERS
    }
    if clip.content_disposition is not None:
        headers["Content-Disposition"] = clip.content_disposition
    if clip.content_length is not None:
        headers["Content-Length"] = clip.content_length
    # Streamed as it arrives (`nova.animator_client`, "Streaming"); the connection to the
    # animator is released when the body ends, and also if the client leaves first.
    return StreamingResponse(
        clip.chunks(),
        media_type=clip.media_type,
        headers=headers,
        background=BackgroundTask(clip.aclose),
    )
