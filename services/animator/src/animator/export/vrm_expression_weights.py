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

The least squares are cyclic coordinate descent, vectorized over frames, with a fixed number
of sweeps (deterministic; converged for groups of 3-5 presets, checked against scipy's NNLS
in the tests).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from animator.face.vrm_expressions import BLINK_PRESETS, MOUTH_PRESETS, vrm_expression_table
from animator.quaternion import FloatArray

PRESET_GROUPS: tuple[tuple[str, ...], ...] = (MOUTH_PRESETS, BLINK_PRESETS)
"""The procedural presets a .vrma animates, each group decomposed on its own targets."""

VRMA_PRESETS: frozenset[str] = frozenset(p for group in PRESET_GROUPS for p in group)
"""Presets a .vrma animates."""

SWEEPS = 60
"""Coordinate-descent sweeps per group."""


def nonnegative_least_squares(basis: FloatArray, targets: FloatArray) -> FloatArray:
    """(T, P) x >= 0 minimizing |x @ basis - targets| per row.

    basis: (P, K) one bind vector per preset (each non-zero); targets: (T, K).
    """
    b = np.asarray(basis, dtype=np.float64)
    w = np.asarray(targets, dtype=np.float64)
    norms = np.einsum("pk,pk->p", b, b)
    x = np.zeros((w.shape[0], b.shape[0]))
    residual = w.copy()
    for _ in range(SWEEPS):
        for p in range(b.shape[0]):
            updated = np.maximum(x[:, p] + residual @ b[p] / norms[p], 0.0)
            residual -= (updated - x[:, p])[:, None] * b[p]
            x[:, p] = updated
    return x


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
