"""TaggedSpeech v1: words with TTS timings, discourse segments and information structure.

The input of gesture generation (paper §5): every word has begin and end times, the text is
segmented into utterances (§4.1.1) and tagged with theme, rheme and focus.

Contract 1.1 (additive) lets a word carry its phonemes: `Word.phonemes` (a list of
`{symbol, start, end, stress}`, see `gesture_schemas.phonemes`) and `Word.phoneme_source`
(`"vendor" | "aligner" | "espeak" | "g2p"`). Every 1.0 document stays valid.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Final, Literal, Self

from pydantic import Field, ModelWrapValidatorHandler, model_validator

from gesture_schemas.base import TIME_TOLERANCE_S, ContractModel, Seconds, WordIndex
from gesture_schemas.enums import InformationKind, MonologueLabel
from gesture_schemas.phonemes import Phoneme, PhonemeSource, check_phonemes_in_word

TAGGED_SPEECH_VERSION: Final = "1.1"


def _is_none(value: object) -> bool:
    return value is None


class Word(ContractModel):
    """One spoken word with its begin and end time as the TTS (or an aligner) reports them.

    Fields: `text`, `start`, `end` (seconds); since 1.1 optionally `phonemes` (ordered,
    non-overlapping, inside [start, end] within 1 ms, symbols from the inventory) and
    `phoneme_source` (`"vendor" | "aligner" | "espeak" | "g2p"`), present exactly when
    `phonemes` is.
    """

    text: str = Field(min_length=1, max_length=200, description="The word as written.")
    start: Seconds = Field(description="Word begin time in seconds.")
    end: Seconds = Field(description="Word end time in seconds; end >= start.")
    phonemes: tuple[Phoneme, ...] | None = Field(
        default=None,
        # Absent, not null: a document without it serializes exactly as in 1.0.
        exclude_if=_is_none,
        min_length=1,
        max_length=64,
        description=(
            "Contract 1.1: the word's phonemes with absolute times in seconds, in order, not "
            "overlapping, inside the word's span (1 ms tolerance). Absent: not known."
        ),
    )
    phoneme_source: PhonemeSource | None = Field(
        default=None,
        # Absent, not null: a document without it serializes exactly as in 1.0.
        exclude_if=_is_none,
        description=(
            "Contract 1.1: where the phonemes came from: 'vendor' (the TTS's own viseme or "
            "phoneme marks), 'aligner' (a forced aligner's phone tier, e.g. Montreal Forced "
            "Aligner's TextGrid), 'espeak' (a local espeak-ng synthesis, its own events), 'g2p' "
            "(grapheme-to-phoneme with durations distributed inside the word). Given exactly "
            "when phonemes are."
        ),
    )

    @model_validator(mode="wrap")
    @classmethod
    def _end_after_start(cls, value: Any, handler: ModelWrapValidatorHandler[Self]) -> Self:
        # A Word given as a Word was checked when it was built (it is frozen). Pydantic runs
        # an "after" validator again on every instance passed in, which for a script's words
        # meant checking every phoneme of every word a second time, per request.
        if type(value) is cls:
            return value
        word = handler(value)
        if word.end < word.start:
            raise ValueError(
                f"word {word.text!r}: end ({word.end} s) must be >= start ({word.start} s)"
            )
        if (word.phonemes is None) != (word.phoneme_source is None):
            raise ValueError(
                f"word {word.text!r}: phoneme_source must be given exactly when phonemes are "
                "(one of 'vendor', 'aligner', 'espeak', 'g2p')"
            )
        if word.phonemes is not None:
            check_phonemes_in_word(word.phonemes, word.text, word.start, word.end)
        return word


class WordSpan(ContractModel):
    """A half-open range of word indices [start_word, end_word), as in a Python slice."""

    start_word: WordIndex = Field(description="Index of the first word in the span.")
    end_word: WordIndex = Field(description="Index one past the last word (exclusive).")

    @model_validator(mode="after")
    def _nonempty(self) -> Self:
        if self.end_word <= self.start_word:
            raise ValueError(
                f"span [{self.start_word}, {self.end_word}): end_word must be > start_word "
                "(end_word is exclusive, like a Python slice)"
            )
        return self


class Utterance(WordSpan):
    """A discourse segment (a clause in the sense of RST, §4.1.1)."""


class InformationSpan(WordSpan):
    """A theme, rheme or focus span (§4.1.1)."""

    kind: InformationKind = Field(description="theme, rheme or focus.")


class MonologueSegment(WordSpan):
    """A labelled monologue segment such as a joke opening or punchline (§5.3)."""

    label: MonologueLabel = Field(description="Segment label used by body-rotation rules.")


def check_words_ordered(words: Sequence[Word], where: str = "words") -> None:
    """Raise ValueError unless the words are in time order and do not overlap."""
    for i in range(1, len(words)):
        prev, cur = words[i - 1], words[i]
        if cur.start + TIME_TOLERANCE_S < prev.end:
            raise ValueError(
                f"{where}[{i}] ({cur.text!r}) starts at {cur.start} s before {where}[{i - 1}] "
                f"({prev.text!r}) ends at {prev.end} s: words must be ordered and not overlap"
            )


def check_spans_inside(spans: Sequence[WordSpan], n_words: int, where: str) -> None:
    """Raise ValueError if a span reaches past the word list."""
    for i, span in enumerate(spans):
        if span.end_word > n_words:
            raise ValueError(
                f"{where}[{i}] = [{span.start_word}, {span.end_word}) reaches past the "
                f"{n_words} words (end_word must be <= {n_words})"
            )


def check_spans_disjoint(spans: Sequence[WordSpan], where: str) -> None:
    """Raise ValueError unless the spans are in order and do not overlap."""
    for i in range(1, len(spans)):
        if spans[i].start_word < spans[i - 1].end_word:
            raise ValueError(
                f"{where}[{i}] starts at word {spans[i].start_word} inside {where}[{i - 1}] "
                f"(which ends at word {spans[i - 1].end_word}): spans must be ordered and disjoint"
            )


class TaggedSpeech(ContractModel):
    """Speech to be gestured: words with timings, utterances and information structure.

    Defaults when parts are absent: without `utterances` the whole text is one utterance. Where
    `information_structure` has no span in an utterance, the whole utterance is a rheme with its
    focus on the last content word (the generator applies this default).
    """

    schema_version: Literal["1.0", "1.1"] = Field(
        default=TAGGED_SPEECH_VERSION,
        description="TaggedSpeech schema version; 1.1 adds the words' optional phonemes.",
    )
    language: str = Field(
        pattern=r"^[a-z]{2}(-[A-Z]{2})?$",
        description="BCP 47 language of the words, e.g. 'en' or 'de'.",
    )
    words: tuple[Word, ...] = Field(
        min_length=1, description="The words in spoken order, with times in seconds."
    )
    utterances: tuple[Utterance, ...] = Field(
        default=(),
        description=(
            "Discourse segments as word spans, ordered and disjoint. Empty: the whole text is one "
            "utterance."
        ),
    )
    information_structure: tuple[InformationSpan, ...] = Field(
        default=(),
        description=(
            "Theme, rheme and focus spans. Themes and rhemes are disjoint; a focus lies inside a "
            "theme or rheme. Where an utterance has none, the whole utterance is a rheme with its "
            "focus on the last content word."
        ),
    )
    monologue_segments: tuple[MonologueSegment, ...] = Field(
        default=(),
        description="Optional monologue labels (joke opening, punchline) used by JL's body rules.",
    )
    timing_source: Literal["measured", "estimated"] = Field(
        default="measured",
        description="'estimated' when word times come from a duration model rather than a TTS.",
    )

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        n = len(self.words)
        check_words_ordered(self.words)
        check_spans_inside(self.utterances, n, "utterances")
        check_spans_disjoint(self.utterances, "utterances")
        check_spans_inside(self.information_structure, n, "information_structure")
        check_spans_inside(self.monologue_segments, n, "monologue_segments")
        check_spans_disjoint(self.monologue_segments, "monologue_segments")
        outer = sorted(
            (s for s in self.information_structure if s.kind is not InformationKind.FOCUS),
            key=lambda s: s.start_word,
        )
        check_spans_disjoint(outer, "information_structure (theme/rheme)")
        return self

    @property
    def duration(self) -> float:
        """End time of the last word in seconds."""
        return self.words[-1].end
