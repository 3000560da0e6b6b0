"""`POST /v1/scripts`: tagged speech + speaker -> GestureScript (paper §5), JSON or text form.

The route reads the speaker profiles from the app's `ProfileStore` (`get_profile_store`, shared
with /v1/speakers) and analyses words with `app.state.speech_analyzer` when the app sets one,
else the packaged `SpeechAnalyzer` (the one profiles are built with, §4.2).

Errors: contract validation 422 (with JSON pointers), more words or a longer speech than the
settings allow 413, unknown speaker 404 (listing the known ones), unsupported language 422
(listing the supported ones), an `Accept` that allows neither JSON nor the text form 406.

Headers: the speech input's (`X-Speech-Format`, `X-Timing-Source`, ...) and `X-Phoneme-Source`
(where the words' phonemes came from: vendor, aligner, espeak, g2p, 'mixed; …' with counts, or
none).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any, Final, Protocol

from fastapi import APIRouter, Body, Header, Request
from pydantic import BaseModel, ConfigDict, Field
from starlette.responses import Response

from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech
from gesture_schemas.text_form import TEXT_SCRIPT_MEDIA_TYPE, render_text_script
from nova.api.examples import SCRIPT_EXAMPLES, TEXT_SCRIPT_EXAMPLE
from nova.api.routes_speakers import UNKNOWN_SPEAKER_DOC, get_profile_store
from nova.api.speech_problems import tagged_speech_for
from nova.phonetics import phoneme_source_summary
from nova.phonetics.errors import PhoneticsError, UnsupportedPhoneticsLanguageError
from nova.pipeline import generate_script
from nova.planner.analysis import Analyzer
from nova.planner.content_words import primary_language
from nova.planner.errors import PlanningError
from nova.planner.options import GenerationOptions
from nova.script.seed import MAX_SEED, request_seed
from nova.settings import NovaSettings
from nova.speech_input.request import SpeechBody
from service_common.errors import (
    ContentTooLargeError,
    ServiceError,
    UnprocessableError,
)
from service_common.work_lanes import work_lane

JSON_MEDIA_TYPE: Final = "application/json"
OFFERED_MEDIA_TYPES: Final = (JSON_MEDIA_TYPE, TEXT_SCRIPT_MEDIA_TYPE)
PHONEME_SOURCE_HEADER: Final = "X-Phoneme-Source"


class LanguageAnalyzer(Analyzer, Protocol):
    @property
    def supported_languages(self) -> Sequence[str]: ...


class ScriptRequest(BaseModel):
    """A request for a gesture script."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    speaker: str = Field(min_length=1, max_length=64, description="Speaker profile id.")
    speech: SpeechBody = Field(
        description=(
            "The words with timings and information structure: a TaggedSpeech, or (with a "
            "`format` key) a TTS/aligner document or text that NOVA converts (nova.speech_input)."
        )
    )
    seed: int | None = Field(
        default=None,
        ge=0,
        le=MAX_SEED,
        description="Seed of every random choice; absent: a hash of the request.",
    )
    options: GenerationOptions = Field(
        default_factory=GenerationOptions, description="Overrides of the paper's constants."
    )


class GenerationFailedError(ServiceError):
    """The speaker's data cannot drive generation (a server-side data problem)."""

    status = 500
    title = "Generation failed"


def _media_ranges(accept: str) -> list[tuple[str, float]]:
    """(media range, q) of each element of an Accept header; a malformed q counts as 0."""
    ranges = []
    for item in accept.split(","):
        media, *params = (part.strip() for part in item.split(";"))
        quality = 1.0
        for param in params:
            name, _, value = param.partition("=")
            if name.strip().lower() == "q":
                try:
                    quality = float(value)
                except ValueError:
                    quality = 0.0
        if media:
            ranges.append((media.lower(), quality))
    return ranges


def _accepted_media_type(accept: str | None) -> str:
    """The offered media type the `Accept` header prefers (RFC 9110 §12.5.1).

    An offered type takes the q of the most specific range that matches it; the highest q
    wins, then the more specific match, then JSON.

    Raises:
        ServiceError: 406 when neither offered type is acceptable.
    """
    if accept is None or not accept.strip():
        return JSON_MEDIA_TYPE
    ranges = _media_ranges(accept)
    ranked: list[tuple[float, int, int, str]] = []
    for order, offered in enumerate(OFFERED_MEDIA_TYPES):
        patterns = {offered: 2, offered.split("/")[0] + "/*": 1, "*/*": 0}
        matches = [(patterns[m], q) for m, q in ranges if m in patterns]
        if matches:
            specificity, quality = max(matches)
            if quality > 0.0:
                ranked.append((quality, specificity, -order, offered))
    if not ranked:
        raise ServiceError(
            f"Accept {accept!r} allows none of the offered media types: "
            f"{', '.join(OFFERED_MEDIA_TYPES)}.",
            status=406,
            title="Not Acceptable",
            offered=list(OFFERED_MEDIA_TYPES),
        )
    return max(ranked)[3]


def get_speech_analyzer(request: Request) -> LanguageAnalyzer:
    """The app's analyzer (`app.state.speech_analyzer`), else the packaged SpeechAnalyzer."""
    analyzer: LanguageAnalyzer | None = getattr(request.app.state, "speech_analyzer", None)
    if analyzer is None:
        from nova.speech import SpeechAnalyzer

        return SpeechAnalyzer.load()
    return analyzer


def check_limits(speech: TaggedSpeech, settings: NovaSettings) -> None:
    max_words = settings.max_words
    if len(speech.words) > max_words:
        raise ContentTooLargeError(
            f"The speech has {len(speech.words)} words; at most {max_words} are accepted "
            "(setting NOVA_MAX_WORDS). Split it into shorter requests.",
            limit=max_words,
            limit_name="max_words",
        )
    max_duration_s = settings.max_duration_s
    if speech.duration > max_duration_s:
        raise ContentTooLargeError(
            f"The speech lasts {speech.duration} s; at most {max_duration_s} s are accepted "
            "(setting NOVA_MAX_DURATION_S). Split it into shorter requests.",
            limit=max_duration_s,
            limit_name="max_duration_s",
        )


router = APIRouter(prefix="/v1", tags=["scripts"])

_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The gesture script, as JSON or (Accept: text/x-gesture-script) in the "
        "text form of the paper's appendix.",
        "content": {
            TEXT_SCRIPT_MEDIA_TYPE: {"schema": {"type": "string"}, "example": TEXT_SCRIPT_EXAMPLE}
        },
    },
    404: UNKNOWN_SPEAKER_DOC,
    406: {"description": "The Accept header allows neither JSON nor the text form."},
    413: {"description": "More words or a longer speech than the server accepts."},
    422: {"description": "Invalid speech or options, or an unsupported language."},
    503: {"description": "Planning is at its limit in this worker; retry after Retry-After."},
}

PLAN_LANE = "plan"
"""The work lane planning runs in (`service_common.work_lanes`)."""


@router.post(
    "/scripts",
    response_model=GestureScript,
    responses=_RESPONSES,
    summary="Generate a speaker-specific gesture script for tagged speech (§5)",
)
async def create_script(
    body: Annotated[ScriptRequest, Body(openapi_examples=SCRIPT_EXAMPLES)],
    request: Request,
    accept: Annotated[
        str | None,
        Header(
            description=f"{JSON_MEDIA_TYPE} (default) or {TEXT_SCRIPT_MEDIA_TYPE} for the "
            "paper's text form (in Swagger UI: the media type menu of the answer).",
        ),
    ] = None,
) -> Response:
    """Plan gestures, head and body rotations for `speech` in the style of `speaker`."""
    return await work_lane(request, PLAN_LANE).run(request, plan_script, body, request, accept)


def plan_script(body: ScriptRequest, request: Request, accept: str | None) -> Response:
    """The work of `POST /v1/scripts` (CPU-bound: run it in the plan lane).

    `POST /v1/animate` calls it too, so it takes its dependencies from `request`.
    """
    media_type = _accepted_media_type(accept)
    speech, speech_report = tagged_speech_for(body.speech)
    check_limits(speech, request.app.state.settings)
    profile = get_profile_store(request).get(body.speaker)
    analyzer = get_speech_analyzer(request)
    supported = tuple(analyzer.supported_languages)
    if primary_language(speech.language) not in supported:
        raise UnprocessableError(
            f"Unsupported language {speech.language!r}; supported languages: "
            f"{', '.join(supported)} (region subtags such as 'en-US' are accepted).",
            supported=list(supported),
        )
    seed = body.seed
    if seed is None:
        seed = request_seed(body.speaker, speech, body.options)
    try:
        script = generate_script(speech, profile, analyzer, seed=seed, options=body.options)
    except PlanningError as error:
        raise GenerationFailedError(
            f"Speaker {body.speaker!r} cannot be used for generation: {error}"
        ) from error
    except UnsupportedPhoneticsLanguageError as error:
        raise UnprocessableError(
            f"{error.detail} Send options.face = 'none' to plan without a face.",
            supported=list(error.supported),
        ) from error
    except PhoneticsError as error:
        raise GenerationFailedError(f"Phonemes for the face failed: {error.detail}") from error
    headers = {
        **speech_report.headers(),
        PHONEME_SOURCE_HEADER: phoneme_source_summary(script.words),
    }
    if media_type == TEXT_SCRIPT_MEDIA_TYPE:
        return Response(
            content=render_text_script(script),
            media_type=f"{TEXT_SCRIPT_MEDIA_TYPE}; charset=utf-8",
            headers=headers,
        )
    return Response(
        content=script.model_dump_json(),
        media_type=JSON_MEDIA_TYPE,
        headers=headers,
    )
