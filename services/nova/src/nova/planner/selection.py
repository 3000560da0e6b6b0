"""Gesture selection (§5.2.2): the most likely path of non-overlapping candidate frames.

The desired number of gestures is N = round(rate_per_min · duration_s / 60) (half up), capped
by the most candidates that fit without overlapping. Among all time-ordered sequences of
exactly N pairwise non-overlapping candidates the paper's choice maximizes

    ∏_i ( w_s · P̂(g_i | s_i) + w_b · P̂(g_i | g_{i-1}) )

where s_i is the tag that triggered g_i and g_{i-1} the previous *selected* gesture ('^' for
the first). The factor depends only on consecutive pairs, so a dynamic programme over
(last candidate, count) in log space finds the exact optimum in O(N · M²) for M candidates,
vectorized over candidates. Ties go to the lower candidate index.

Beyond the paper, `sample_sequence` draws a sequence with probability proportional to its
score, exactly, by forward filtering (sums over the same programme) and backward sampling.

With pooled tag lexemes (`nova.planner.tag_lexemes`, beyond the paper) P̂(g_i | s_i) is the
lexeme's share P̃/w̃ of the tag's gestures (1 for a lexeme already drawn from it at creation,
which must not be weighted twice) and each factor is multiplied by the odds
w̃/(1 − w̃) that the tag carries a gesture at all (the conditional-Bernoulli weight of choosing
exactly N positions); for the paper's frames the odds are 1 and nothing changes.

Two candidates overlap when they share a word; a candidate may follow another whose last word
precedes its first word. If some factor is 0 (a zero weight and a zero probability) a sequence
containing it has score 0; when no sequence of N has a positive score, N is lowered until one
has.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from gesture_schemas.profile import SEQUENCE_START, GestureProfile
from nova.planner.frames import CandidateFrame, SelectedFrame

FloatArray = npt.NDArray[np.float64]


def desired_count(rate_per_min: float, duration_s: float) -> int:
    """N = round(rate · duration / 60), rounding halves up (§5.2.2)."""
    return math.floor(rate_per_min * duration_s / 60.0 + 0.5)


def precedence(candidates: Sequence[CandidateFrame]) -> npt.NDArray[np.bool_]:
    """(M, M): `[i, j]` is True when candidate j may directly follow candidate i."""
    ends = np.array([c.arc.end_word for c in candidates], dtype=np.int64)
    starts = np.array([c.arc.start_word for c in candidates], dtype=np.int64)
    return ends[:, None] <= starts[None, :]


def max_non_overlapping(candidates: Sequence[CandidateFrame]) -> int:
    """The largest number of pairwise non-overlapping candidates (greedy by earliest end)."""
    count, free_from = 0, -1
    for c in sorted(candidates, key=lambda c: c.arc.end_word):
        if c.arc.start_word >= free_from:
            count += 1
            free_from = c.arc.end_word
    return count


@dataclass(frozen=True, eq=False)
class SequenceModel:
    """Factors of the sequence score.

    Attributes:
        first: (M,) factor of candidate j as the first gesture (previous '^').
        transition: (M, M) factor of j following i; 0 where j may not follow i.
        allowed: (M, M) bool, `precedence`.
        p_tag: (M,) P̂(l_j|s_j).
        p_bigram_first: (M,) P̂(l_j|^).
        p_bigram: (M, M) P̂(l_j|l_i).
    """

    first: FloatArray
    transition: FloatArray
    allowed: npt.NDArray[np.bool_]
    p_tag: FloatArray
    p_bigram_first: FloatArray
    p_bigram: FloatArray

    @property
    def size(self) -> int:
        return int(self.first.shape[0])

    def log_first(self) -> FloatArray:
        with np.errstate(divide="ignore"):
            return np.log(self.first)

    def log_transition(self) -> FloatArray:
        with np.errstate(divide="ignore"):
            logs = np.log(self.transition)
        return np.where(self.allowed, logs, -np.inf)

    def score(self, sequence: Sequence[int]) -> float:
        """The product of factors of `sequence` (indices in time order); 0 if not allowed."""
        if not sequence:
            return 1.0
        total = float(self.first[sequence[0]])
        for i, j in itertools.pairwise(sequence):
            total *= float(self.transition[i, j]) if self.allowed[i, j] else 0.0
        return total


def sequence_model(
    candidates: Sequence[CandidateFrame],
    profile: GestureProfile,
    *,
    tag_weight: float,
    bigram_weight: float,
) -> SequenceModel:
    """The factors of §5.2.2 for `candidates`.

    A lexeme bigram missing from the profile is 0; without a '^' row the first gesture's
    bigram term uses the lexeme's overall frequency (Table II) instead.
    """
    lexemes = sorted({c.lexeme for c in candidates})
    index = {lexeme: k for k, lexeme in enumerate(lexemes)}
    table = np.zeros((len(lexemes), len(lexemes)), dtype=np.float64)
    for prev, row in profile.lexeme_bigram.items():
        if prev in index:
            for cur, p in row.items():
                if cur in index:
                    table[index[prev], index[cur]] = p
    start_row = profile.lexeme_bigram.get(SEQUENCE_START)
    if start_row is None:
        start_row = profile.lexeme_frequency
    start = np.array([start_row.get(lexeme, 0.0) for lexeme in lexemes], dtype=np.float64)
    lex = np.array([index[c.lexeme] for c in candidates], dtype=np.int64)
    p_tag = np.array([c.lexeme_share for c in candidates], dtype=np.float64)
    odds = np.array([c.gesture_odds for c in candidates], dtype=np.float64)
    p_bigram = table[lex[:, None], lex[None, :]]
    p_first = start[lex]
    allowed = precedence(candidates)
    transition = np.where(
        allowed, odds[None, :] * (tag_weight * p_tag[None, :] + bigram_weight * p_bigram), 0.0
    )
    return SequenceModel(
        first=odds * (tag_weight * p_tag + bigram_weight * p_first),
        transition=transition,
        allowed=allowed,
        p_tag=p_tag,
        p_bigram_first=p_first,
        p_bigram=p_bigram,
    )


def best_sequence(model: SequenceModel, n: int) -> tuple[int, ...]:
    """The exact maximizer of the score over sequences of exactly `n` candidates.

    Returns () when `n` is 0 or no sequence of `n` has a positive score.
    """
    if n <= 0 or model.size == 0:
        return ()
    log_t = model.log_transition()
    best = model.log_first()
    back: list[npt.NDArray[np.int64]] = []
    columns = np.arange(model.size)
    for _ in range(1, n):
        totals = best[:, None] + log_t
        arg = np.argmax(totals, axis=0)
        best = totals[arg, columns]
        back.append(arg)
    last = int(np.argmax(best))
    if not np.isfinite(best[last]):
        return ()
    sequence = [last]
    for arg in reversed(back):
        sequence.append(int(arg[sequence[-1]]))
    return tuple(reversed(sequence))


def _logsumexp(values: FloatArray, axis: int) -> FloatArray:
    peak = np.max(values, axis=axis, keepdims=True)
    safe = np.where(np.isfinite(peak), peak, 0.0)
    with np.errstate(divide="ignore"):
        summed = np.log(np.sum(np.exp(values - safe), axis=axis, keepdims=True)) + safe
    squeezed: FloatArray = np.squeeze(summed, axis=axis)
    return squeezed


def _draw(log_weights: FloatArray, rng: np.random.Generator) -> int:
    """An index drawn with probability proportional to exp(log_weights)."""
    peak = float(np.max(log_weights))
    weights = np.exp(log_weights - peak)
    cumulative = np.cumsum(weights)
    return int(np.searchsorted(cumulative, rng.random() * cumulative[-1], side="right"))


def sample_sequence(model: SequenceModel, n: int, rng: np.random.Generator) -> tuple[int, ...]:
    """A sequence of exactly `n` candidates drawn with probability ∝ its score.

    Forward: α_1 = log first, α_k[j] = logsumexp_i(α_{k-1}[i] + log T[i, j]) is the log of the
    summed scores of all sequences of k ending in j. Backward: the last index is drawn ∝
    exp(α_n), each predecessor ∝ exp(α_{k-1}[i] + log T[i, j]). Returns () as `best_sequence`.
    """
    if n <= 0 or model.size == 0:
        return ()
    log_t = model.log_transition()
    alphas = [model.log_first()]
    for _ in range(1, n):
        alphas.append(_logsumexp(alphas[-1][:, None] + log_t, axis=0))
    if not np.isfinite(np.max(alphas[-1])):
        return ()
    sequence = [_draw(alphas[-1], rng)]
    for alpha in reversed(alphas[:-1]):
        sequence.append(_draw(alpha + log_t[:, sequence[-1]], rng))
    return tuple(reversed(sequence))


def select_gestures(
    candidates: Sequence[CandidateFrame],
    profile: GestureProfile,
    *,
    duration_s: float,
    rate_per_min: float,
    tag_weight: float,
    bigram_weight: float,
    mode: Literal["map", "sample"],
    rng: np.random.Generator,
) -> tuple[SelectedFrame, ...]:
    """The selected gestures in time order (§5.2.2); `mode` is 'map' or 'sample'."""
    if not candidates:
        return ()
    model = sequence_model(candidates, profile, tag_weight=tag_weight, bigram_weight=bigram_weight)
    n = min(desired_count(rate_per_min, duration_s), max_non_overlapping(candidates))
    if mode not in ("map", "sample"):
        raise ValueError(f"selection mode must be 'map' or 'sample', got {mode!r}")
    sequence: tuple[int, ...] = ()
    while n > 0 and not sequence:
        sequence = best_sequence(model, n) if mode == "map" else sample_sequence(model, n, rng)
        n -= 1
    selected: list[SelectedFrame] = []
    previous: int | None = None
    for j in sequence:
        if previous is None:
            p_bigram = float(model.p_bigram_first[j])
            factor = float(model.first[j])
            previous_lexeme = SEQUENCE_START
        else:
            p_bigram = float(model.p_bigram[previous, j])
            factor = float(model.transition[previous, j])
            previous_lexeme = candidates[previous].lexeme
        selected.append(SelectedFrame(candidates[j], previous_lexeme, p_bigram, factor))
        previous = j
    return tuple(selected)
