"""How likely a gesture script is under a speaker's profile: the classifier's score.

An automatic stand-in for the reviewers of §7.1, who learned a speaker's style from video and
then named the speaker of a clip. This model sees only the script and the profile's statistics
(§4.2), and scores three things a viewer can see:

    log L(script | profile) =   Σ_i log P_lex(l_i | l_{i-1})        lexeme sequence (bigram)
                              + Σ_i log P_hand(h_i | h_{i-1})       handedness sequence (Fig. 9)
                              + Σ_u log P_size(size_u)              g-unit sizes (Table I)

with l_{-1} = h_{-1} = '^' (the profiles' sequence start) at the first gesture of each script.
A profile's tables are sparse, so each factor is interpolated with lower orders and a uniform
floor, which keeps every probability positive and each distribution summing to 1:

    P_lex(l | p)  = w_bi P̂(l | p) + w_uni P̂(l) + w_flat / |lexemes|
    P_hand(h | p) = w_bi P̂(h | p) + w_uni P̂(h) + w_flat / 3
    P_size(b)     = (n_b + α) / (Σ n + α · 7)     over Table I's buckets 1..6, >6

A condition the profile never saw drops its bigram term and renormalizes the other weights.
The weights below are this evaluation's choice, not the paper's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Final

from gesture_schemas.enums import Handedness
from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.profile import SEQUENCE_START, GestureProfile
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.paper_results import UNIT_SIZE_BUCKETS, unit_size_bucket

BIGRAM_WEIGHT: Final = 0.7
UNIGRAM_WEIGHT: Final = 0.25
FLAT_WEIGHT: Final = 0.05
UNIT_SIZE_PSEUDO_COUNT: Final = 0.5
HANDS: Final = tuple(h.value for h in Handedness)


@dataclass(frozen=True)
class ScriptFeatures:
    """What the classifier sees of a script: sequences in time order, unit sizes."""

    lexemes: tuple[str, ...]
    hands: tuple[str, ...]
    unit_sizes: tuple[int, ...]
    duration_s: float = 0.0
    """The script's duration (the observer's gesture rate; the profile model ignores it)."""
    heights: tuple[str, ...] = ()
    """Per gesture, the height of its start position (Table III; the observer's gesture space,
    which the profile model ignores)."""
    distances: tuple[str, ...] = ()
    """Per gesture, the hand-body distance of its start position (Table III)."""
    rest_poses: tuple[str, ...] = ()
    """Per g-unit, the rest pose it retracts to (§5.2.4; fidelity only)."""
    rest_times_s: tuple[float, ...] = ()
    """Per g-unit, the time from its retraction's start to the next unit's start (the last
    unit: to the script's end), s: how long an onlooker sees its rest pose (fidelity only)."""

    @classmethod
    def of(cls, script: GestureScript) -> ScriptFeatures:
        gestures = script.gestures()
        starts = [
            g.stroke.start_position
            if g.stroke is not None
            else (g.hold.position if g.hold is not None else None)
            for g in gestures
        ]
        return cls(
            lexemes=tuple(g.lexeme for g in gestures),
            hands=tuple(g.handedness.value for g in gestures),
            unit_sizes=tuple(len(u.gestures) for u in script.units),
            duration_s=script.duration,
            heights=tuple(p.height.value for p in starts if p is not None),
            distances=tuple(p.distance.value for p in starts if p is not None),
            rest_poses=tuple(u.retraction.pose.value for u in script.units),
            rest_times_s=tuple(
                max(
                    (nxt.start if nxt is not None else script.duration) - u.retraction.start,
                    0.0,
                )
                for u, nxt in zip(script.units, (*script.units[1:], None), strict=True)
            ),
        )

    @property
    def gesture_count(self) -> int:
        return len(self.lexemes)


def _normalized(table: Mapping[str, float], support: Sequence[str]) -> dict[str, float]:
    """`table` restricted to `support` and scaled to sum 1 (empty if nothing is left)."""
    kept = {k: float(v) for k, v in table.items() if k in support and v > 0}
    total = sum(kept.values())
    return {k: v / total for k, v in kept.items()} if total > 0 else {}


@dataclass(frozen=True)
class InterpolatedBigram:
    """P(x | previous) = w_bi P̂(x|prev) + w_uni P̂(x) + w_flat / |support| (module docstring)."""

    support: tuple[str, ...]
    unigram: Mapping[str, float]
    bigram: Mapping[str, Mapping[str, float]]

    @classmethod
    def of(
        cls,
        support: Sequence[str],
        unigram: Mapping[str, float],
        bigram: Mapping[str, Mapping[str, float]],
    ) -> InterpolatedBigram:
        return cls(
            support=tuple(support),
            unigram=MappingProxyType(_normalized(unigram, support)),
            bigram=MappingProxyType(
                {
                    prev: MappingProxyType(row)
                    for prev, table in bigram.items()
                    if (row := _normalized(table, support))
                }
            ),
        )

    def probability(self, value: str, previous: str) -> float:
        weights = [(FLAT_WEIGHT, 1.0 / len(self.support) if value in self.support else 0.0)]
        if self.unigram:
            weights.append((UNIGRAM_WEIGHT, self.unigram.get(value, 0.0)))
        row = self.bigram.get(previous)
        if row is not None:
            weights.append((BIGRAM_WEIGHT, row.get(value, 0.0)))
        total_weight = sum(w for w, _ in weights)
        return sum(w * p for w, p in weights) / total_weight

    def log_likelihood(self, sequence: Sequence[str]) -> float:
        previous = SEQUENCE_START
        total = 0.0
        for value in sequence:
            total += math.log(self.probability(value, previous))
            previous = value
        return total


@dataclass(frozen=True)
class StyleModel:
    """A speaker's profile as the three factors of the module docstring."""

    speaker: str
    lexemes: InterpolatedBigram
    hands: InterpolatedBigram
    unit_size_probability: Mapping[str, float]

    @classmethod
    def of(cls, profile: GestureProfile) -> StyleModel:
        registry = tuple(lexeme_registry().names())
        counts = dict.fromkeys(UNIT_SIZE_BUCKETS, 0.0)
        for size, n in profile.unit_sizes.items():
            counts[unit_size_bucket(int(size))] += n
        denominator = sum(counts.values()) + UNIT_SIZE_PSEUDO_COUNT * len(UNIT_SIZE_BUCKETS)
        return cls(
            speaker=profile.speaker,
            lexemes=InterpolatedBigram.of(
                registry, profile.lexeme_frequency, profile.lexeme_bigram
            ),
            hands=InterpolatedBigram.of(HANDS, profile.handedness, profile.handedness_bigram),
            unit_size_probability=MappingProxyType(
                {b: (n + UNIT_SIZE_PSEUDO_COUNT) / denominator for b, n in counts.items()}
            ),
        )

    def log_likelihood(self, features: ScriptFeatures) -> float:
        """log L(script | profile), natural log (module docstring)."""
        sizes = sum(
            math.log(self.unit_size_probability[unit_size_bucket(n)]) for n in features.unit_sizes
        )
        return (
            self.lexemes.log_likelihood(features.lexemes)
            + self.hands.log_likelihood(features.hands)
            + sizes
        )
