"""Face weights (ARKit-named morph targets) as VRM expression weights, for .vrma files.

A VRM avatar shows a preset expression (`aa`, `ih`, `ou`, `ee`, `oh`, `blink`, ...) through its
own binds; a table says which of our ARKit targets make up each preset (preset -> {target:
weight}, the face's `data/face/vrm_expressions.json`). Per frame, a preset's weight is the
projection of the face's target weights onto the preset's bind vector, clipped to [0, 1]: 1
when the face shows exactly the preset, 0 when it shares nothing with it. The brows, which VRM
has no preset for, go out as custom expressions under their ARKit names.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from animator.quaternion import FloatArray

CUSTOM_TARGETS: tuple[str, ...] = (
    "browInnerUp",
    "browDownLeft",
    "browDownRight",
    "browOuterUpLeft",
    "browOuterUpRight",
)
"""ARKit targets written as custom expressions of the same name (VRM has no brow presets)."""

VRMA_PRESETS: frozenset[str] = frozenset(
    {"aa", "ih", "ou", "ee", "oh", "blink", "blinkLeft", "blinkRight",
     "happy", "angry", "sad", "relaxed", "surprised", "neutral"}
)  # fmt: skip
"""Presets a .vrma may animate (the look* presets belong to lookAt)."""


def expression_weights(
    target_names: Sequence[str],
    weights: FloatArray,
    presets: Mapping[str, Mapping[str, float]],
    custom_targets: Sequence[str] = CUSTOM_TARGETS,
) -> dict[str, FloatArray]:
    """VRM expression name -> (T,) weight in [0, 1].

    target_names: the K morph targets; weights: (T, K) their weights; presets: preset ->
    {target: bind weight}. Presets naming targets the face lacks are skipped, as are the
    look* presets.
    """
    names = list(target_names)
    w = np.asarray(weights, dtype=np.float64)
    if w.ndim != 2 or w.shape[1] != len(names):
        raise ValueError(f"weights must be (T, {len(names)}), got {w.shape}")
    out: dict[str, FloatArray] = {}
    for preset, binds in sorted(presets.items()):
        if preset not in VRMA_PRESETS or not binds or any(t not in names for t in binds):
            continue
        b = np.zeros(len(names))
        for target, value in binds.items():
            b[names.index(target)] = value
        out[preset] = np.clip(w @ b / float(b @ b), 0.0, 1.0)
    for target in custom_targets:
        if target in names:
            out[target] = np.clip(w[:, names.index(target)], 0.0, 1.0)
    return out
