"""The one axis conversion every exporter uses: internal frame -> Y-up, +Z-facing frame.

Internal (DESIGN.md §5): Z up, the character faces +X, its left is +Y (MuJoCo's habit).
glTF 2.0 and our BVH files: Y up, the character faces +Z, its left is +X (glTF's "front of an
asset faces +Z"; VRM 1.0 puts the model's left side at +X).

Each internal axis goes where the same body direction points in the exported frame:

    forward  internal +X  ->  exported +Z
    left     internal +Y  ->  exported +X
    up       internal +Z  ->  exported +Y

so exported (x, y, z) = internal (y, z, x), the matrix `Y_UP_FROM_INTERNAL` below. It is a cyclic
permutation of the axes, det = +1: a proper rotation (120° about (1, 1, 1)/√3), so handedness is
kept and a rotation q in the internal frame is the rotation M q Mᵀ in the exported frame, i.e. the
quaternion with the same scalar part and its vector part permuted like any vector.
"""

from __future__ import annotations

import numpy as np

from animator.quaternion import FloatArray

Y_UP_FROM_INTERNAL = np.array(
    [
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
    ]
)
"""(3, 3) rotation taking internal (Z-up, +X-facing) vectors to Y-up, +Z-facing vectors."""

_VECTOR_PERMUTATION = (1, 2, 0)
"""Exported component i is internal component _VECTOR_PERMUTATION[i] (rows of the matrix)."""


def vectors_to_y_up(v_internal: FloatArray) -> FloatArray:
    """Vectors or points from the internal frame to the Y-up, +Z-facing frame.

    v_internal: (..., 3) -> (..., 3); equal to `v @ Y_UP_FROM_INTERNAL.T`.
    """
    v = np.asarray(v_internal, dtype=np.float64)
    return np.ascontiguousarray(v[..., _VECTOR_PERMUTATION])


def vectors_from_y_up(v_y_up: FloatArray) -> FloatArray:
    """Inverse of `vectors_to_y_up`. v_y_up: (..., 3) -> (..., 3)."""
    v = np.asarray(v_y_up, dtype=np.float64)
    return np.ascontiguousarray(v[..., (2, 0, 1)])


def quaternions_to_y_up(q_internal_wxyz: FloatArray) -> FloatArray:
    """Rotations from the internal frame to the Y-up frame, both as (w, x, y, z).

    q: (..., 4) -> (..., 4), the quaternion of M R(q) Mᵀ.
    """
    q = np.asarray(q_internal_wxyz, dtype=np.float64)
    return np.ascontiguousarray(q[..., (0, 2, 3, 1)])


def quaternions_to_gltf_xyzw(q_internal_wxyz: FloatArray) -> FloatArray:
    """Internal (w, x, y, z) rotations as glTF (x, y, z, w) rotations in glTF's frame.

    q: (..., 4) -> (..., 4). The only place where the (x, y, z, w) order appears.
    """
    q = np.asarray(q_internal_wxyz, dtype=np.float64)
    return np.ascontiguousarray(q[..., (2, 3, 1, 0)])
