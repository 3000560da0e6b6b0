"""`POST /v1/recreations`: an annotated segment to a GestureScript (Fig. 2, bottom path).

Body, either JSON::

    {"corpus": AnnotatedCorpus, "start": 12.0, "end": 20.5,
     "profile": "jl" (optional stored profile: speaker name, semantic tags),
     "time_origin": "segment" | "corpus"}

or multipart: a `corpus` file (.anvil/.eaf/.json) with an optional `mapping` file and the text
fields `start`, `end`, `profile`, `time_origin`, `speaker`, `language`, `format`.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from fastapi import APIRouter, Request
from fastapi.responses import Response
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.script import GestureScript
from nova.api.examples import (
    CORPUS_FILE_DESCRIPTION,
    RECREATION_EXAMPLES,
    RECREATION_UPLOAD_EXAMPLE,
)
from nova.api.routes_speakers import (
    JSON_TYPE,
    MULTIPART,
    UNKNOWN_SPEAKER_DOC,
    LimitsDep,
    ParsedBody,
    StoreDep,
    parse_corpus_body,
)
from nova.corpus.assemble import validation_problem
from nova.corpus.limits import ImportLimits
from nova.corpus.native_json import corpus_from_json_value
from nova.corpus.upload import import_upload
from nova.profile.store import ProfileStore
from nova.recreation import recreate
from service_common.errors import BadRequestError
from service_common.work_lanes import work_lane


class RecreationJsonRequest(BaseModel):
    """The JSON form of POST /v1/recreations."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    corpus: dict[str, Any] = Field(description="An AnnotatedCorpus document.")
    start: float = Field(ge=0, allow_inf_nan=False, description="Segment start in s.")
    end: float = Field(gt=0, allow_inf_nan=False, description="Segment end in s.")
    profile: str | None = Field(default=None, description="Stored profile id to use.")
    time_origin: Literal["segment", "corpus"] = Field(default="segment")


router = APIRouter(prefix="/v1", tags=["recreations"])

_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            JSON_TYPE: {
                "schema": RecreationJsonRequest.model_json_schema(),
                "examples": RECREATION_EXAMPLES,
            },
            MULTIPART: {
                "schema": {
                    "type": "object",
                    "required": ["corpus", "start", "end"],
                    "properties": {
                        "corpus": {"type": "string", "format": "binary",
                                   "description": CORPUS_FILE_DESCRIPTION},
                        "mapping": {"type": "string", "format": "binary",
                                    "description": "Track mapping JSON (default: the paper's)."},
                        "start": {"type": "number", "minimum": 0,
                                  "description": "Segment start in s."},
                        "end": {"type": "number", "exclusiveMinimum": 0,
                                "description": "Segment end in s."},
                        "profile": {"type": "string", "description": "Stored profile id."},
                        "time_origin": {"type": "string", "enum": ["segment", "corpus"]},
                        "speaker": {"type": "string"},
                        "language": {"type": "string"},
                        "format": {"type": "string", "enum": ["anvil", "elan", "json"]},
                    },
                },
                "example": RECREATION_UPLOAD_EXAMPLE,
            },
        },
    }
}  # fmt: skip


def _seconds(fields: dict[str, str], name: str) -> float:
    raw = fields.get(name)
    try:
        value = float(raw) if raw is not None else math.nan
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise BadRequestError(
            f"The multipart field {name!r} must be a number of seconds; got {raw!r}."
        )
    return value


def _recreate(parsed: ParsedBody, store: ProfileStore, limits: ImportLimits) -> GestureScript:
    corpus: AnnotatedCorpus
    if parsed.upload is not None:
        corpus = import_upload(parsed.upload, limits=limits)
        start, end = _seconds(parsed.fields, "start"), _seconds(parsed.fields, "end")
        profile_id = parsed.fields.get("profile") or None
        origin = parsed.fields.get("time_origin") or "segment"
        if origin not in ("segment", "corpus"):
            raise BadRequestError(f"time_origin is 'segment' or 'corpus'; got {origin!r}.")
    else:
        assert parsed.json is not None
        try:
            request = RecreationJsonRequest.model_validate(parsed.json)
        except ValidationError as error:
            raise validation_problem(error, "The request body") from None
        corpus = corpus_from_json_value(request.corpus)
        start, end, profile_id, origin = (
            request.start,
            request.end,
            request.profile,
            request.time_origin,
        )
    profile = store.get(profile_id) if profile_id else None
    return recreate(
        corpus,
        start_s=start,
        end_s=end,
        speaker_profile=profile,
        time_origin="corpus" if origin == "corpus" else "segment",
    )


@router.post(
    "/recreations",
    response_model=GestureScript,
    summary="Re-create an annotated corpus segment as a gesture script (Fig. 2)",
    openapi_extra=_BODY,
    responses={
        400: {"description": "Malformed JSON, corpus file or form field; or no `corpus` part."},
        404: UNKNOWN_SPEAKER_DOC,
        413: {"description": "The upload is larger than the limit (`limit_bytes`)."},
        415: {"description": f"A body other than {JSON_TYPE} or {MULTIPART}."},
        422: {"description": "The corpus or the segment is invalid."},
    },
)
async def create_recreation(request: Request, store: StoreDep, limits: LimitsDep) -> Response:
    parsed = await parse_corpus_body(request, limits)
    script = await work_lane(request, "plan").run(request, _recreate, parsed, store, limits)
    return Response(content=script.model_dump_json(), media_type=JSON_TYPE)
