"""A synthetic, realistic-sized gesture profile: 20 lexemes, 28 Table VII tags, 240 GestureDB
samples, drawn from a seeded generator (no corpus behind it)."""

from __future__ import annotations

from collections.abc import Sequence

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
            builder="gesture_tools.synthetic.profile",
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
