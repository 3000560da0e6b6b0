"""The benchmark speech: a 58 s, ~150-word talk-show text with estimated word times.

Written for this project. `make bench` plans it (`gesture_tools.bench_support.planning`); tests
use it as a realistic input. `BENCH_PHRASES` tags its words for a `LookupAnalyzer`, for tests
that must not depend on the speech analysis.
"""

from __future__ import annotations

from gesture_schemas.speech import InformationSpan, TaggedSpeech, Utterance, Word

BENCH_TEXT = (
    "Good evening and welcome to the show.",
    "You know, last week all the news was about the election.",
    "The president said he would never cancel the tax plan.",
    "Then on Tuesday he came back and destroyed the entire thing.",
    "Now here is the thing that nobody tells you.",
    "There is no plan, there is only a battle for the cameras.",
    "His team attacked the press and went home early.",
    "And the people? They did not win anything at all.",
    "So tonight we are going to talk about what is wrong with all of this.",
    "First, I want you to meet my guest, who came here from far away.",
    "She wrote a horrible little book about the whole thing and it is wonderful.",
    "We will be right back after this, so do not go anywhere.",
    "It is going to be a long night.",
    "Please welcome her, everybody, right now.",
)
"""Utterances of the benchmark speech (written for this project)."""

BENCH_DURATION_S = 58.0

BENCH_PHRASES = {
    "you": "ADDRESSEE",
    "all": "TOTALITY",
    "whole": "TOTALITY",
    "entire": "TOTALITY",
    "everybody": "TOTALITY",
    "never": "NEGATION",
    "not": "NEGATION",
    "no": "NEGATION",
    "nobody": "NEGATION",
    "cancel": "DESTRUCT",
    "destroyed": "DESTRUCT",
    "tuesday": "TIME_POINT",
    "came": "LOCOMOTION",
    "went": "LOCOMOTION",
    "going": "LOCOMOTION",
    "go": "LOCOMOTION",
    "now": "DEIC_HERE",
    "here": "DEIC_HERE",
    "tonight": "DEIC_HERE",
    "there is": "THERE_IS",
    "battle": "AGGRESSION",
    "attacked": "AGGRESSION",
    "win": "POS_AFFECT",
    "welcome": "POS_AFFECT",
    "wonderful": "POS_AFFECT",
    "wrong": "NEG_EVAL",
    "horrible": "NEG_EVAL",
    "first": "NUMBER",
    "far": "DISTANCE",
    "long": "DISTANCE",
    "and": "CONJ_SEQ",
    "what": "REL_PRONOUN",
    "who": "QUEST_PART_PERS",
    "he": "PERS_PRONOUN_OTHER",
    "she": "PERS_PRONOUN_OTHER",
    "they": "PERS_PRONOUN_OTHER",
    "i": "PERS_PRONOUN_SELF",
    "last week": "BEFORE",
    "after": "AFTER",
    "the president": "PERS_NAME",
    "that": "DEMONSTRATIVE",
    "this": "DEMONSTRATIVE",
}


def bench_speech() -> TaggedSpeech:
    """The benchmark speech: `BENCH_TEXT` with word times estimated from word lengths, scaled
    to `BENCH_DURATION_S`; every other utterance has a rheme, the rest use the default."""
    utterance_words = [sentence.split() for sentence in BENCH_TEXT]
    raw: list[tuple[str, float, float]] = []
    t = 0.3
    for words in utterance_words:
        for text in words:
            duration = 0.12 + 0.045 * len(text)
            raw.append((text, t, t + duration))
            t += duration + 0.04
        t += 0.5
    scale = BENCH_DURATION_S / raw[-1][2]
    words_out = tuple(Word(text=w, start=s * scale, end=e * scale) for w, s, e in raw)
    utterances: list[Utterance] = []
    information: list[InformationSpan] = []
    start = 0
    for index, words in enumerate(utterance_words):
        end = start + len(words)
        utterances.append(Utterance(start_word=start, end_word=end))
        if index % 2 == 1 and len(words) > 3:
            information.append(InformationSpan(kind="theme", start_word=start, end_word=start + 2))
            information.append(InformationSpan(kind="rheme", start_word=start + 2, end_word=end))
            information.append(InformationSpan(kind="focus", start_word=end - 2, end_word=end))
        start = end
    return TaggedSpeech(
        language="en",
        words=words_out,
        utterances=tuple(utterances),
        information_structure=tuple(information),
        timing_source="estimated",
    )
