"""An observer that learns a speaker from scripts it is shown, never from the profile.

The automatic analog of §7.1's reviewers: it is trained on re-creations of held-out corpus
material (`corpus_split`) and then names the speaker of novel-text scripts. It sees what a script
shows: the lexeme sequence, the handedness sequence, the g-unit sizes, the gesture rate and the
gesture space (height and hand-body distance of each gesture's start position, Table III).

    log L(script | observer) =   lexeme bigram + handedness bigram + Σ_u log P(size_u)
                               + log Poisson(n_gestures; rate · duration)
                               + Σ_g log P(height_g) + Σ_g log P(distance_g)

The first three factors are `style_model`'s interpolated tables, estimated here from counts in
the training scripts; the rate is the training scripts' gestures per second; the two space
factors are the training gestures' shares with SPACE_PSEUDO_COUNT added to every bucket.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType

from gesture_schemas.enums import Distance, Height
from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.profile import SEQUENCE_START
from gesture_tools.evaluation.paper_results import UNIT_SIZE_BUCKETS, unit_size_bucket
from gesture_tools.evaluation.style_model import (
    HANDS,
    UNIT_SIZE_PSEUDO_COUNT,
    InterpolatedBigram,
    ScriptFeatures,
)

MIN_RATE_PER_S = 1e-3
"""Floor of the learned rate, so that a speaker seen without gestures still scores finitely."""
SPACE_PSEUDO_COUNT = 0.5
"""Added to the count of every height and distance bucket (ours, as for the unit sizes)."""
TERMS = ("lexemes", "handedness", "unit sizes", "rate", "space")
"""The factors of log L, by name (`ScriptObserver.log_likelihood_terms`)."""
HEIGHTS = tuple(h.value for h in Height)
DISTANCES = tuple(d.value for d in Distance)


def _shares(values: Sequence[str], support: Sequence[str]) -> MappingProxyType[str, float]:
    counts = Counter(values)
    denominator = len(values) + SPACE_PSEUDO_COUNT * len(support)
    return MappingProxyType({v: (counts[v] + SPACE_PSEUDO_COUNT) / denominator for v in support})


def _bigram_counts(sequences: Sequence[Sequence[str]]) -> dict[str, dict[str, float]]:
    table: dict[str, dict[str, float]] = {}
    for sequence in sequences:
        previous = SEQUENCE_START
        for value in sequence:
            row = table.setdefault(previous, {})
            row[value] = row.get(value, 0.0) + 1.0
            previous = value
    return table


@dataclass(frozen=True)
class ScriptObserver:
    """A speaker as learned from `training` scripts' features (module docstring)."""

    lexemes: InterpolatedBigram
    hands: InterpolatedBigram
    unit_size_probability: MappingProxyType[str, float]
    rate_per_s: float
    height_probability: MappingProxyType[str, float]
    distance_probability: MappingProxyType[str, float]

    @classmethod
    def learn(cls, training: Sequence[ScriptFeatures]) -> ScriptObserver:
        if not training:
            raise ValueError("an observer needs at least one training script")
        lexeme_counts = Counter(x for f in training for x in f.lexemes)
        hand_counts = Counter(x for f in training for x in f.hands)
        sizes = Counter(unit_size_bucket(n) for f in training for n in f.unit_sizes)
        denominator = sum(sizes.values()) + UNIT_SIZE_PSEUDO_COUNT * len(UNIT_SIZE_BUCKETS)
        duration_s = sum(f.duration_s for f in training)
        gestures = sum(f.gesture_count for f in training)
        return cls(
            lexemes=InterpolatedBigram.of(
                tuple(lexeme_registry().names()),
                {k: float(v) for k, v in lexeme_counts.items()},
                _bigram_counts([f.lexemes for f in training]),
            ),
            hands=InterpolatedBigram.of(
                HANDS,
                {k: float(v) for k, v in hand_counts.items()},
                _bigram_counts([f.hands for f in training]),
            ),
            unit_size_probability=MappingProxyType(
                {
                    b: (sizes.get(b, 0) + UNIT_SIZE_PSEUDO_COUNT) / denominator
                    for b in UNIT_SIZE_BUCKETS
                }
            ),
            rate_per_s=max(gestures / duration_s if duration_s > 0 else 0.0, MIN_RATE_PER_S),
            height_probability=_shares([h for f in training for h in f.heights], HEIGHTS),
            distance_probability=_shares([d for f in training for d in f.distances], DISTANCES),
        )

    def log_likelihood(self, features: ScriptFeatures) -> float:
        """log L(script | observer), natural log (module docstring)."""
        return sum(self.log_likelihood_terms(features).values())

    def log_likelihood_terms(self, features: ScriptFeatures) -> dict[str, float]:
        """The factors of log L (module docstring) by name (`TERMS`), natural log."""
        sizes = sum(
            math.log(self.unit_size_probability[unit_size_bucket(n)]) for n in features.unit_sizes
        )
        mean = self.rate_per_s * features.duration_s
        n = features.gesture_count
        rate = n * math.log(mean) - mean - math.lgamma(n + 1) if mean > 0 else 0.0
        space = sum(math.log(self.height_probability[h]) for h in features.heights) + sum(
            math.log(self.distance_probability[d]) for d in features.distances
        )
        return {
            "lexemes": self.lexemes.log_likelihood(features.lexemes),
            "handedness": self.hands.log_likelihood(features.hands),
            "unit sizes": sizes,
            "rate": rate,
            "space": space,
        }
