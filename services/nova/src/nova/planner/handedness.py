"""Handedness (§5.2.2): the most likely sequence of LH / RH / 2H for the selected gestures.

With `selection: "sample"` (beyond the paper) the sequence is drawn in proportion to the same
product instead of maximizing it.

With the paper's weights the factor of gesture i is

    P̄(h_i | h_{i-1}) = 0.5 · P̂(h_i | g_i) + 0.2 · P̂(h_i) + 0.3 · P̂(h_i | h_{i-1})

(h_{-1} = '^', the profile's start row; without one P̂(h) stands in), and the sequence
maximizing the product is found exactly by Viterbi over the three states. Missing table
entries are 0. Ties go to the state listed first in `HANDS`.

With `combination="bayes"` (beyond the paper) the factor combines the two conditionals as
evidence about h_i instead of mixing them,

    P̄(h_i | h_{i-1}, g_i) ∝ P̂(h_i | h_{i-1}) · P̂(h_i | g_i) / P̂(h_i)

(the lexeme and the previous hand independent given h_i; each table floored at
`BAYES_FLOOR` so that no hand is ruled out by a missing count). The paper's mixture gives the
bigram a weight of 0.3, so a speaker's habit of keeping the same hand(s) from one gesture to
the next is diluted (the "hand kept" row of `make eval`'s held-out separation table).

With `combination="keep"` (beyond the paper) the paper's mixture stays the factor, and the
speaker's habit of keeping the hand(s) is restored on top of it: from h_{i-1} = a, gesture i
keeps a with probability ρ · e_i(a), else it draws from the mixture row,

    P(h_i = b | h_{i-1} = a, g_i) = ρ e_i(a) [b = a] + (1 − ρ e_i(a)) · P̄(b | a)
    e_i(a) = min(1, P̂(a | g_i) / P̂(a))

(e: how far the lexeme allows the hand, so an always-2H lexeme is not made one-handed by a
one-handed predecessor). A step that copies its predecessor leaves any distribution of hands
as it is, so the chain's mix of hands stays the mixture's (the side effect of "bayes" was a
mix pulled away from P̂(h)). ρ ∈ [0, 1] is set from the profile alone, so that the expected
share of kept transitions over the speaker's lexeme mix is the profile's own,
Σ_a P̂(a) P̂(a | a) (Fig. 9's self-loops): the expected kept share is linear in ρ. Why: sampled
under the paper's mixture, jl's scripts kept the hand(s) from one gesture of a unit to the next
in 0.43 of the cases against 0.87 in his held-out re-creations (mr 0.39 against 0.62), and the
animator holds a hand that a unit has raised until the unit's retraction, so each switch
inside a unit shows both hands up (`make eval`'s README section, style change 6).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final, Literal

import numpy as np
import numpy.typing as npt

from gesture_schemas.enums import Handedness
from gesture_schemas.profile import SEQUENCE_START, GestureProfile
from nova.planner.frames import HandednessChoice

HANDS: tuple[Handedness, ...] = (Handedness.LH, Handedness.RH, Handedness.BOTH)
"""State order of the handedness model."""

FloatArray = npt.NDArray[np.float64]
Combination = Literal["paper", "bayes", "keep"]
BAYES_FLOOR: Final = 1e-3
"""Smallest probability a table entry gets under `combination="bayes"` (ours)."""


@dataclass(frozen=True, eq=False)
class HandednessModel:
    """Terms of the handedness factor for n gestures over the 3 states of `HANDS`.

    Attributes:
        p_given_lexeme: (n, 3) P̂(h|g_i).
        p_prior: (3,) P̂(h).
        p_start: (3,) P̂(h|^).
        p_bigram: (3, 3) P̂(h_i = column | h_{i-1} = row).
        weights: (lexeme, prior, bigram) weights (the paper's mixture only).
        combination: "paper" (the weighted mixture), "bayes" or "keep" (module docstring).
        keep_rate: ρ of "keep" (module docstring; 0 otherwise).
    """

    p_given_lexeme: FloatArray
    p_prior: FloatArray
    p_start: FloatArray
    p_bigram: FloatArray
    weights: tuple[float, float, float]
    combination: Combination = "paper"
    keep_rate: float = 0.0

    def factors(self) -> tuple[FloatArray, FloatArray]:
        """(first (3,), rest (n, 3, 3)): factor of h_0, and of h_i = column after h_{i-1} = row."""
        if self.combination == "bayes":
            lexeme = np.maximum(self.p_given_lexeme, BAYES_FLOOR)
            evidence = lexeme / np.maximum(self.p_prior, BAYES_FLOOR)[None, :]  # (n, 3)
            first = np.maximum(self.p_start, BAYES_FLOOR) * evidence[0]
            rest = np.maximum(self.p_bigram, BAYES_FLOOR)[None, :, :] * evidence[:, None, :]
            # normalized per condition: a proper P(h_i | h_{i-1}, g_i)
            return first / first.sum(), rest / rest.sum(axis=2, keepdims=True)
        first, rest = _mixture(
            self.p_given_lexeme, self.p_prior, self.p_start, self.p_bigram, self.weights
        )
        if self.combination == "keep":
            rest = _with_keeping(
                rest, _keep_evidence(self.p_given_lexeme, self.p_prior), self.keep_rate
            )
        return first, rest

    def score(self, states: Sequence[int]) -> float:
        """The product of factors of a state sequence (indices into `HANDS`)."""
        first, rest = self.factors()
        total = float(first[states[0]])
        for i in range(1, len(states)):
            total *= float(rest[i, states[i - 1], states[i]])
        return total


def _mixture(
    p_given_lexeme: FloatArray,
    p_prior: FloatArray,
    p_start: FloatArray,
    p_bigram: FloatArray,
    weights: tuple[float, float, float],
) -> tuple[FloatArray, FloatArray]:
    """§5.2.2's weighted mixture: (first (3,), rest (n, 3, 3)) for p_given_lexeme (n, 3)."""
    w_lex, w_prior, w_bigram = weights
    unary = w_lex * p_given_lexeme + w_prior * p_prior[None, :]
    return unary[0] + w_bigram * p_start, unary[:, None, :] + w_bigram * p_bigram[None, :, :]


def _keep_evidence(p_given_lexeme: FloatArray, p_prior: FloatArray) -> FloatArray:
    """e_i(a) = min(1, P̂(a|g_i) / P̂(a)), (n, 3): how far gesture i's lexeme allows hand a."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(p_prior[None, :] > 0, p_given_lexeme / p_prior[None, :], 0.0)
    return np.minimum(ratio, 1.0)


def _with_keeping(rest: FloatArray, evidence: FloatArray, keep_rate: float) -> FloatArray:
    """The "keep" rows (module docstring) from the mixture's rows rest (n, 3, 3), normalized
    first, and e (n, 3)."""
    totals = rest.sum(axis=2, keepdims=True)
    rows = np.divide(rest, totals, out=np.zeros_like(rest), where=totals > 0)
    keep = keep_rate * evidence  # (n, 3): per previous hand a
    kept: FloatArray = keep[:, :, None] * np.eye(len(HANDS))[None, :, :]
    out: FloatArray = kept + (1.0 - keep)[:, :, None] * rows
    return out


def keep_rate_of(profile: GestureProfile, weights: tuple[float, float, float]) -> float:
    """ρ of `combination="keep"`: the expected kept share over the profile's lexeme mix, under
    the rows of `_with_keeping` and with the previous hand drawn from P̂(h), equals the
    profile's Σ_a P̂(a) P̂(a|a); clipped to [0, 1] (0 when the mixture keeps enough already)."""
    prior = _row(profile.handedness)
    bigram = np.array([_row(profile.handedness_bigram.get(h.value)) for h in HANDS])
    target = float(prior @ np.diag(bigram))
    mix = {lexeme: f for lexeme, f in profile.lexeme_frequency.items() if f > 0}
    if not mix or prior.sum() <= 0:
        return 0.0
    lexeme_rows = np.array([_row(profile.handedness_given_lexeme.get(lx)) for lx in mix])
    shares = np.array(list(mix.values()))
    shares = shares / shares.sum()
    _first, rest = _mixture(lexeme_rows, prior, prior, bigram, weights)
    at_zero = _with_keeping(rest, _keep_evidence(lexeme_rows, prior), 0.0)
    at_one = _with_keeping(rest, _keep_evidence(lexeme_rows, prior), 1.0)
    # kept share as a function of ρ: base + ρ · slope (each row is linear in ρ)
    base = float(shares @ (np.diagonal(at_zero, axis1=1, axis2=2) @ prior))
    slope = float(shares @ (np.diagonal(at_one, axis1=1, axis2=2) @ prior)) - base
    if slope <= 1e-12:
        return 0.0
    return float(np.clip((target - base) / slope, 0.0, 1.0))


def _row(table: dict[str, float] | None) -> FloatArray:
    table = table or {}
    return np.array([table.get(h.value, 0.0) for h in HANDS], dtype=np.float64)


def handedness_model(
    lexemes: Sequence[str],
    profile: GestureProfile,
    weights: tuple[float, float, float],
    combination: Combination = "paper",
) -> HandednessModel:
    """The §5.2.2 handedness terms for gestures of `lexemes` under `profile`."""
    prior = _row(profile.handedness)
    start_table = profile.handedness_bigram.get(SEQUENCE_START)
    return HandednessModel(
        p_given_lexeme=np.array(
            [_row(profile.handedness_given_lexeme.get(lexeme)) for lexeme in lexemes],
            dtype=np.float64,
        ).reshape(len(lexemes), len(HANDS)),
        p_prior=prior,
        p_start=prior if start_table is None else _row(start_table),
        p_bigram=np.array(
            [_row(profile.handedness_bigram.get(h.value)) for h in HANDS], dtype=np.float64
        ),
        weights=weights,
        combination=combination,
        keep_rate=keep_rate_of(profile, weights) if combination == "keep" else 0.0,
    )


def viterbi(model: HandednessModel) -> tuple[int, ...]:
    """The state sequence maximizing `model.score`, exactly (log space)."""
    n = model.p_given_lexeme.shape[0]
    if n == 0:
        return ()
    first, rest = model.factors()
    with np.errstate(divide="ignore"):
        best = np.log(first)
        log_rest = np.log(rest)
    back: list[npt.NDArray[np.int64]] = []
    columns = np.arange(len(HANDS))
    for i in range(1, n):
        totals = best[:, None] + log_rest[i]
        arg = np.argmax(totals, axis=0)
        best = totals[arg, columns]
        back.append(arg)
    states = [int(np.argmax(best))]
    for arg in reversed(back):
        states.append(int(arg[states[-1]]))
    return tuple(reversed(states))


def sample_states(model: HandednessModel, rng: np.random.Generator) -> tuple[int, ...]:
    """A state sequence drawn with probability proportional to `model.score` (beyond the paper).

    Forward filtering, backward sampling: exact for the chain, linear in its length.
    """
    n = model.p_given_lexeme.shape[0]
    if n == 0:
        return ()
    first, rest = model.factors()
    alphas = [first / first.sum()]
    for i in range(1, n):
        alpha = alphas[-1] @ rest[i]
        alphas.append(alpha / alpha.sum())
    states = [int(rng.choice(len(HANDS), p=alphas[-1]))]
    for i in range(n - 1, 0, -1):
        weights = alphas[i - 1] * rest[i, :, states[-1]]
        states.append(int(rng.choice(len(HANDS), p=weights / weights.sum())))
    return tuple(reversed(states))


def assign_handedness(
    lexemes: Sequence[str],
    profile: GestureProfile,
    weights: tuple[float, float, float],
    rng: np.random.Generator | None = None,
    combination: Combination = "paper",
) -> tuple[HandednessChoice, ...]:
    """The handedness of each gesture with the terms that scored it.

    Without `rng` the paper's most likely sequence (Viterbi); with it, a sequence drawn in
    proportion to its score, so a speaker's less frequent modes (Fig. 9) appear too.
    """
    if not lexemes:
        return ()
    model = handedness_model(lexemes, profile, weights, combination)
    states = viterbi(model) if rng is None else sample_states(model, rng)
    first, rest = model.factors()
    choices: list[HandednessChoice] = []
    for i, state in enumerate(states):
        if i == 0:
            previous_p = float(model.p_start[state])
            score = float(first[state])
        else:
            previous_p = float(model.p_bigram[states[i - 1], state])
            score = float(rest[i, states[i - 1], state])
        choices.append(
            HandednessChoice(
                handedness=HANDS[state],
                p_given_lexeme=float(model.p_given_lexeme[i, state]),
                p_prior=float(model.p_prior[state]),
                p_given_previous=previous_p,
                score=score,
            )
        )
    return tuple(choices)
