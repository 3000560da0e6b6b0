"""`POST /v1/clips`: a gesture script in, an animated clip out (glb, bvh, json, png or mp4).

The body is either a `ClipRequest` (`application/json`) or the paper's text form of a script
(`text/x-gesture-script`, appendix), whose options then come as query parameters. Order of
checks: media type; JSON syntax; the script's `schema_version` major (before model validation,
so a newer major hears about its version, not about unknown fields); the contract models; the
mode (only modes whose realizer is present are accepted); the character; the clip length against
`max_clip_s` (`max_dynamic_clip_s` for dynamic, `max_video_s` and `max_video_frames` for mp4);
every lexeme animated. Each failure is a 4xx problem naming the field by JSON pointer.

Realization and encoding run in one of the app's work lanes (`service_common.work_lanes`):
`render` for png and mp4, else `dynamic` or `kinematic` by mode. A full lane answers 503 with
Retry-After at once; a client that disconnects stops its work (the simulation and the renderer
check between chunks and frames).
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from typing import Annotated, Any, Literal, cast

from fastapi import APIRouter, Depends, Query, Request
from fastapi.concurrency import run_in_threadpool
from pydantic import ValidationError
from starlette.responses import Response

from animator.api.character_lookup import (
    AvatarStoreDep,
    FoundCharacter,
    UnknownCharacterIdError,
    find_character,
)
from animator.api.examples import CLIP_EXAMPLES, CUP_TEXT_SCRIPT
from animator.character.avatar_store import AvatarStore
from animator.character.character import Character, character_ids
from animator.export.clip_formats import FILE_EXTENSIONS, encode_clip
from animator.motion.sampled import SampledMotion
from animator.planning import realize_kinematic
from animator.settings import AnimatorSettings
from animator.sim import realize_dynamic
from animator.sim.characters import register_avatar
from gesture_schemas import (
    CLIP_MEDIA_TYPES,
    DEFAULT_FPS,
    KNOWN_VERSIONS,
    MAX_FPS,
    MIN_FPS,
    AnimationOptions,
    ClipFormat,
    ClipRequest,
    FieldError,
    GestureScript,
    RealizationMode,
    UnsupportedVersionError,
    check_schema_version,
    lexeme_registry,
)
from gesture_schemas.text_form import parse_text_script
from service_common import server_timing
from service_common.api_keys import request_owner
from service_common.errors import BadRequestError, ServiceError, UnprocessableError
from service_common.openapi_media import CONTENT_DISPOSITION_HEADER, clip_content
from service_common.problems import field_errors
from service_common.work_lanes import work_lane

router = APIRouter(prefix="/v1", tags=["clips"])

TEXT_FORM_MEDIA_TYPE = "text/x-gesture-script"
JSON_MEDIA_TYPE = "application/json"

Realizer = Callable[..., SampledMotion]
"""`realize(script, character, *, fps, seed) -> SampledMotion`."""


class UnsupportedMediaTypeError(ServiceError):
    status = 415
    title = "Unsupported Media Type"


@dataclass(frozen=True)
class Realizers:
    """The realization functions this build has, by mode."""

    by_mode: Mapping[RealizationMode, Realizer]

    def get(self, mode: RealizationMode) -> Realizer:
        return self.by_mode[mode]


@cache
def get_realizers() -> Realizers:
    """The realizers of this build, by mode (a dependency that tests override)."""
    return Realizers(
        {
            RealizationMode.KINEMATIC: cast(Realizer, realize_kinematic),
            RealizationMode.DYNAMIC: cast(Realizer, realize_dynamic),
        }
    )


def _parse_text_form(text: str) -> GestureScript:
    """The appendix text form parsed by the contract's parser."""
    return parse_text_script(text)


@dataclass(frozen=True)
class _ParsedRequest:
    script: GestureScript
    options: AnimationOptions
    script_pointer: str
    """JSON pointer of the script in the request: `/script`, or `` for the text form."""
    option_pointer: str
    """Prefix of option pointers: `` (JSON body) or `/query` (text form)."""
    identity: bytes
    """Canonical bytes of the request, for a seed when none is given."""


def _validation_problem(error: ValidationError, prefix: str = "") -> UnprocessableError:
    fields = tuple(
        FieldError(pointer=prefix + f.pointer, detail=f.detail)
        for f in field_errors(error.errors())
    )
    shown = "; ".join(f"{f.pointer or '(body)'}: {f.detail}" for f in fields[:3])
    more = f"; and {len(fields) - 3} more (see `errors`)" if len(fields) > 3 else ""
    noun = "field" if len(fields) == 1 else "fields"
    return UnprocessableError(
        f"{len(fields)} {noun} failed validation: {shown}{more}.", errors=fields
    )


def _version_problem(error: UnsupportedVersionError, pointer: str) -> UnprocessableError:
    return UnprocessableError(
        str(error),
        errors=[
            FieldError(
                pointer=pointer,
                detail=f"supported versions: {', '.join(KNOWN_VERSIONS)} (every 1.x)",
            )
        ],
        supported_versions=list(KNOWN_VERSIONS),
    )


def _parse_json(body: bytes, query_options: Mapping[str, Any]) -> _ParsedRequest:
    given = sorted(k for k, v in query_options.items() if v is not None)
    if given:
        raise BadRequestError(
            f"query parameters {', '.join(given)} apply only to the text form "
            f"({TEXT_FORM_MEDIA_TYPE}); put them in the JSON body of the ClipRequest."
        )
    try:
        document = json.loads(body)
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise BadRequestError(
            f"The request body is not valid JSON: {error}.", title="Malformed JSON"
        ) from None
    if not isinstance(document, dict):
        raise UnprocessableError(
            "the body must be a JSON object (a ClipRequest)",
            errors=[FieldError(pointer="", detail="expected a ClipRequest object")],
        )
    try:
        check_schema_version(document.get("script"))
    except UnsupportedVersionError as error:
        raise _version_problem(error, "/script/schema_version") from None
    try:
        clip = ClipRequest.model_validate(document)
    except ValidationError as error:
        raise _validation_problem(error) from None
    options = AnimationOptions.model_validate(clip.model_dump(exclude={"script"}))
    identity = json.dumps(document, sort_keys=True, separators=(",", ":")).encode("utf-8")
    return _ParsedRequest(clip.script, options, "/script", "", identity)


def _parse_text(body: bytes, query_options: Mapping[str, Any]) -> _ParsedRequest:
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as error:
        raise BadRequestError(f"the text form must be UTF-8: {error}") from None
    try:
        script = _parse_text_form(text)
    except ValidationError as error:
        raise _validation_problem(error) from None
    except UnsupportedVersionError as error:
        raise _version_problem(error, "/schema_version") from None
    except ValueError as error:
        line_no = getattr(error, "line_no", None)
        raise UnprocessableError(
            f"the text form could not be read: {error}",
            errors=[FieldError(pointer="", detail=str(error))],
            line=line_no if isinstance(line_no, int) else None,
        ) from None
    given = {k: v for k, v in query_options.items() if v is not None}
    try:
        options = AnimationOptions.model_validate(given)
    except ValidationError as error:
        raise _validation_problem(error, "/query") from None
    identity = json.dumps(
        {"text": text, "options": options.model_dump(mode="json")}, sort_keys=True
    ).encode("utf-8")
    return _ParsedRequest(script, options, "", "/query", identity)


def _script_end_s(script: GestureScript) -> float:
    """The latest time the script mentions: its duration or any event after it."""
    times = [script.duration]
    times += [e.start for e in (*script.body_rotations, *script.head_rotations)]
    for unit in script.units:
        times.append(unit.retraction.start)
        times += [g.end for g in unit.gestures]
    return max(times)


def _length_limit(options: AnimationOptions, settings: AnimatorSettings) -> tuple[float, str]:
    """The longest clip these options may produce, and the setting that says so."""
    limits = [
        (settings.max_dynamic_clip_s, "max_dynamic_clip_s")
        if options.mode is RealizationMode.DYNAMIC
        else (settings.max_clip_s, "max_clip_s")
    ]
    if options.format is ClipFormat.MP4:
        limits.append((settings.max_video_s, "max_video_s"))
    return min(limits)


RENDERED_FORMATS = frozenset({ClipFormat.MP4, ClipFormat.PNG})


def lane_of(options: AnimationOptions) -> str:
    """The work lane a clip of these options runs in."""
    if options.format in RENDERED_FORMATS:
        return "render"
    return "dynamic" if options.mode is RealizationMode.DYNAMIC else "kinematic"


def _check_frames(parsed: _ParsedRequest, settings: AnimatorSettings) -> None:
    """An mp4's cost is its frame count: duration × fps against `max_video_frames`."""
    if parsed.options.format is not ClipFormat.MP4:
        return
    end_s, fps = _script_end_s(parsed.script), parsed.options.fps
    frames = int(end_s * fps) + 1
    if frames > settings.max_video_frames:
        longest_s = settings.max_video_frames / fps
        raise UnprocessableError(
            f"the video would have {frames} frames ({end_s:.3f} s at {fps} fps), more than the "
            f"{settings.max_video_frames} this service renders (max_video_frames); at {fps} fps "
            f"a video may last {longest_s:.1f} s: split the script or lower fps.",
            errors=[
                FieldError(
                    pointer=f"{parsed.option_pointer}/fps",
                    detail=f"at most {settings.max_video_frames} frames (duration × fps)",
                ),
                FieldError(
                    pointer=f"{parsed.script_pointer}/duration",
                    detail=f"at {fps} fps at most {longest_s:.1f} s",
                ),
            ],
            limit_frames=settings.max_video_frames,
        )


def _check_length(parsed: _ParsedRequest, settings: AnimatorSettings) -> None:
    _check_frames(parsed, settings)
    limit_s, setting = _length_limit(parsed.options, settings)
    end_s = _script_end_s(parsed.script)
    if end_s > limit_s:
        raise UnprocessableError(
            f"the script runs to {end_s:.3f} s, longer than the {limit_s:g} s this service "
            f"animates in mode {parsed.options.mode.value!r} as {parsed.options.format.value} "
            f"({setting}); split the script.",
            errors=[
                FieldError(
                    pointer=f"{parsed.script_pointer}/duration",
                    detail=f"the clip must not be longer than {limit_s:g} s",
                )
            ],
            limit_s=limit_s,
        )


def _check_lexemes(parsed: _ParsedRequest) -> None:
    registry = lexeme_registry()
    animated = registry.animated_names()
    not_animated = [
        (u, g, gesture.lexeme)
        for u, unit in enumerate(parsed.script.units)
        for g, gesture in enumerate(unit.gestures)
        if not registry.get(gesture.lexeme).animated
    ]
    bad = [
        FieldError(
            pointer=f"{parsed.script_pointer}/units/{u}/gestures/{g}/lexeme",
            detail=f"lexeme {name!r} is not animated; animated: {', '.join(animated)}",
        )
        for u, g, name in not_animated
    ]
    if bad:
        names = sorted({name for _, _, name in not_animated})
        raise UnprocessableError(
            f"the animation lexicon does not model {', '.join(names)}; animated lexemes: "
            f"{', '.join(animated)} (GET /v1/lexicon).",
            errors=bad,
            valid=list(animated),
        )


def _character(parsed: _ParsedRequest, store: AvatarStore, owner: str) -> FoundCharacter:
    try:
        found = find_character(store, parsed.options.character, owner)
    except UnknownCharacterIdError as error:
        raise UnprocessableError(
            error.detail,
            errors=[FieldError(pointer=f"{parsed.option_pointer}/character", detail=error.detail)],
            valid=error.extensions.get("valid", []),
        ) from None
    if found.avatar is not None and parsed.options.mode is RealizationMode.DYNAMIC:
        register_avatar(found.character)  # its MuJoCo model, for the dynamic realizer
    return found


def _seed(parsed: _ParsedRequest) -> int:
    """The request's seed, or one derived from a hash of the request (same request, same clip)."""
    if parsed.options.seed is not None:
        return parsed.options.seed
    return int.from_bytes(hashlib.sha256(parsed.identity).digest()[:8], "big") >> 1


def _tension_query(value: str | None) -> str | float | None:
    """A `tension` query value: a level as given, anything that reads as a number as a float
    (ClipRequest validates both and names what is allowed)."""
    if value is None:
        return None
    try:
        return float(value)
    except ValueError:
        return value


def _safe_filename_part(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("._") or "clip"


def _realize_and_encode(
    realize: Realizer,
    script: GestureScript,
    found: FoundCharacter,
    options: AnimationOptions,
    seed: int,
) -> bytes:
    character: Character = found.character
    extra: dict[str, Any] = (
        {"compensation": options.dynamic_timing, "tension": options.tension}
        if options.mode is RealizationMode.DYNAMIC
        else {}
    )
    with server_timing.timed("realize"):
        motion = realize(script, character, fps=options.fps, seed=seed, **extra)
    with server_timing.timed("encode"):
        return encode_clip(motion, options.format, options.camera, found.avatar)


_CLIP_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The clip, as a file to save (Content-Disposition: attachment).",
        "content": clip_content(),
        "headers": {"Content-Disposition": CONTENT_DISPOSITION_HEADER},
    },
    400: {"description": "Malformed JSON (or nested too deep), or query options with JSON."},
    401: {"description": "An API key is required (setting api_keys) and none or a wrong one came."},
    415: {"description": f"A body other than {JSON_MEDIA_TYPE} or {TEXT_FORM_MEDIA_TYPE}."},
    422: {"description": "An unsupported schema_version, mode, character, lexeme or length."},
    503: {"description": "This kind of work is at its limit; try again after Retry-After."},
}

_REQUEST_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            JSON_MEDIA_TYPE: {
                "schema": ClipRequest.model_json_schema(),
                "examples": CLIP_EXAMPLES,
            },
            TEXT_FORM_MEDIA_TYPE: {
                "schema": {
                    "type": "string",
                    "description": "A gesture script in the paper's text form (appendix); "
                    "options as query parameters.",
                },
                "example": CUP_TEXT_SCRIPT,
            },
        },
    }
}


@router.post(
    "/clips",
    summary="Animate a gesture script",
    response_class=Response,
    responses=_CLIP_RESPONSES,
    openapi_extra=_REQUEST_BODY,
)
async def create_clip(
    request: Request,
    realizers: Annotated[Realizers, Depends(get_realizers)],
    store: AvatarStoreDep,
    mode: Annotated[RealizationMode | None, Query(description="Text form only.")] = None,
    format: Annotated[ClipFormat | None, Query(description="Text form only.")] = None,
    fps: Annotated[
        int | None, Query(ge=MIN_FPS, le=MAX_FPS, description=f"Text form only; {DEFAULT_FPS}.")
    ] = None,
    character: Annotated[
        str | None, Query(pattern=r"^[a-z][a-z0-9_-]{0,31}$", description="Text form only.")
    ] = None,
    seed: Annotated[int | None, Query(ge=0, description="Text form only.")] = None,
    dynamic_timing: Annotated[
        Literal["lag", "paper"] | None, Query(description="Text form only; lag.")
    ] = None,
    camera: Annotated[
        Literal["body", "face"] | None, Query(description="Text form only; body.")
    ] = None,
    tension: Annotated[
        str | None,
        Query(description="Text form only: low, medium, high or a factor; the character's."),
    ] = None,
) -> Response:
    media_type = request.headers.get("content-type", "").split(";", 1)[0].strip().lower()
    query_options = {
        "mode": mode,
        "format": format,
        "fps": fps,
        "character": character,
        "seed": seed,
        "dynamic_timing": dynamic_timing,
        "camera": camera,
        "tension": _tension_query(tension),
    }
    with server_timing.timed("body"):
        body = await request.body()
    if media_type == JSON_MEDIA_TYPE or (
        media_type.startswith("application/") and media_type.endswith("+json")
    ):
        with server_timing.timed("parse"):
            parsed = _parse_json(body, query_options)
    elif media_type == TEXT_FORM_MEDIA_TYPE:
        with server_timing.timed("parse"):
            parsed = _parse_text(body, query_options)
    else:
        sent = f"Content-Type {media_type!r}" if media_type else "no Content-Type"
        raise UnsupportedMediaTypeError(
            f"POST /v1/clips takes {JSON_MEDIA_TYPE} (a ClipRequest) or {TEXT_FORM_MEDIA_TYPE} "
            f"(the text form of a script); the request sent {sent}."
        )
    realize = realizers.get(parsed.options.mode)
    _check_length(parsed, request.app.state.settings)
    _check_lexemes(parsed)
    with server_timing.timed("character"):
        owner = request_owner(request)
        if parsed.options.character in character_ids():
            # Shipped: parsed once per process (preloaded before the fork), so a dictionary
            # look-up. The hop to the default thread pool took 0.3 ms with one client and 5.5-12
            # ms under 4 and 64 (Server-Timing `character`): the way back waits for the GIL
            # that the worker's lane thread holds.
            character_model = _character(parsed, store, owner)
        else:  # an upload: read from disk and built on first use
            character_model = await run_in_threadpool(_character, parsed, store, owner)
    lane = work_lane(request, lane_of(parsed.options))
    content = await lane.run(
        request,
        _realize_and_encode,
        realize,
        parsed.script,
        character_model,
        parsed.options,
        _seed(parsed),
    )
    options = parsed.options
    filename = (
        f"{_safe_filename_part(parsed.script.speaker)}-{options.mode.value}."
        f"{FILE_EXTENSIONS[options.format]}"
    )
    return Response(
        content=content,
        media_type=CLIP_MEDIA_TYPES[options.format],
        headers={"Content-Disposition": f'attachment; filename="{filename}"'},
    )
