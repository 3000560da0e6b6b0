"""`/v1/speakers`: build speaker profiles from uploaded corpora, list and fetch them.

    POST /v1/speakers            multipart (corpus file, optional mapping file, speaker,
                                 language, format, smoothing, alpha) or JSON
                                 {"speaker", "corpus": AnnotatedCorpus, "smoothing"}
                                 -> 201 + Location + ETag + summary; 200 when If-Match replaced it
                                 (only by the API key that created it; quotas per key)
    GET  /v1/speakers            summaries, a page at a time (`limit`, `after`; `next` continues)
    GET  /v1/speakers/{id}       summary, ETag
    GET  /v1/speakers/{id}/profile   the full GestureProfile JSON, ETag

The routes parse, call the core (`nova.corpus`, `nova.profile`) and return; core errors are
`ServiceError`s and become problem+json through service_common's handlers.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Annotated, Any, Final

from fastapi import APIRouter, Depends, Header, Path, Query, Request
from fastapi.responses import JSONResponse, Response
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from starlette.concurrency import run_in_threadpool
from starlette.datastructures import UploadFile

from gesture_schemas.profile import GestureProfile, Smoothing
from nova.api.examples import (
    CORPUS_FILE_DESCRIPTION,
    SPEAKER_EXAMPLES,
    SPEAKER_UPLOAD_EXAMPLE,
)
from nova.api.problem_map import NOVA_PROBLEMS
from nova.corpus.assemble import validation_problem
from nova.corpus.errors import CorpusTooLargeError, MalformedJsonError
from nova.corpus.limits import ImportLimits, upload_limits
from nova.corpus.upload import CorpusUpload, check_speaker, import_upload
from nova.profile.builder import AnalyzerLike, BuilderOptions, build_profile
from nova.profile.errors import UnknownSpeakerError
from nova.profile.shipped import shipped_profiles
from nova.profile.store import ProfileStore, if_match_allows
from nova.profile.summary import ProfileSummary
from nova.settings import NovaSettings
from service_common.api_keys import request_owner
from service_common.errors import BadRequestError, ServiceError
from service_common.openapi import problem_doc, storage_write_responses
from service_common.work_lanes import work_lane

MULTIPART = "multipart/form-data"
JSON_TYPE = "application/json"
MAX_FORM_FIELD_BYTES = 1_000_000


class UnsupportedMediaTypeError(ServiceError):
    status = 415
    title = "Unsupported Media Type"


class SpeakerJsonRequest(BaseModel):
    """The JSON form of POST /v1/speakers."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    speaker: str | None = Field(default=None, description="Profile id (default: the corpus's).")
    corpus: dict[str, Any] = Field(description="An AnnotatedCorpus document.")
    smoothing: Smoothing | None = Field(default=None, description="Default: additive 0.5.")


class SpeakerList(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    speakers: tuple[ProfileSummary, ...]
    next: str | None = Field(
        default=None,
        description="More speakers follow: ask again with `after` set to this id; null at the end.",
    )


DEFAULT_PAGE = 50
MAX_PAGE = 200


# -- dependencies ---------------------------------------------------------------------------


def get_profile_store(request: Request) -> ProfileStore:
    """The app's store (built on first use from `settings.profile_dir` + shipped profiles)."""
    state = request.app.state
    store = getattr(state, "profile_store", None)
    if store is None:
        settings: NovaSettings = state.settings
        store = ProfileStore(settings.profile_dir, shipped_profiles(), settings.profile_quota())
        state.profile_store = store
    return store


def get_analyzer() -> AnalyzerLike:
    from nova.speech import SpeechAnalyzer

    return SpeechAnalyzer.load()


def get_import_limits(request: Request) -> ImportLimits:
    """The corpus upload limits of this app: `settings.max_upload_bytes`, never more than the
    body limit that the middleware applies to the whole request first (see `upload_limits`)."""
    settings: NovaSettings = request.app.state.settings
    return upload_limits(settings.max_upload_bytes, settings.max_body_bytes)


StoreDep = Annotated[ProfileStore, Depends(get_profile_store)]
AnalyzerDep = Annotated[AnalyzerLike, Depends(get_analyzer)]
LimitsDep = Annotated[ImportLimits, Depends(get_import_limits)]


# -- request bodies -------------------------------------------------------------------------


@dataclass(frozen=True)
class ParsedBody:
    """Either an uploaded file (`upload` + text `fields`) or a JSON object (`json`)."""

    upload: CorpusUpload | None
    fields: dict[str, str]
    json: dict[str, Any] | None


async def _file_bytes(part: UploadFile, limits: ImportLimits, what: str) -> bytes:
    if part.size is not None:
        limits.check_bytes(part.size, what)
    data = await part.read(limits.max_bytes + 1)
    if len(data) > limits.max_bytes:
        raise CorpusTooLargeError(
            f"The {what} is larger than the limit of {limits.max_bytes} bytes.",
            limit_bytes=limits.max_bytes,
        )
    return data


async def parse_corpus_body(request: Request, limits: ImportLimits) -> ParsedBody:
    """Read a multipart upload or a JSON body; other content types get 415."""
    content_type = request.headers.get("content-type", "")
    media_type = content_type.split(";", 1)[0].strip().lower()
    if media_type == MULTIPART:
        # `async with` closes the spooled upload files whatever happens.
        async with request.form(
            max_files=2, max_fields=20, max_part_size=MAX_FORM_FIELD_BYTES
        ) as form:
            corpus_part = form.get("corpus")
            if not isinstance(corpus_part, UploadFile):
                raise BadRequestError(
                    "The multipart body needs a file part named 'corpus' (an .anvil, .eaf or "
                    f".json file); it has parts: {', '.join(sorted(form.keys())) or 'none'}."
                )
            data = await _file_bytes(corpus_part, limits, "corpus file")
            mapping_part = form.get("mapping")
            mapping_data: bytes | None = None
            mapping_name: str | None = None
            if isinstance(mapping_part, UploadFile):
                mapping_data = await _file_bytes(mapping_part, limits, "mapping file")
                mapping_name = mapping_part.filename
            elif isinstance(mapping_part, str) and mapping_part.strip():
                mapping_data = mapping_part.encode("utf-8")
            fields = {k: v for k, v in form.items() if isinstance(v, str) and k != "mapping"}
            file_name = corpus_part.filename
        upload = CorpusUpload(
            data=data,
            file_name=file_name,
            mapping_data=mapping_data,
            mapping_file_name=mapping_name,
            speaker=fields.get("speaker") or None,
            language=fields.get("language") or None,
            format=fields.get("format") or None,
        )
        return ParsedBody(upload=upload, fields=fields, json=None)
    if media_type == JSON_TYPE or (
        media_type.startswith("application/") and media_type.endswith("+json")
    ):
        body = await request.body()
        limits.check_bytes(len(body), "request body")
        try:
            raw = json.loads(body)
        except (json.JSONDecodeError, UnicodeDecodeError) as error:
            raise MalformedJsonError(f"The request body is not valid JSON: {error}.") from None
        except RecursionError:
            raise MalformedJsonError("The request body nests too deeply.") from None
        if not isinstance(raw, dict):
            raise MalformedJsonError("The request body must be a JSON object.")
        return ParsedBody(upload=None, fields={}, json=raw)
    raise UnsupportedMediaTypeError(
        f"This endpoint takes {MULTIPART} (a 'corpus' file part) or {JSON_TYPE}; the request "
        f"sent {content_type or 'no Content-Type'}."
    )


def _smoothing_from_fields(fields: dict[str, str]) -> Smoothing | None:
    method = fields.get("smoothing")
    alpha = fields.get("alpha")
    if not method and not alpha:
        return None
    try:
        return Smoothing.model_validate(
            {"method": method or "additive", **({"alpha": float(alpha)} if alpha else {})}
        )
    except (ValidationError, ValueError):
        raise BadRequestError(
            f"smoothing={method!r}, alpha={alpha!r}: smoothing is 'none' or 'additive' and alpha "
            "a number from 0 to 10."
        ) from None


def _build(parsed: ParsedBody, analyzer: AnalyzerLike, limits: ImportLimits) -> GestureProfile:
    """Import and build (runs in a worker thread: parsing and statistics are CPU work)."""
    from nova.corpus.native_json import corpus_from_json_value

    if parsed.upload is not None:
        corpus = import_upload(parsed.upload, limits=limits)
        speaker = check_speaker(parsed.upload.speaker)
        smoothing = _smoothing_from_fields(parsed.fields)
    else:
        assert parsed.json is not None
        try:
            request = SpeakerJsonRequest.model_validate(parsed.json)
        except ValidationError as error:
            raise validation_problem(error, "The request body") from None
        speaker = check_speaker(request.speaker)
        corpus = corpus_from_json_value(request.corpus)
        smoothing = request.smoothing
    return build_profile(
        corpus,
        analyzer=analyzer,
        smoothing=smoothing,
        mapping_name=corpus.source.mapping,
        builder_options=BuilderOptions(speaker=speaker),
    )


# -- routes ---------------------------------------------------------------------------------

router = APIRouter(prefix="/v1", tags=["speakers"])

_UPLOAD_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            JSON_TYPE: {
                "schema": SpeakerJsonRequest.model_json_schema(),
                "examples": SPEAKER_EXAMPLES,
            },
            MULTIPART: {
                "schema": {
                    "type": "object",
                    "required": ["corpus"],
                    "properties": {
                        "corpus": {
                            "type": "string",
                            "format": "binary",
                            "description": CORPUS_FILE_DESCRIPTION,
                        },
                        "mapping": {
                            "type": "string",
                            "format": "binary",
                            "description": "Track mapping JSON (default: the paper's, "
                            "services/nova/src/nova/data/mappings/default.json).",
                        },
                        "speaker": {
                            "type": "string",
                            "pattern": "^[a-z][a-z0-9_-]{0,63}$",
                            "description": "Profile id (default: the corpus's).",
                        },
                        "language": {"type": "string", "description": "e.g. en"},
                        "format": {
                            "type": "string",
                            "enum": ["anvil", "elan", "json"],
                            "description": "Default: from the file name.",
                        },
                        "smoothing": {"type": "string", "enum": ["none", "additive"]},
                        "alpha": {"type": "number", "minimum": 0, "maximum": 10},
                    },
                },
                "example": SPEAKER_UPLOAD_EXAMPLE,
            },
        },
    }
}

_ETAG_HEADER = {"description": "Strong ETag of the stored profile.", "schema": {"type": "string"}}
_LOCATION_HEADER = {
    "description": "/v1/speakers/{id} of the profile.",
    "schema": {"type": "string"},
}
UNKNOWN_SPEAKER_DOC: Final = problem_doc(
    404,
    "Unknown speaker; GET /v1/speakers lists the known ids (paginated).",
    "Unknown speaker 'nobody'; GET /v1/speakers lists the known speakers (paginated).",
    title="Unknown speaker",
    type=NOVA_PROBLEMS[UnknownSpeakerError].type,
)
_NOT_MODIFIED = {
    "description": "If-None-Match carried the current ETag: nothing changed, no body.",
    "headers": {"ETag": _ETAG_HEADER},
}
_READ_RESPONSES: Final[dict[int | str, dict[str, Any]]] = {
    200: {"headers": {"ETag": _ETAG_HEADER}},
    304: _NOT_MODIFIED,
    404: UNKNOWN_SPEAKER_DOC,
}
_SPEAKER_ID = Path(
    description="Speaker profile id (GET /v1/speakers).",
    openapi_examples={"jl": {"summary": "The shipped speaker JL", "value": "jl"}},
)


def _not_modified(if_none_match: str | None, etag: str) -> bool:
    return if_none_match is not None and if_match_allows(if_none_match, etag)


@router.post(
    "/speakers",
    status_code=201,
    response_model=ProfileSummary,
    summary="Build a speaker profile from an annotated corpus (§4.2)",
    openapi_extra=_UPLOAD_BODY,
    responses={
        **storage_write_responses("profile store"),
        201: {
            "description": "Created.",
            "headers": {"Location": _LOCATION_HEADER, "ETag": _ETAG_HEADER},
        },
        200: {
            "description": "Replaced (If-Match matched).",
            "model": ProfileSummary,
            "headers": {"Location": _LOCATION_HEADER, "ETag": _ETAG_HEADER},
        },
        400: {"description": "Malformed JSON, corpus file or form field; or no `corpus` part."},
        403: {"description": "The id belongs to another API key, or this key's quota is full."},
        409: problem_doc(
            409,
            "The id exists (send If-Match with its ETag to replace it) or is shipped.",
            "Speaker 'tiny-demo' already exists. To replace it, send If-Match with its "
            'current ETag "5d41402abc4b2a76b9719d911017c592".',
            etag='"5d41402abc4b2a76b9719d911017c592"',
        ),
        412: problem_doc(
            412,
            "If-Match does not match the profile's current ETag, or it does not exist.",
            'If-Match "0000" does not match the current ETag '
            "\"5d41402abc4b2a76b9719d911017c592\" of speaker 'tiny-demo'; fetch it again "
            "before replacing it.",
        ),
        413: {"description": "The upload is larger than the limit (`limit_bytes`)."},
        415: {"description": f"A body other than {MULTIPART} or {JSON_TYPE}."},
        422: {"description": "The corpus is invalid or cannot be built into a profile."},
        503: {"description": "Profile builds are at their limit; retry after Retry-After."},
    },
)
async def create_speaker(
    request: Request,
    store: StoreDep,
    analyzer: AnalyzerDep,
    limits: LimitsDep,
    if_match: Annotated[str | None, Header()] = None,
) -> Response:
    parsed = await parse_corpus_body(request, limits)
    profile = await work_lane(request, "build").run(request, _build, parsed, analyzer, limits)
    result = await run_in_threadpool(
        lambda: store.save(profile, if_match=if_match, owner=request_owner(request))
    )
    summary = store.summary(result.speaker)
    return JSONResponse(
        summary.model_dump(mode="json"),
        status_code=201 if result.created else 200,
        headers={"Location": f"/v1/speakers/{result.speaker}", "ETag": result.etag},
    )


@router.get(
    "/speakers", response_model=SpeakerList, summary="List speaker profiles, a page at a time"
)
def list_speakers(
    store: StoreDep,
    limit: Annotated[
        int, Query(ge=1, le=MAX_PAGE, description="Speakers per page.")
    ] = DEFAULT_PAGE,
    after: Annotated[
        str | None, Query(max_length=64, description="Continue after this id (`next`).")
    ] = None,
) -> SpeakerList:
    ids, following = store.page(after=after, limit=limit)
    return SpeakerList(speakers=tuple(store.summary(speaker) for speaker in ids), next=following)


@router.get(
    "/speakers/{speaker_id}",
    response_model=ProfileSummary,
    summary="A speaker profile summary",
    responses=_READ_RESPONSES,
)
def get_speaker(
    speaker_id: Annotated[str, _SPEAKER_ID],
    store: StoreDep,
    if_none_match: Annotated[str | None, Header()] = None,
) -> Response:
    etag = store.etag(speaker_id)
    if _not_modified(if_none_match, etag):
        return Response(status_code=304, headers={"ETag": etag})
    return JSONResponse(store.summary(speaker_id).model_dump(mode="json"), headers={"ETag": etag})


@router.get(
    "/speakers/{speaker_id}/profile",
    response_model=GestureProfile,
    summary="The full gesture profile (statistics and GestureDB)",
    responses=_READ_RESPONSES,
)
def get_speaker_profile(
    speaker_id: Annotated[str, _SPEAKER_ID],
    store: StoreDep,
    if_none_match: Annotated[str | None, Header()] = None,
) -> Response:
    data = store.raw(speaker_id)
    etag = store.etag(speaker_id)
    if _not_modified(if_none_match, etag):
        return Response(status_code=304, headers={"ETag": etag})
    return Response(content=data, media_type=JSON_TYPE, headers={"ETag": etag})
