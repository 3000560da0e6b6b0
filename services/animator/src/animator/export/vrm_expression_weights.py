"""Face weights (ARKit-named morph targets) as VRM expression weights, for .vrma files.

A VRM avatar shows a preset expression (`aa`, `ih`, `ou`, `ee`, `oh`, `blink`, ...) through its
own binds, and a runtime adds up what every expression binds (three-vrm: influence += bind
weight x expression weight). So the weights written are a decomposition of the face, not one
projection per preset (projections of one face onto overlapping presets add up to more than
the face: a full blink would also be a full `blinkLeft` and `blinkRight`, and an eyebrow raise
half a `sad`). Per frame and per group of the procedural presets the speech drives,

* the visemes `aa ih ou ee oh`: non-negative least squares of the mouth targets' weights onto
  the visemes' bind vectors (the face's table, `data/face/vrm_expressions.json`), so that the
  visemes re-composed on our own .vrm come closest to the face's mouth;
* the blinks `blink blinkLeft blinkRight`: the same on the lids (exact: both lids at 1 is one
  `blink`, a wink is a `blinkLeft` alone);

each weight clipped to [0, 1]. Emotions (`happy`, `sad`, ...) and `look*` are not written: the
speech does not drive them (the gaze is the .vrma's lookAt). The brows, which VRM has no preset
for, go out as custom expressions under their ARKit names, at the face's weight.

The least squares are solved exactly, vectorized over frames (`nonnegative_least_squares`;
the tests check its optimality conditions).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import NDArray

from animator.face.vrm_expressions import BLINK_PRESETS, MOUTH_PRESETS, vrm_expression_table
from animator.quaternion import FloatArray

PRESET_GROUPS: tuple[tuple[str, ...], ...] = (MOUTH_PRESETS, BLINK_PRESETS)
"""The procedural presets a .vrma animates, each group decomposed on its own targets."""

VRMA_PRESETS: frozenset[str] = frozenset(p for group in PRESET_GROUPS for p in group)
"""Presets a .vrma animates."""


@dataclass(frozen=True)
class _Supports:
    """Every non-empty support of P presets, smaller ones first, side by side in C columns."""

    solve: FloatArray
    """(C, P) c -> every support's least-squares solution: the pseudo-inverse of each
    support's Gram matrix in its own rows (C = the supports' sizes summed)."""
    preset_of_column: NDArray[np.intp]
    """(C,) the preset each column solves for."""
    starts: NDArray[np.intp]
    """(N,) each support's first column."""
    column_of: NDArray[np.intp]
    """(N, P) the column of preset p in support n, or C where the support lacks p."""


@cache
def _supports(basis_bytes: bytes, count: int) -> _Supports:
    basis = np.frombuffer(basis_bytes, dtype=np.float64).reshape(count, -1)
    blocks: list[FloatArray] = []
    presets: list[int] = []
    starts: list[int] = []
    for size in range(1, count + 1):
        for support in itertools.combinations(range(count), size):
            rows = list(support)
            block = np.zeros((size, count))
            block[:, rows] = np.linalg.pinv(basis[rows] @ basis[rows].T)
            starts.append(len(presets))
            blocks.append(block)
            presets += rows
    column_of = np.full((len(starts), count), len(presets))
    for n, start in enumerate(starts):
        size = len(blocks[n])
        column_of[n, presets[start : start + size]] = np.arange(start, start + size)
    return _Supports(np.vstack(blocks), np.array(presets), np.array(starts), column_of)


def nonnegative_least_squares(basis: FloatArray, targets: FloatArray) -> FloatArray:
    """(T, P) x >= 0 minimizing |x @ basis - targets| per row, exactly.

    basis: (P, K) one bind vector per preset (P small: the 2^P - 1 supports are tried);
    targets: (T, K). The optimum is the unconstrained least squares on its own support (the
    KKT conditions), so each frame takes the cheapest non-negative one of those, smaller
    supports first on a tie (a full blink is one `blink`, not `blinkLeft` + `blinkRight`).
    Vectorized over frames and supports, in the presets' terms: c = w Bᵀ, and on a support
    S, x_S = c_S (B_S B_Sᵀ)⁺ with cost |w|² - x_S · c_S. Frames run along the last axis
    (contiguous), and the products are einsums: small, and BLAS threads only contend.
    """
    b = np.ascontiguousarray(basis, dtype=np.float64)
    w = np.asarray(targets, dtype=np.float64)
    s = _supports(b.tobytes(), b.shape[0])
    c = np.einsum("tk,pk->pt", w, b)  # (P, T)
    x = np.einsum("cp,pt->ct", s.solve, c)  # (C, T): every support's solution
    explained = np.add.reduceat(x * c[s.preset_of_column], s.starts, axis=0)  # (N, T)
    feasible = np.minimum.reduceat(x, s.starts, axis=0) >= -TIE_TOLERANCE
    order = np.arange(len(s.starts))[:, None] * TIE_TOLERANCE
    cost = np.where(feasible, np.einsum("tk,tk->t", w, w) - explained + order, np.inf)
    choice = np.argmin(cost, axis=0)  # (T,)
    frames = np.arange(w.shape[0])
    columns = np.where(feasible[choice, frames][:, None], s.column_of[choice], len(x))  # (T, P)
    padded = np.vstack((x, np.zeros((1, w.shape[0]))))
    return np.asarray(np.maximum(padded[columns, frames[:, None]], 0.0), dtype=np.float64)


TIE_TOLERANCE = 1e-12
"""Costs closer than this are a tie (the smaller support wins); solutions this far below 0
still count as non-negative."""


def expression_weights(
    target_names: Sequence[str],
    weights: FloatArray,
    presets: Mapping[str, Mapping[str, float]],
    custom_targets: Sequence[str] | None = None,
) -> dict[str, FloatArray]:
    """VRM expression name -> (T,) weight in [0, 1].

    target_names: the K morph targets; weights: (T, K) their weights; presets: preset ->
    {target: bind weight}. Of each group of `PRESET_GROUPS`, the presets whose targets the
    face has are decomposed together; the others are skipped, as are presets outside them.
    custom_targets: the targets written as custom expressions (default: the table's `custom`,
    the brows).
    """
    if custom_targets is None:
        custom_targets = vrm_expression_table().custom
    names = list(target_names)
    w = np.asarray(weights, dtype=np.float64)
    if w.ndim != 2 or w.shape[1] != len(names):
        raise ValueError(f"weights must be (T, {len(names)}), got {w.shape}")
    out: dict[str, FloatArray] = {}
    for group in PRESET_GROUPS:
        members = [p for p in group if presets.get(p) and all(t in names for t in presets[p])]
        if not members:
            continue
        columns = sorted({names.index(t) for p in members for t in presets[p]})
        basis = np.zeros((len(members), len(columns)))
        for i, p in enumerate(members):
            for target, value in presets[p].items():
                basis[i, columns.index(names.index(target))] = value
        x = nonnegative_least_squares(basis, w[:, columns])
        for i, p in enumerate(members):
            out[p] = np.clip(x[:, i], 0.0, 1.0)
    for target in custom_targets:
        if target in names:
            out[target] = np.clip(w[:, names.index(target)], 0.0, 1.0)
    return dict(sorted(out.items()))
