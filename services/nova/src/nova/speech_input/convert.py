"""`convert`: a speech request -> (TaggedSpeech, AdapterReport). Pure, deterministic, linear.

Dispatch on the request's `format`: the format's adapter reads its document into words
(`SourceWord`), then `assemble` checks them and adds utterances and information structure.
A bare TaggedSpeech passes through unchanged; ``format: "tagged"`` does too unless its options
ask for automatic structure where it has none.
"""

from __future__ import annotations

from collections.abc import Callable

from gesture_schemas.speech import TaggedSpeech
from nova.phonetics.espeak_engine import EspeakSynthesis
from nova.speech_input.assemble import assemble
from nova.speech_input.azure import azure_words
from nova.speech_input.elevenlabs import elevenlabs_words
from nova.speech_input.espeak import espeak_document, espeak_words
from nova.speech_input.markup import markup_words
from nova.speech_input.mfa_json import mfa_json_words
from nova.speech_input.openai_transcript import openai_words
from nova.speech_input.plain_text import text_words
from nova.speech_input.polly import polly_words
from nova.speech_input.punctuation import split_token
from nova.speech_input.report import AdapterReport
from nova.speech_input.request import (
    AzureInput,
    ElevenLabsInput,
    EspeakInput,
    MarkupInput,
    MfaJsonInput,
    OpenAIInput,
    PollyInput,
    SpeechInputRequest,
    TaggedInput,
    TextGridInput,
    TextInput,
    WhisperXInput,
)
from nova.speech_input.source_words import AdaptedDocument, SourceWord
from nova.speech_input.textgrid import textgrid_words
from nova.speech_input.whisperx import whisperx_words

TAGGED_SPEECH_FORMAT = "tagged-speech"
"""The report's `format` for a bare TaggedSpeech (no `format` key)."""

_ADAPTERS: dict[type, Callable[..., AdaptedDocument]] = {
    PollyInput: polly_words,
    AzureInput: azure_words,
    ElevenLabsInput: elevenlabs_words,
    OpenAIInput: openai_words,
    WhisperXInput: whisperx_words,
    TextGridInput: textgrid_words,
    MfaJsonInput: mfa_json_words,
    MarkupInput: markup_words,
    TextInput: text_words,
    EspeakInput: espeak_words,
}


def _passthrough(speech: TaggedSpeech, format_name: str) -> tuple[TaggedSpeech, AdapterReport]:
    report = AdapterReport(
        format=format_name,
        word_count=len(speech.words),
        timing_source=speech.timing_source,
        structure="input" if speech.information_structure else "none",
    )
    return speech, report


def _tagged(request: TaggedInput) -> tuple[TaggedSpeech, AdapterReport]:
    speech = request.document
    if request.options.structure == "none" or speech.utterances or speech.information_structure:
        return _passthrough(speech, request.format)
    # Word texts may carry punctuation ("battle,"): split it off for the rules, keep the words.
    words = tuple(
        SourceWord(
            text=split_token(w.text).core or w.text,
            start_s=w.start,
            end_s=w.end,
            pointer=f"/document/words/{i}",
            label=f"words[{i}]",
            trailing=split_token(w.text).trailing,
        )
        for i, w in enumerate(speech.words)
    )
    rebuilt, report = assemble(
        AdaptedDocument(words=words, timing_source=speech.timing_source),
        format_name=request.format,
        language=speech.language,
        options=request.options,
    )
    merged = speech.model_copy(
        update={
            "utterances": rebuilt.utterances,
            "information_structure": rebuilt.information_structure,
        }
    )
    return TaggedSpeech.model_validate(merged.model_dump()), report


def convert(request: SpeechInputRequest | TaggedSpeech) -> tuple[TaggedSpeech, AdapterReport]:
    """TaggedSpeech and its provenance report from any accepted speech input.

    Raises:
        SpeechInputError: a subclass naming the mark, line, event or tier at fault.
    """
    if isinstance(request, TaggedSpeech):
        return _passthrough(request, TAGGED_SPEECH_FORMAT)
    if isinstance(request, TaggedInput):
        return _tagged(request)
    adapter = _ADAPTERS[type(request)]
    return assemble(
        adapter(request),
        format_name=request.format,
        language=request.language,
        options=request.options,
    )


def synthesize_speech(
    request: EspeakInput,
) -> tuple[TaggedSpeech, AdapterReport, EspeakSynthesis]:
    """`convert` for the espeak format, keeping the synthesized audio (for `POST /v1/speech`).

    Raises:
        SpeechInputError: see `nova.speech_input.espeak.espeak_document`.
        EspeakUnavailableError: libespeak-ng is missing (a server fault).
    """
    read = espeak_document(request)
    speech, report = assemble(
        read.document,
        format_name=request.format,
        language=request.language,
        options=request.options,
    )
    return speech, report, read.synthesis
