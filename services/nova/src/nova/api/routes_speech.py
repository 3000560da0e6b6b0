"""`POST /v1/speech`: text -> espeak-ng speech: the WAV and the TaggedSpeech that matches it.

A user without a cloud TTS hears and sees the same speech: espeak-ng speaks the text and its own
word and phoneme events are the TaggedSpeech's timings and phonemes (speech format "espeak",
`nova.speech_input.espeak`). The response is JSON, easy for a browser:

    {"speech": TaggedSpeech, "audio": {"media_type": "audio/wav", "sample_rate_hz": 22050,
     "duration_s": 3.5, "base64": "UklGR..."}, "notes": [...]}

so that a page plays `new Audio("data:audio/wav;base64," + body.audio.base64)` and passes
`body.speech` on to `POST /v1/scripts` or `/v1/animate` unchanged. `Accept: audio/wav` returns
only the WAV (the same bytes). Headers: `X-Speech-Format: espeak`, `X-Timing-Source: measured`,
`X-Phoneme-Source`. Errors: 422 for invalid input or a language without an espeak-ng voice
(listing the supported ones), 413 over the word or duration limits, 500 when espeak-ng is
missing on the server.
"""

from __future__ import annotations

import base64
from typing import Annotated, Any, Final, Literal

from fastapi import APIRouter, Body, Header, Request
from pydantic import BaseModel, ConfigDict, Field
from starlette.responses import Response

from gesture_schemas.speech import TaggedSpeech
from nova.api.routes_scripts import PHONEME_SOURCE_HEADER, check_limits
from nova.api.speech_problems import speech_problem, synthesizer_problem
from nova.phonetics import phoneme_source_summary
from nova.phonetics.errors import EspeakSynthesisError, EspeakUnavailableError
from nova.phonetics.wav import WAV_MEDIA_TYPE, duration_s, wav_bytes
from nova.speech_input.convert import synthesize_speech
from nova.speech_input.errors import SpeechInputError
from nova.speech_input.request import LANGUAGE_PATTERN, EspeakInput, SpeechInputOptions
from service_common.errors import UnprocessableError

JSON_MEDIA_TYPE: Final = "application/json"
MAX_TEXT_CHARS: Final = 20_000


class SpeechRequest(BaseModel):
    """Text for espeak-ng to speak."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    text: str = Field(min_length=1, max_length=MAX_TEXT_CHARS, description="The text to speak.")
    language: str = Field(
        pattern=LANGUAGE_PATTERN, description="'en', 'en-US', 'en-GB' or 'de' (and regions)."
    )
    rate_wpm: int = Field(default=175, ge=80, le=450, description="Words per minute.")
    options: SpeechInputOptions = Field(
        default_factory=SpeechInputOptions,
        description="Automatic utterances and information structure ('auto') or none.",
    )


class SpeechAudio(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    media_type: Literal["audio/wav"] = Field(description="Always audio/wav (mono, 16-bit PCM).")
    sample_rate_hz: int = Field(description="Sample rate of the WAV in Hz.")
    duration_s: float = Field(description="Length of the audio in seconds.")
    base64: str = Field(description="The WAV file, base64-encoded.")


class SpeechResponse(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    speech: TaggedSpeech = Field(description="Words, phonemes and structure matching the audio.")
    audio: SpeechAudio
    notes: list[str] = Field(description="What the conversion dropped or chose.")


def _wants_wav(accept: str | None) -> bool:
    if not accept:
        return False
    media = [part.split(";")[0].strip().lower() for part in accept.split(",")]
    return any(m in (WAV_MEDIA_TYPE, "audio/x-wav", "audio/*") for m in media) and not any(
        m in (JSON_MEDIA_TYPE, "application/*") for m in media
    )


router = APIRouter(prefix="/v1", tags=["speech"])

_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "JSON with the TaggedSpeech and the base64 WAV, or (Accept: audio/wav) "
        "the WAV alone.",
        "content": {WAV_MEDIA_TYPE: {"schema": {"type": "string", "format": "binary"}}},
    },
    413: {"description": "More words or a longer speech than the server accepts."},
    422: {"description": "Invalid text or options, or a language without an espeak-ng voice."},
    500: {"description": "espeak-ng is not installed on the server."},
}

_EXAMPLES = {
    "english": {
        "summary": "A sentence in English",
        "value": {"text": "Maybe Bob will pay. Hello, big world!", "language": "en"},
    },
    "german": {
        "summary": "Ein Satz auf Deutsch",
        "value": {"text": "Der Sturm kommt heute Abend.", "language": "de", "rate_wpm": 160},
    },
}


@router.post(
    "/speech",
    response_model=SpeechResponse,
    responses=_RESPONSES,
    summary="Speak text with espeak-ng: the WAV and the TaggedSpeech that matches it",
)
def create_speech(
    body: Annotated[SpeechRequest, Body(openapi_examples=_EXAMPLES)],
    request: Request,
    accept: Annotated[str | None, Header()] = None,
) -> Response:
    """Synthesize `text`; word and phoneme times are espeak-ng's own events."""
    espeak = EspeakInput(
        format="espeak",
        language=body.language,
        document=body.text,
        rate_wpm=body.rate_wpm,
        options=body.options,
    )
    try:
        speech, report, synthesis = synthesize_speech(espeak)
    except SpeechInputError as error:
        raise speech_problem(error, prefix="") from error
    except EspeakUnavailableError as error:
        raise synthesizer_problem(error) from error
    except EspeakSynthesisError as error:
        raise UnprocessableError(f"espeak-ng could not speak the text: {error.detail}") from error
    check_limits(speech, request.app.state.settings)
    headers = {**report.headers(), PHONEME_SOURCE_HEADER: phoneme_source_summary(speech.words)}
    wav = wav_bytes(synthesis.samples, synthesis.sample_rate_hz)
    if _wants_wav(accept):
        return Response(content=wav, media_type=WAV_MEDIA_TYPE, headers=headers)
    payload = SpeechResponse(
        speech=speech,
        audio=SpeechAudio(
            media_type="audio/wav",
            sample_rate_hz=synthesis.sample_rate_hz,
            duration_s=duration_s(synthesis.samples, synthesis.sample_rate_hz),
            base64=base64.b64encode(wav).decode("ascii"),
        ),
        notes=list(report.notes),
    )
    return Response(content=payload.model_dump_json(), media_type=JSON_MEDIA_TYPE, headers=headers)
