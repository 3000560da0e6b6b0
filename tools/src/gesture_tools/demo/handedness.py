"""The hands of the gestures: the Fig. 9 chain, conditioned on each gesture's lexeme.

Fig. 9 shows each speaker's unigram P(h) and transitions P(h_i | h_{i-1}) over 2H, RH and LH
(the profile counts them over the whole corpus, across units). The lexemes are fixed first
(:mod:`gesture_tools.demo.lexemes`), and a lexeme constrains its hands (a HandClap is 2H, a
PointingPerson one-handed: ``handedness`` in ``lexeme_forms.json``, written ``A_l(h)``). The
hands are therefore drawn from the hidden-Markov posterior

    P(h_0..h_{N-1}) ∝ π'(h_0) A_{l_0}(h_0) · Π_i T'(h_{i-1}, h_i) A_{l_i}(h_i)

by forward filtering, backward sampling. Conditioning on the lexemes distorts the chain, so
``π'`` and ``T'`` are not the authored ``π`` and ``T`` but fitted to them: starting from ``T``,
``T' ← normalize_rows(T' · T / E[T̂])`` for :data:`FIT_STEPS` steps, where ``E[T̂]`` is the
posterior expectation of the empirical transition matrix (forward-backward). Of
:data:`CANDIDATE_DRAWS` posterior draws the one whose transition counts fit ``T`` best is kept
(smallest Pearson statistic ``Σ_r Σ_h (c_rh − n_r T_rh)² / (n_r T_rh)``, which weighs a miss on
a rare transition such as RH→LH by its rarity), so that ~200 gestures show the authored figure
rather than its sampling noise.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from gesture_schemas.enums import Handedness
from gesture_tools.demo.spec import HANDEDNESS_ORDER, HandednessModel

FIT_STEPS = 30
CANDIDATE_DRAWS = 80
MATRIX_FLOOR = 1e-4
"""Fitted transitions never reach 0, so every hand sequence the lexemes allow stays possible."""


def transition_matrix(model: HandednessModel) -> np.ndarray:
    """The authored P(h_i | h_{i-1}), shape ``(3, 3)``, rows and columns in 2H, RH, LH order."""
    return np.array([[model.transitions[a][b] for b in HANDEDNESS_ORDER] for a in HANDEDNESS_ORDER])


def stationary_distribution(matrix: np.ndarray) -> np.ndarray:
    """The unigram P(h) that a chain with ``matrix`` settles to, shape ``(3,)``."""
    values, vectors = np.linalg.eig(matrix.T)
    vector: np.ndarray = np.real(vectors[:, int(np.argmin(np.abs(values - 1.0)))])
    result: np.ndarray = vector / vector.sum()
    return result


def empirical_transitions(hands: Sequence[Handedness]) -> np.ndarray:
    """Row-normalized transition counts of ``hands``, shape ``(3, 3)`` (a row without visits
    is all zeros)."""
    index = [HANDEDNESS_ORDER.index(h) for h in hands]
    counts = np.zeros((3, 3))
    np.add.at(counts, (index[:-1], index[1:]), 1.0)
    totals = counts.sum(axis=1, keepdims=True)
    result: np.ndarray = np.divide(counts, totals, out=np.zeros_like(counts), where=totals > 0)
    return result


def _emissions(
    lexemes: Sequence[str], tendency: Mapping[str, Mapping[Handedness, float]]
) -> np.ndarray:
    rows = np.array([[tendency[lex].get(h, 0.0) for h in HANDEDNESS_ORDER] for lex in lexemes])
    result: np.ndarray = rows / rows.sum(axis=1, keepdims=True)
    return result


def _forward(initial: np.ndarray, matrix: np.ndarray, emit: np.ndarray) -> np.ndarray:
    alpha = np.empty_like(emit)
    alpha[0] = initial * emit[0]
    alpha[0] /= alpha[0].sum()
    for i in range(1, len(emit)):
        alpha[i] = (alpha[i - 1] @ matrix) * emit[i]
        alpha[i] /= alpha[i].sum()
    return alpha


def _expected_transitions(initial: np.ndarray, matrix: np.ndarray, emit: np.ndarray) -> np.ndarray:
    alpha = _forward(initial, matrix, emit)
    beta = np.ones_like(emit)
    for i in range(len(emit) - 2, -1, -1):
        beta[i] = matrix @ (emit[i + 1] * beta[i + 1])
        beta[i] /= beta[i].sum()
    xi = alpha[:-1, :, None] * matrix[None] * (emit[1:] * beta[1:])[:, None, :]
    xi /= xi.sum(axis=(1, 2), keepdims=True)
    counts = xi.sum(axis=0)
    result: np.ndarray = counts / counts.sum(axis=1, keepdims=True)
    return result


def _sample(
    initial: np.ndarray, matrix: np.ndarray, emit: np.ndarray, rng: np.random.Generator
) -> list[int]:
    alpha = _forward(initial, matrix, emit)
    states = [int(rng.choice(3, p=alpha[-1]))]
    for i in range(len(emit) - 2, -1, -1):
        p = alpha[i] * matrix[:, states[-1]]
        states.append(int(rng.choice(3, p=p / p.sum())))
    return states[::-1]


def _pearson(states: Sequence[int], target: np.ndarray) -> float:
    """Pearson's statistic of the transition counts of ``states`` against ``target``."""
    counts = np.zeros((3, 3))
    np.add.at(counts, (list(states[:-1]), list(states[1:])), 1.0)
    expected = counts.sum(axis=1, keepdims=True) * target
    mask = expected > 0
    return float((((counts - expected) ** 2)[mask] / expected[mask]).sum())


def sample_handedness(
    lexemes: Sequence[str],
    model: HandednessModel,
    tendency: Mapping[str, Mapping[Handedness, float]],
    rng: np.random.Generator,
) -> tuple[Handedness, ...]:
    """The hand of each gesture, shape ``(N,)`` (module docstring)."""
    target = transition_matrix(model)
    target_initial = np.array([model.initial[h] for h in HANDEDNESS_ORDER])
    emit = _emissions(lexemes, tendency)
    if len(lexemes) == 1:
        p = target_initial * emit[0]
        return (HANDEDNESS_ORDER[int(rng.choice(3, p=p / p.sum()))],)
    fitted = target.copy()
    for _ in range(FIT_STEPS):
        expected = _expected_transitions(target_initial, fitted, emit)
        fitted = np.maximum(fitted * target / np.maximum(expected, MATRIX_FLOOR), MATRIX_FLOOR)
        fitted /= fitted.sum(axis=1, keepdims=True)
    best: list[int] = []
    best_distance = np.inf
    for _ in range(CANDIDATE_DRAWS):
        states = _sample(target_initial, fitted, emit, rng)
        distance = _pearson(states, target)
        if distance < best_distance:
            best, best_distance = states, distance
    return tuple(HANDEDNESS_ORDER[s] for s in best)
