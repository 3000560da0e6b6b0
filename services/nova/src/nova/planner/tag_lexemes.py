"""P(l|s) pooled with the speaker's lexeme mix (beyond the paper; `tag_lexemes: "pooled"`).

Why (the lexeme-mix diagnosis, `gesture_tools.evaluation.lexeme_mix`): the paper's estimate
P̂(l|s) = #{g : lexeme l, affiliate tag s} / #S is a maximum-likelihood ratio of counts. On the
corpus's own text that reproduces the speaker's lexeme mix; on novel text three things move mass:

* a tag seen once in the corpus with a gesture has P̂ = 1.0 (jl-demo: TIME_POINT -> Count), one
  never seen has no row at all, and novel text uses such tags far more often than the corpus;
* §5.2.1's gate P̂(l|s) > 0.1 drops lexemes whose mass is spread over frequent tags (jl: Cup on
  NUMBER 0.095 and PERS_PRONOUN_OTHER 0.100, PointingPerson on ADDRESSEE 0.037);
* selection fills exactly N slots (§5.2.2), so once a frame exists the probability that its tag
  carries a gesture at all is lost: every "and" gets its Beat (P̂ = 0.22) about as readily as a
  tag with P̂ = 1.0 gets its gesture.

The pooled estimate treats the tag's occurrences as draws of an outcome o (a lexeme, or no
gesture) with a Dirichlet prior centred on the speaker's overall mix:

    P̃(l|s) = (c(s, l) + κ · r · π(l)) / (#S + κ)        w̃(s) = Σ_l P̃(l|s) < 1

with c(s, l) = P̂(l|s) · #S the counts behind the profile, r the share of tag occurrences that
carry a gesture, π(l) the lexeme mix of those gestures, and κ (pseudo-occurrences) fitted by
leave-one-out likelihood of the profile's own counts (`fit_prior_strength`), so nothing is tuned
on the text being planned. Creation then keeps lexeme l at s when its share P̃(l|s) / w̃(s) of the
tag's gestures exceeds the creation threshold, and selection multiplies each frame's score by the
odds w̃(s) / (1 − w̃(s)) of a gesture at s: choosing exactly N of independent Bernoulli(w̃)
positions is the conditional-Bernoulli draw, whose weights are those odds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Final

import numpy as np

from gesture_schemas.profile import GestureProfile

PRIOR_STRENGTH_GRID: Final = tuple(float(k) for k in np.geomspace(0.125, 128.0, 41))
"""κ candidates of the leave-one-out fit (pseudo-occurrences; ours)."""


@dataclass(frozen=True)
class PooledTagLexemes:
    """P̃(l|s) for any tag; `rate` is r, `mix` is π, `prior_strength` is κ (module docstring)."""

    rows: Mapping[str, Mapping[str, float]]
    """Tag -> lexeme -> P̃(l|s) for the tags the profile has seen."""
    occurrences: Mapping[str, int]
    rate: float
    mix: Mapping[str, float]
    prior_strength: float

    def row(self, tag: str) -> Mapping[str, float]:
        """P̃(·|tag); a tag the corpus never had gets the prior r · π."""
        found = self.rows.get(tag)
        if found is not None:
            return found
        return MappingProxyType({lexeme: self.rate * p for lexeme, p in self.mix.items()})

    def gesture_probability(self, tag: str) -> float:
        """w̃(s) = Σ_l P̃(l|s), the probability that an occurrence of `tag` carries a gesture."""
        return float(sum(self.row(tag).values()))


def _counts(profile: GestureProfile) -> tuple[list[str], list[str], np.ndarray, np.ndarray]:
    """(tags, lexemes, gesture counts (S, L), occurrences (S,)) behind the profile's P̂(l|s)."""
    tags = sorted(set(profile.tag_occurrences) | set(profile.lexeme_given_tag))
    lexemes = sorted({lexeme for row in profile.lexeme_given_tag.values() for lexeme in row})
    occurrences = np.array([profile.tag_occurrences.get(t, 0) for t in tags], dtype=np.float64)
    counts = np.zeros((len(tags), len(lexemes)), dtype=np.float64)
    column = {lexeme: k for k, lexeme in enumerate(lexemes)}
    for i, tag in enumerate(tags):
        for lexeme, p in profile.lexeme_given_tag.get(tag, {}).items():
            # P̂ = count / #S exactly (builder), so the product is the integer count.
            counts[i, column[lexeme]] = round(p * occurrences[i])
    # A tag span can be the affiliate of several gestures; never count fewer occurrences.
    occurrences = np.maximum(occurrences, counts.sum(axis=1))
    return tags, lexemes, counts, occurrences


def leave_one_out_log_likelihood(
    counts: np.ndarray, occurrences: np.ndarray, prior: np.ndarray, prior_strength: float
) -> float:
    """Σ over occurrences of log P̃_{-i}(outcome_i | s_i), outcomes = lexemes + 'no gesture'.

    counts: (S, L) gesture counts; occurrences: (S,) #S; prior: (L + 1,) r·π then 1 − r.
    """
    none = occurrences - counts.sum(axis=1)
    table = np.concatenate([counts, none[:, None]], axis=1)
    kappa = prior_strength
    with np.errstate(divide="ignore", invalid="ignore"):
        numerator = np.log(table - 1.0 + kappa * prior[None, :])
        denominator = np.log(occurrences - 1.0 + kappa)
    terms = np.where(table > 0, table * (numerator - denominator[:, None]), 0.0)
    return float(np.sum(terms))


def fit_prior_strength(profile: GestureProfile) -> float:
    """κ maximizing the leave-one-out likelihood of the profile's tag/lexeme counts.

    Returns the smallest grid value when the profile has no tag occurrences.
    """
    _tags, _lexemes, counts, occurrences = _counts(profile)
    total = float(occurrences.sum())
    if total <= 0 or counts.sum() <= 0:
        return PRIOR_STRENGTH_GRID[0]
    rate = float(counts.sum()) / total
    mix = counts.sum(axis=0) / counts.sum()
    prior = np.append(rate * mix, 1.0 - rate)
    scores = [
        leave_one_out_log_likelihood(counts, occurrences, prior, k) for k in PRIOR_STRENGTH_GRID
    ]
    return PRIOR_STRENGTH_GRID[int(np.argmax(scores))]


def pooled_tag_lexemes(
    profile: GestureProfile, prior_strength: float | None = None
) -> PooledTagLexemes:
    """P̃(l|s) of `profile` (module docstring); κ fitted when `prior_strength` is None."""
    kappa = fit_prior_strength(profile) if prior_strength is None else prior_strength
    if kappa <= 0:
        raise ValueError(f"prior_strength must be > 0, got {kappa}")
    tags, lexemes, counts, occurrences = _counts(profile)
    gestures = float(counts.sum())
    total = float(occurrences.sum())
    rate = gestures / total if total > 0 else 0.0
    mix = counts.sum(axis=0) / gestures if gestures > 0 else np.zeros(len(lexemes))
    pooled = (counts + kappa * rate * mix[None, :]) / (occurrences[:, None] + kappa)
    rows = {
        tag: MappingProxyType(
            {lexeme: float(pooled[i, k]) for k, lexeme in enumerate(lexemes) if pooled[i, k] > 0}
        )
        for i, tag in enumerate(tags)
    }
    return PooledTagLexemes(
        rows=MappingProxyType(rows),
        occurrences=MappingProxyType({t: int(n) for t, n in zip(tags, occurrences, strict=True)}),
        rate=rate,
        mix=MappingProxyType({lexeme: float(mix[k]) for k, lexeme in enumerate(lexemes)}),
        prior_strength=kappa,
    )
