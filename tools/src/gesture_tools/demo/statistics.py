"""The paper's published figures measured on a corpus: Table I unit sizes, Table II lexeme
shares, Table V sizes and Fig. 9 handedness. Used by the report and the tests; the numbers are
counted directly from the corpus tracks, independently of the profile builder.

A gesture belongs to the unit that contains its midpoint (as in the profile builder); sizes
above 6 are pooled as ``">6"`` in Table I.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_tools.demo.handedness import empirical_transitions
from gesture_tools.demo.spec import HANDEDNESS_ORDER

LARGE_UNIT = ">6"
TABLE_I_COLUMNS = ("1", "2", "3", "4", "5", "6", LARGE_UNIT)


@dataclass(frozen=True)
class CorpusFigures:
    """Published quantities measured on one corpus.

    Attributes:
        duration_s: media duration (Table V).
        phases, gestures, units: track sizes (Table V).
        unit_sizes: gestures per unit, one entry per unit, shape ``(U,)``.
        lexeme_counts: gestures per lexeme.
        handedness: P(h) in 2H, RH, LH order, shape ``(3,)``.
        transitions: P(h_i | h_{i-1}), rows and columns in 2H, RH, LH order, shape ``(3, 3)``.
        speech_end_s: end of the last word.
    """

    duration_s: float
    phases: int
    gestures: int
    units: int
    unit_sizes: tuple[int, ...]
    lexeme_counts: dict[str, int]
    handedness: np.ndarray
    transitions: np.ndarray
    speech_end_s: float

    def table_i_counts(self) -> dict[str, int]:
        """Units per Table I column."""
        counts = Counter(str(n) if n <= 6 else LARGE_UNIT for n in self.unit_sizes)
        return {column: counts.get(column, 0) for column in TABLE_I_COLUMNS}

    def lexeme_share(self, lexeme: str) -> float:
        """Share of ``lexeme`` among all gestures, in [0, 1]."""
        return self.lexeme_counts.get(lexeme, 0) / self.gestures


def unit_sizes(corpus: AnnotatedCorpus) -> tuple[int, ...]:
    """Gestures in each unit (by midpoint containment), shape ``(U,)``."""
    sizes = [0] * len(corpus.units)
    for phrase in corpus.phrases:
        middle = (phrase.start + phrase.end) / 2
        for k, unit in enumerate(corpus.units):
            if unit.start <= middle <= unit.end:
                sizes[k] += 1
                break
    return tuple(sizes)


def corpus_figures(corpus: AnnotatedCorpus) -> CorpusFigures:
    """Measure Tables I, II, V and Fig. 9 on ``corpus``."""
    hands = [p.handedness for p in corpus.phrases]
    counts = Counter(hands)
    unigram = np.array([counts.get(h, 0) for h in HANDEDNESS_ORDER], dtype=float)
    return CorpusFigures(
        duration_s=corpus.media_duration,
        phases=len(corpus.phases),
        gestures=len(corpus.phrases),
        units=len(corpus.units),
        unit_sizes=unit_sizes(corpus),
        lexeme_counts=dict(Counter(p.lexeme for p in corpus.phrases).most_common()),
        handedness=unigram / max(unigram.sum(), 1.0),
        transitions=empirical_transitions(hands),
        speech_end_s=corpus.words[-1].end,
    )
