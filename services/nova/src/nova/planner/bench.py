"""Benchmark of generation: a 58 s, ~150-word speech planned with a realistic profile.

    uv run python -m nova.planner.bench [REPEATS]

The profile is the shipped `jl` when there is one, else a synthetic one
(`synthetic_profile`: 20 lexemes, 28 Table VII tags, 240 GestureDB samples). The speech is an
original talk-show text (`BENCH_TEXT`) with estimated word times, analysed once with the real
`SpeechAnalyzer` when its data loads, else with a lookup table; the timed part is everything
after analysis (graph, creation, selection, handedness, handshape, units, unit planning,
rotations and the contract GestureScript), which is what the ≤ 20 ms budget is about.
Analysis is timed separately.
"""

from __future__ import annotations

import importlib
import statistics
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from gesture_schemas.enums import Distance, Handedness, Height, Radial, Trajectory
from gesture_schemas.position import Position
from gesture_schemas.profile import (
    SEQUENCE_START,
    GestureProfile,
    GestureSample,
    MeanStd,
    ProfileProvenance,
    RetractionThresholds,
    Smoothing,
)
from gesture_schemas.speech import InformationSpan, TaggedSpeech, Utterance, Word
from nova.pipeline import generate_script
from nova.planner.analysis import AnalysisLike, Analyzer
from nova.planner.lookup_analyzer import LookupAnalyzer
from nova.profile.shipped import shipped_profiles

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

TABLE_VII_TAGS = (
    "ADDRESSEE", "AFTER", "AGGRESSION", "AGREEMENT", "BEFORE", "CONJ_SEQ", "DEIC_HERE",
    "DEIC_THERE", "DEMONSTRATIVE", "DESTRUCT", "DISTANCE", "LOCOMOTION", "NEGATION", "NEG_EVAL",
    "NUMBER", "PERS_NAME", "PERS_PRONOUN_OTHER", "PERS_PRONOUN_SELF", "POSSESSIVE_OTHER",
    "POS_AFFECT", "PROCESS", "QUEST_PART", "QUEST_PART_PERS", "REL_PRONOUN", "THERE_IS",
    "TIME_POINT", "TITLE", "TOTALITY",
)  # fmt: skip

SYNTHETIC_LEXEMES = (
    "Cup", "PointingAbstract", "PointingPerson", "HandClap", "Shrug", "Progressive",
    "RaisedIndexfinger", "FlingDown", "Wipe", "Beat", "Calm", "Frame", "Eruptive", "Umbrella",
    "Fist", "Dismiss", "PointingSelf", "Chop", "Sweep", "FingerRing",
)  # fmt: skip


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


def _distribution(
    rng: np.random.Generator, keys: Sequence[str], sparsity: float
) -> dict[str, float]:
    weights = rng.gamma(0.6, size=len(keys)) * (rng.random(len(keys)) > sparsity)
    if weights.sum() == 0:
        weights[0] = 1.0
    weights = weights / weights.sum()
    return {k: float(w) for k, w in zip(keys, weights, strict=True) if w > 0}


def _position(rng: np.random.Generator, two_handed: bool) -> Position:
    heights = (Height.SHOULDER, Height.CHEST, Height.CHEST, Height.ABDOMEN, Height.BELT)
    return Position(
        height=heights[int(rng.integers(len(heights)))],
        distance=(Distance.NORMAL, Distance.CLOSE, Distance.FAR)[int(rng.integers(3))],
        radial=(Radial.FRONT, Radial.OUT, Radial.SIDE, Radial.FAR_OUT)[int(rng.integers(4))],
        hand_separation=float(rng.uniform(0.2, 2.0)) if two_handed else None,
    )


def synthetic_profile(seed: int = 2008) -> GestureProfile:
    """A deterministic, realistic-sized profile (module docstring)."""
    rng = np.random.default_rng(seed)
    lexemes = SYNTHETIC_LEXEMES
    hands = [h.value for h in Handedness]
    lexeme_given_tag = {tag: _distribution(rng, lexemes, 0.8) for tag in TABLE_VII_TAGS}
    samples: list[GestureSample] = []
    for index in range(240):
        lexeme = lexemes[index % len(lexemes)]
        hand = Handedness(hands[int(rng.integers(3))])
        kind = "h" if lexeme == "RaisedIndexfinger" and index % 2 else "s"
        two = hand is Handedness.BOTH
        samples.append(
            GestureSample(
                index=index,
                lexeme=lexeme,
                handedness=hand,
                kind=kind,
                trajectory=Trajectory.CURVED if rng.random() < 0.3 else Trajectory.STRAIGHT,
                start_position=_position(rng, two),
                end_position=_position(rng, two) if kind == "s" else None,
                stroke_count=int(rng.integers(1, 4)),
                stroke_duration=float(rng.uniform(0.15, 0.7)) if kind == "s" else None,
                hold_duration=float(rng.uniform(0.3, 1.5)),
                start=index * 2.0,
                end=index * 2.0 + 1.5,
            )
        )
    return GestureProfile(
        speaker="synthetic",
        display_name="Synthetic benchmark speaker",
        language="en",
        provenance=ProfileProvenance(
            corpus_sha256="0" * 64,
            corpus_format="synthetic",
            builder="nova.planner.bench",
            smoothing=Smoothing(method="none", alpha=0.0),
        ),
        corpus_duration=544.0,
        gesture_count=len(samples),
        unit_count=70,
        gesture_rate_per_min=25.0,
        tag_occurrences={tag: int(rng.integers(3, 40)) for tag in TABLE_VII_TAGS},
        lexeme_given_tag=lexeme_given_tag,
        lexeme_frequency=_distribution(rng, lexemes, 0.0),
        lexeme_bigram={
            prev: _distribution(rng, lexemes, 0.5) for prev in (SEQUENCE_START, *lexemes)
        },
        handedness=_distribution(rng, hands, 0.0),
        handedness_bigram={
            prev: _distribution(rng, hands, 0.0) for prev in (SEQUENCE_START, *hands)
        },
        handedness_given_lexeme={lex: _distribution(rng, hands, 0.2) for lex in lexemes},
        strokes={
            lex: MeanStd(mean=float(rng.uniform(1.0, 2.5)), std=float(rng.uniform(0, 0.8)), n=10)
            for lex in lexemes
        },
        delta_t_end={
            lex: MeanStd(mean=float(rng.uniform(-0.2, 0.6)), std=float(rng.uniform(0.1, 0.4)), n=10)
            for lex in lexemes
        },
        delta_t_start={
            "RaisedIndexfinger": MeanStd(mean=0.1, std=0.2, n=5),
        },
        unit_sizes={"1": 25, "2": 18, "3": 12, "4": 15},
        retractions=(),
        retraction_thresholds=RetractionThresholds(clasped_below=2.5, in_pockets_above=6.0),
        theta_unit=1.5,
        rotation_rules="jl",
        gesture_db=tuple(samples),
    )


def bench_analyzer() -> Analyzer:
    """The real `SpeechAnalyzer` if its data loads, else the lookup table `BENCH_PHRASES`."""
    try:
        speech_module: Any = importlib.import_module("nova.speech")
        analyzer: Analyzer = speech_module.SpeechAnalyzer.load()
        return analyzer
    except Exception:
        return LookupAnalyzer(BENCH_PHRASES)


def bench_profile() -> tuple[GestureProfile, str]:
    """The shipped `jl` profile if there is one, else `synthetic_profile()`."""
    shipped = shipped_profiles()
    if "jl" in shipped:
        return shipped["jl"], "shipped jl"
    return synthetic_profile(), "synthetic"


class _Precomputed:
    """An analyzer that returns one stored analysis (so that analysis is not timed)."""

    def __init__(self, analysis: AnalysisLike) -> None:
        self._analysis = analysis

    def analyze(self, words: Sequence[str], language: str) -> AnalysisLike:
        return self._analysis


def bench_generation(repeats: int = 50) -> dict[str, float]:
    """Median and 95th percentile in ms of planning the benchmark speech, over `repeats`.

    Keys: median_ms, p95_ms (planning after analysis), analysis_median_ms, words,
    duration_s, gestures (of the last run).
    """
    speech = bench_speech()
    profile, _ = bench_profile()
    analyzer = bench_analyzer()
    texts = [w.text for w in speech.words]
    analysis_ms: list[float] = []
    for _ in range(max(3, repeats // 5)):
        t0 = time.perf_counter()
        analysis = analyzer.analyze(texts, speech.language)
        analysis_ms.append((time.perf_counter() - t0) * 1e3)
    fixed = _Precomputed(analysis)
    generate_script(speech, profile, fixed, seed=0)  # warm caches (data files, imports)
    planning_ms: list[float] = []
    gestures = 0
    for seed in range(repeats):
        t0 = time.perf_counter()
        script = generate_script(speech, profile, fixed, seed=seed)
        planning_ms.append((time.perf_counter() - t0) * 1e3)
        gestures = len(script.gestures())
    ordered = sorted(planning_ms)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return {
        "median_ms": statistics.median(planning_ms),
        "p95_ms": p95,
        "analysis_median_ms": statistics.median(analysis_ms),
        "words": float(len(speech.words)),
        "duration_s": speech.duration,
        "gestures": float(gestures),
    }


def main(argv: Sequence[str] | None = None) -> None:
    args = list(sys.argv[1:] if argv is None else argv)
    repeats = int(args[0]) if args else 50
    _, profile_name = bench_profile()
    result = bench_generation(repeats)
    print(f"profile: {profile_name}; analyzer: {type(bench_analyzer()).__name__}")
    for key, value in result.items():
        print(f"{key}: {value:.3f}")


if __name__ == "__main__":
    main()
