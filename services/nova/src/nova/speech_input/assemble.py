"""From an adapter's words to TaggedSpeech and its report: checks, utterances, structure.

Checks, each naming the entry of the document at fault: times finite and non-negative, a word's
end not before its start, each word starting no earlier than the previous one (else "times go
backwards") and no earlier than the previous word's end (else "words overlap"), with the
contract's tolerance of `TIME_TOLERANCE_S`; a word's text at most `MAX_WORD_CHARS` characters.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from gesture_schemas.base import TIME_TOLERANCE_S
from gesture_schemas.speech import TaggedSpeech, Utterance, Word
from nova.speech_input.errors import (
    EmptyDocumentError,
    MalformedDocumentError,
    OverlapError,
    TimeOrderError,
)
from nova.speech_input.report import AdapterReport
from nova.speech_input.request import SpeechInputOptions
from nova.speech_input.segmentation import utterance_spans
from nova.speech_input.source_words import AdaptedDocument, SourceWord
from nova.speech_input.structure import information_structure

MAX_WORD_CHARS = 200
"""The contract's longest word text (`gesture_schemas.speech.Word.text`)."""


def check_times(words: Sequence[SourceWord]) -> None:
    """Raise unless every word's times are valid and the words are ordered and disjoint.

    Raises:
        TimeOrderError: a time is not finite or negative, an end precedes its start, or a word
            starts before the previous word started.
        OverlapError: a word starts before the previous word ended.
    """
    previous: SourceWord | None = None
    for word in words:
        for name, value in (("start", word.start_s), ("end", word.end_s)):
            if not math.isfinite(value) or value < 0.0:
                raise TimeOrderError(
                    f"{word.label} ({word.text!r}): {name} time {value} s must be a finite "
                    "number >= 0",
                    pointer=word.pointer,
                )
        if word.end_s + TIME_TOLERANCE_S < word.start_s:
            raise TimeOrderError(
                f"{word.label} ({word.text!r}) ends at {word.end_s} s before it starts at "
                f"{word.start_s} s",
                pointer=word.pointer,
            )
        if previous is not None:
            if word.start_s + TIME_TOLERANCE_S < previous.start_s:
                raise TimeOrderError(
                    f"{word.label} ({word.text!r}) starts at {word.start_s} s, before "
                    f"{previous.label} ({previous.text!r}) which starts at {previous.start_s} s: "
                    "times go backwards; words must come in spoken order",
                    pointer=word.pointer,
                )
            if word.start_s + TIME_TOLERANCE_S < previous.end_s:
                raise OverlapError(
                    f"{word.label} ({word.text!r}) starts at {word.start_s} s, before "
                    f"{previous.label} ({previous.text!r}) ends at {previous.end_s} s: words "
                    "must not overlap",
                    pointer=word.pointer,
                )
        previous = word


def _contract_word(word: SourceWord, previous_end_s: float) -> Word:
    if len(word.text) > MAX_WORD_CHARS:
        raise MalformedDocumentError(
            f"{word.label}: a word of {len(word.text)} characters (at most {MAX_WORD_CHARS}); "
            "is whitespace missing between words?",
            pointer=word.pointer,
        )
    # Within the tolerance check_times allows, start at the previous end so that the contract's
    # own (equally tolerant) check can never see an overlap.
    start_s = max(word.start_s, previous_end_s)
    end_s = max(word.end_s, start_s)
    if not word.phonemes:
        return Word(text=word.text, start=start_s, end=end_s)
    # The same shift for the phonemes, which must stay inside the word.
    phonemes = tuple(
        p.model_copy(update={"start": max(p.start, start_s), "end": max(p.end, start_s)})
        for p in word.phonemes
    )
    return Word(
        text=word.text,
        start=start_s,
        end=end_s,
        phonemes=phonemes,
        phoneme_source=word.phoneme_source,
    )


def assemble(
    document: AdaptedDocument,
    *,
    format_name: str,
    language: str,
    options: SpeechInputOptions,
) -> tuple[TaggedSpeech, AdapterReport]:
    """TaggedSpeech from an adapter's words, with utterances and information structure.

    Raises:
        EmptyDocumentError: no words.
        TimeOrderError, OverlapError, MalformedDocumentError: see `check_times`.
        UnsupportedLanguageError: automatic structure for a language without word lists.
    """
    words = document.words
    if not words:
        raise EmptyDocumentError(
            f"The {format_name} document holds no words (only pauses, punctuation or nothing).",
            pointer="/document",
        )
    check_times(words)
    contract_words: list[Word] = []
    previous_end_s = 0.0
    for word in words:
        contract_words.append(_contract_word(word, previous_end_s))
        previous_end_s = contract_words[-1].end
    automatic = options.structure == "auto"
    spans = utterance_spans(
        words, automatic=automatic, measured=document.timing_source == "measured"
    )
    structure, source = information_structure(words, spans, language, automatic=automatic)
    utterances = tuple(Utterance(start_word=a, end_word=b) for a, b in spans)
    speech = TaggedSpeech(
        language=language,
        words=tuple(contract_words),
        utterances=utterances,
        information_structure=structure,
        timing_source=document.timing_source,
    )
    report = AdapterReport(
        format=format_name,
        word_count=len(contract_words),
        timing_source=document.timing_source,
        interpolated_words=tuple(i for i, w in enumerate(words) if w.interpolated),
        structure=source,
        tier=document.tier,
        notes=document.notes,
    )
    return speech, report
