"""The speech request: a TaggedSpeech, or a backend's document tagged with its `format`.

`SpeechInputRequest` is a union discriminated by `format`; each member carries the raw document
as the vendor emits it (a JSON value, or a string for JSON Lines and TextGrid text), plus
`language` and `options`. Vendor objects ignore fields we do not read (`audio_base64`, `score`,
`tokens`, ...), so a response can be passed on unedited; our own fields forbid unknown keys.

`SpeechBody` is the field type for an HTTP body's `speech`: an object without a `format` key is
a TaggedSpeech (as before), one with it is a `SpeechInputRequest`. Its validation errors point at
the document as sent (`/document/3/time`), without the union tag pydantic would insert.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal, TypeAlias

from pydantic import (
    AliasChoices,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    TypeAdapter,
    ValidationError,
)
from pydantic_core import InitErrorDetails

from gesture_schemas.speech import TaggedSpeech

LANGUAGE_PATTERN = r"^[a-z]{2}(-[A-Z]{2})?$"
"""The language pattern of TaggedSpeech (BCP 47 primary subtag, optional region)."""

Milliseconds = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
SecondsValue = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Ticks = Annotated[int, Field(ge=0, description="100-nanosecond units (10,000 per millisecond).")]

TICKS_PER_SECOND = 10_000_000
_CLOCK_DURATION = re.compile(r"^(?:(\d+)\.)?(\d{1,2}):(\d{2}):(\d{2})(?:\.(\d{1,7}))?$")
_ISO_DURATION = re.compile(r"^PT(?:(\d+)H)?(?:(\d+)M)?(?:(\d+)(?:\.(\d{1,7}))?S)?$")


def _fraction_ticks(digits: str | None) -> int:
    """Ticks of a decimal fraction of a second written with at most 7 digits."""
    return int((digits or "").ljust(7, "0"))


def duration_ticks(value: object) -> object:
    """An Azure `WordBoundary` duration as ticks, from whichever SDK serialized it.

    The JS SDK gives ticks (an integer); .NET's `TimeSpan` serializes as ``"00:00:00.3620000"``
    (``[d.]hh:mm:ss[.fffffff]``), Python's `timedelta` prints as ``"0:00:00.362000"`` and
    serializes (pydantic, Java's `Duration`) as ISO 8601 ``"PT0.362S"``. A number with a fraction
    is refused: seconds, milliseconds or ticks cannot be told apart. Other values pass through
    for the integer validation.

    Raises:
        ValueError: a string in none of those forms, or a fractional number.
    """
    if isinstance(value, float) and not value.is_integer():
        raise ValueError(
            f"duration {value!r} has a fraction: send ticks (an integer, 100 ns each), or a "
            "duration string such as '00:00:00.3620000' or 'PT0.362S'"
        )
    if not isinstance(value, str):
        return value
    text = value.strip()
    if clock := _CLOCK_DURATION.match(text):
        days, hours, minutes, seconds, fraction = clock.groups()
        whole_s = ((int(days or 0) * 24 + int(hours)) * 60 + int(minutes)) * 60 + int(seconds)
        return whole_s * TICKS_PER_SECOND + _fraction_ticks(fraction)
    if (iso := _ISO_DURATION.match(text)) and text != "PT":
        hours, minutes, seconds, fraction = iso.groups()
        whole_s = (int(hours or 0) * 60 + int(minutes or 0)) * 60 + int(seconds or 0)
        return whole_s * TICKS_PER_SECOND + _fraction_ticks(fraction)
    raise ValueError(
        f"duration {value!r} is not ticks (an integer), a TimeSpan/timedelta string "
        "('00:00:00.3620000', '0:00:00.362000') or an ISO 8601 duration ('PT0.362S')"
    )


DurationTicks = Annotated[Ticks, BeforeValidator(duration_ticks)]
"""Ticks, also read from .NET `TimeSpan`, Python `timedelta` and ISO 8601 duration strings."""


class _Ours(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class _Vendor(BaseModel):
    """A vendor object: fields we do not read are ignored."""

    model_config = ConfigDict(frozen=True, extra="ignore", populate_by_name=True)


class SpeechInputOptions(_Ours):
    """What the conversion may add beyond what the document states."""

    structure: Literal["auto", "none"] = Field(
        default="auto",
        description=(
            "'auto': utterances from punctuation (or sentence marks, or pauses) and theme, "
            "rheme and focus by the documented rules wherever the input states none (§7.2). "
            "'none': only what the input states; the planner's default then applies."
        ),
    )
    rate_scale: float = Field(
        default=1.0,
        gt=0.0,
        le=4.0,
        description="Markup and text only: speaking rate relative to the language's default.",
    )


class _Input(_Ours):
    language: str = Field(
        pattern=LANGUAGE_PATTERN, description="Language of the words, e.g. 'en' or 'de-AT'."
    )
    options: SpeechInputOptions = Field(default_factory=SpeechInputOptions)


# --- Amazon Polly ---------------------------------------------------------------------------


class PollyMark(_Vendor):
    """One Polly speech mark (SynthesizeSpeech with OutputFormat=json)."""

    time: Milliseconds = Field(description="Milliseconds from the start of the audio.")
    type: Literal["sentence", "word", "viseme", "ssml"]
    start: int | None = Field(default=None, ge=0, description="UTF-8 byte offset (not visemes).")
    end: int | None = Field(default=None, ge=0, description="UTF-8 byte offset (not visemes).")
    value: str


_POLLY_MARKS: TypeAdapter[list[PollyMark]] = TypeAdapter(list[PollyMark])


def _polly_document(value: object) -> str | list[PollyMark]:
    # A string stays as sent: polly.py reads it line by line, naming the line of any error.
    # Without this, pydantic would report every error twice, once per union member.
    if isinstance(value, str):
        return value
    return _POLLY_MARKS.validate_python(value)


PollyDocument: TypeAlias = Annotated[
    str | list[PollyMark],
    PlainValidator(_polly_document, json_schema_input_type=str | list[PollyMark]),
]


class PollyInput(_Input):
    """Polly speech marks with the text (or SSML) that was sent to Polly."""

    format: Literal["polly"]
    text: str = Field(min_length=1, description="The exact Text sent to SynthesizeSpeech.")
    document: PollyDocument = Field(
        description="The speech marks: the JSON Lines stream as returned, or its objects."
    )


# --- Azure Speech ---------------------------------------------------------------------------


class AzureBoundary(_Vendor):
    """One `WordBoundary` event (JS SDK names; Python's snake_case and C#'s PascalCase too).

    `audioOffset` is in ticks in every SDK; `duration` is ticks in the JS SDK and a
    `TimeSpan` / `timedelta` in .NET / Python, read from their string forms (`duration_ticks`).
    """

    audio_offset: Ticks = Field(
        validation_alias=AliasChoices("audioOffset", "audio_offset", "AudioOffset")
    )
    duration: DurationTicks | None = Field(
        default=None,
        validation_alias=AliasChoices("duration", "Duration"),
        description="Ticks (JS SDK), or a TimeSpan / timedelta / ISO 8601 duration string.",
    )
    boundary_type: str | int = Field(
        default="Word",
        validation_alias=AliasChoices("boundaryType", "boundary_type", "BoundaryType"),
        description="Word / Punctuation / Sentence (also 'WordBoundary', ..., or 0, 1, 2).",
    )
    text: str = Field(validation_alias=AliasChoices("text", "Text"))
    text_offset: int | None = Field(
        default=None, validation_alias=AliasChoices("textOffset", "text_offset", "TextOffset")
    )
    word_length: int | None = Field(
        default=None, validation_alias=AliasChoices("wordLength", "word_length", "WordLength")
    )


class AzureViseme(_Vendor):
    """One `VisemeReceived` event: `audioOffset` in ticks and `visemeId` 0–21 (0: silence)."""

    audio_offset: Ticks = Field(
        validation_alias=AliasChoices("audioOffset", "audio_offset", "AudioOffset")
    )
    viseme_id: int = Field(
        ge=0,
        le=21,
        validation_alias=AliasChoices("visemeId", "viseme_id", "VisemeId"),
        description="Azure's viseme id, 0 (silence) to 21.",
    )


class AzureInput(_Input):
    """Azure Speech SDK `WordBoundary` events in the order they fired, and optionally the
    `VisemeReceived` events of the same synthesis (phonemes, `phoneme_source` 'vendor')."""

    format: Literal["azure"]
    document: list[AzureBoundary]
    visemes: list[AzureViseme] | None = Field(
        default=None,
        description="VisemeReceived events in the order they fired; absent: no phonemes.",
    )


# --- ElevenLabs -----------------------------------------------------------------------------


class ElevenLabsAlignment(_Vendor):
    characters: list[str]
    character_start_times_seconds: list[SecondsValue]
    character_end_times_seconds: list[SecondsValue]


class ElevenLabsDocument(_Vendor):
    """The JSON of `POST /v1/text-to-speech/{voice_id}/with-timestamps`."""

    alignment: ElevenLabsAlignment | None = None
    normalized_alignment: ElevenLabsAlignment | None = None


class ElevenLabsInput(_Input):
    format: Literal["elevenlabs"]
    document: ElevenLabsDocument
    alignment: Literal["alignment", "normalized_alignment"] = Field(
        default="alignment",
        description=(
            "Which alignment to read: 'alignment' follows the text as written (numbers as "
            "digits), 'normalized_alignment' the text as spoken. The other is used when the "
            "chosen one is absent."
        ),
    )


# --- OpenAI transcription -------------------------------------------------------------------


class OpenAIWord(_Vendor):
    word: str
    start: SecondsValue
    end: SecondsValue


class OpenAISegment(_Vendor):
    start: SecondsValue
    end: SecondsValue
    text: str = ""


class OpenAITranscript(_Vendor):
    """`POST /v1/audio/transcriptions` with response_format=verbose_json and
    timestamp_granularities[]=word."""

    text: str | None = None
    words: list[OpenAIWord] | None = None
    segments: list[OpenAISegment] | None = None


class OpenAIInput(_Input):
    format: Literal["openai"]
    document: OpenAITranscript


# --- WhisperX -------------------------------------------------------------------------------


class WhisperXWord(_Vendor):
    word: str
    start: SecondsValue | None = None
    end: SecondsValue | None = None
    score: float | None = None


class WhisperXSegment(_Vendor):
    start: SecondsValue | None = None
    end: SecondsValue | None = None
    text: str = ""
    words: list[WhisperXWord] = Field(default_factory=list)


class WhisperXDocument(_Vendor):
    """WhisperX's aligned JSON (`--output_format json`), or openai-whisper's word JSON."""

    segments: list[WhisperXSegment]


class WhisperXInput(_Input):
    format: Literal["whisperx"]
    document: WhisperXDocument


# --- Praat TextGrid and Montreal Forced Aligner --------------------------------------------


_PHONE_TIER_DESCRIPTION = (
    "Name of the phones tier (default: the speaker's 'NAME - phones' beside 'NAME - words', "
    "else phones, phone, Phones, ...; none present: words only). Its intervals (ARPAbet or "
    "IPA labels, as Montreal Forced Aligner writes them) become the words' phonemes, "
    "phoneme_source 'aligner'."
)
_PHONES_DESCRIPTION = "false: ignore the phones tier (the words only, as without one)."


class TextGridInput(_Input):
    format: Literal["textgrid"]
    document: str = Field(description="The TextGrid file's text, long or short form.")
    tier: str | None = Field(
        default=None, description="Name of the words tier (default: words, word, Words, ORT...)."
    )
    phone_tier: str | None = Field(default=None, description=_PHONE_TIER_DESCRIPTION)
    phones: bool = Field(default=True, description=_PHONES_DESCRIPTION)


class MfaTier(_Vendor):
    type: str = "interval"
    entries: list[tuple[float, float, str]] = Field(description="[start, end, label] each.")


class MfaDocument(_Vendor):
    """MFA's `--output_format json`: {start, end, tiers: {name: {type, entries}}}."""

    start: float | None = None
    end: float | None = None
    tiers: dict[str, MfaTier]


class MfaJsonInput(_Input):
    format: Literal["mfa-json"]
    document: MfaDocument
    tier: str | None = Field(default=None, description="Name of the words tier.")
    phone_tier: str | None = Field(default=None, description=_PHONE_TIER_DESCRIPTION)
    phones: bool = Field(default=True, description=_PHONES_DESCRIPTION)


# --- Text -----------------------------------------------------------------------------------


class MarkupInput(_Input):
    """Text with inline structure: ``[rheme]``, ``*focus*``, or SSML (<emphasis>, <break>)."""

    format: Literal["markup"]
    document: str = Field(min_length=1, max_length=100_000)


class TextInput(_Input):
    """Plain text: timings from the duration model, structure from the automatic rules."""

    format: Literal["text"]
    document: str = Field(min_length=1, max_length=100_000)


class EspeakInput(_Input):
    """Plain text NOVA speaks with espeak-ng: the synthesizer's own word and phoneme events
    become the timings (measured, not a duration model) and every word's phonemes
    (`phoneme_source` 'espeak'). `POST /v1/speech` returns the matching WAV as well."""

    format: Literal["espeak"]
    document: str = Field(min_length=1, max_length=20_000, description="The text to speak.")
    rate_wpm: int = Field(
        default=175,
        ge=80,
        le=450,
        description="Speaking rate in words per minute (espeak-ng's default 175).",
    )


class TaggedInput(_Ours):
    """A TaggedSpeech wrapped like the other formats; `options.structure='auto'` fills in
    utterances and information structure when it has neither."""

    format: Literal["tagged"]
    document: TaggedSpeech
    options: SpeechInputOptions = Field(
        default_factory=lambda: SpeechInputOptions(structure="none")
    )


SpeechInputRequest: TypeAlias = Annotated[
    PollyInput
    | AzureInput
    | ElevenLabsInput
    | OpenAIInput
    | WhisperXInput
    | TextGridInput
    | MfaJsonInput
    | MarkupInput
    | TextInput
    | EspeakInput
    | TaggedInput,
    Field(discriminator="format"),
]
"""A backend document tagged with its format."""

FORMATS: tuple[str, ...] = (
    "polly",
    "azure",
    "elevenlabs",
    "openai",
    "whisperx",
    "textgrid",
    "mfa-json",
    "markup",
    "text",
    "espeak",
    "tagged",
)
"""Every `format` value, in the order of the union."""

_REQUEST_ADAPTER: TypeAdapter[SpeechInputRequest] = TypeAdapter(SpeechInputRequest)
_MEMBERS = (
    PollyInput,
    AzureInput,
    ElevenLabsInput,
    OpenAIInput,
    WhisperXInput,
    TextGridInput,
    MfaJsonInput,
    MarkupInput,
    TextInput,
    EspeakInput,
    TaggedInput,
)


def _without_tag(error: Any, tag: object) -> InitErrorDetails:
    loc = tuple(error["loc"])
    if loc and loc[0] == tag:
        loc = loc[1:]
    details: InitErrorDetails = {"type": error["type"], "loc": loc, "input": error["input"]}
    if "ctx" in error:
        details["ctx"] = error["ctx"]
    return details


def parse_speech(value: object) -> TaggedSpeech | SpeechInputRequest:
    """Validate a body's `speech`: TaggedSpeech without a `format` key, else a format request.

    Raises:
        pydantic.ValidationError: with locations into the value as sent (no union tag).
    """
    if isinstance(value, (TaggedSpeech, *_MEMBERS)):
        return value
    if isinstance(value, dict) and "format" in value:
        try:
            return _REQUEST_ADAPTER.validate_python(value)
        except ValidationError as error:
            tag = value.get("format")
            raise ValidationError.from_exception_data(
                "speech", [_without_tag(e, tag) for e in error.errors()]
            ) from None
    return TaggedSpeech.model_validate(value)


SpeechBody: TypeAlias = Annotated[
    TaggedSpeech | SpeechInputRequest,
    PlainValidator(parse_speech, json_schema_input_type=TaggedSpeech | SpeechInputRequest),
]
"""The type of a body's `speech` field: TaggedSpeech (no `format`) or a `SpeechInputRequest`."""
