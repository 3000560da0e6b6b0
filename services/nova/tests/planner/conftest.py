"""Fixtures of the planner tests: a hand-written profile, a lookup analyzer, speech builders."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from gesture_schemas.profile import GestureProfile
from gesture_schemas.speech import InformationSpan, MonologueSegment, TaggedSpeech, Utterance, Word
from gesture_tools.synthetic.lookup_analyzer import LookupAnalyzer

PROFILE_FILE = Path(__file__).parent / "data" / "profile_small.json"

PHRASES = {
    "you": "ADDRESSEE",
    "your": "ADDRESSEE",
    "all": "TOTALITY",
    "whole": "TOTALITY",
    "entire": "TOTALITY",
    "never": "NEGATION",
    "not": "NEGATION",
    "no": "NEGATION",
    "destroy": "DESTRUCT",
    "attack": "AGGRESSION",
    "civil war": "AGGRESSION",
    "battle": "AGGRESSION",
    "go": "LOCOMOTION",
    "came": "LOCOMOTION",
    "death star": "TITLE",
    "here": "DEIC_HERE",
    "now": "DEIC_HERE",
    "and": "CONJ_SEQ",
}

SpeechMaker = Callable[..., TaggedSpeech]


def make_speech(
    utterances: Sequence[str],
    *,
    word_s: float = 0.3,
    gap_s: float = 0.05,
    pause_s: float = 0.6,
    start_s: float = 0.5,
    information: Sequence[tuple[str, int, int]] = (),
    monologue: Sequence[tuple[str, int, int]] = (),
    language: str = "en",
) -> TaggedSpeech:
    """Speech of `utterances` (words split on spaces), each word `word_s` long."""
    words: list[Word] = []
    spans: list[Utterance] = []
    t = start_s
    for sentence in utterances:
        first = len(words)
        for text in sentence.split():
            words.append(Word(text=text, start=t, end=t + word_s))
            t += word_s + gap_s
        spans.append(Utterance(start_word=first, end_word=len(words)))
        t += pause_s
    return TaggedSpeech(
        language=language,
        words=tuple(words),
        utterances=tuple(spans),
        information_structure=tuple(
            InformationSpan(kind=kind, start_word=a, end_word=b) for kind, a, b in information
        ),
        monologue_segments=tuple(
            MonologueSegment(label=label, start_word=a, end_word=b) for label, a, b in monologue
        ),
    )


@pytest.fixture(scope="session")
def profile() -> GestureProfile:
    return GestureProfile.model_validate_json(PROFILE_FILE.read_text("utf-8"))


@pytest.fixture(scope="session")
def analyzer() -> LookupAnalyzer:
    return LookupAnalyzer(PHRASES)


@pytest.fixture
def speech_maker() -> SpeechMaker:
    return make_speech
