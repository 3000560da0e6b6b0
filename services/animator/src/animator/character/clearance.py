"""How far a posed character's hands stay outside its own torso and head (a capsule check).

The torso is a capsule along the spine from the hips to the neck joint, its radius the smaller
half-depth of the chest and abdomen sections of the gesture space (`Character.space.body_parts`,
scaled with an uploaded avatar's body); the head is a sphere around the middle of the head
segment (head joint to head top) with the head section's half-depth as radius. A hand is
represented by its wrist (`*Hand`) and its knuckles (`*MiddleProximal`). A positive clearance
is a gap; a negative one is a hand inside the body.
"""

from __future__ import annotations

import numpy as np

from animator.character.character import Character
from animator.quaternion import FloatArray

HAND_POINTS: tuple[str, ...] = ("Hand", "MiddleProximal")
"""Joints (without side prefix) that stand for a hand."""


def _segment_distance(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance of points p (..., 3) from segments a-b (..., 3)."""
    ab = b - a
    t = np.clip(np.einsum("...i,...i->...", p - a, ab) / np.einsum("...i,...i->...", ab, ab), 0, 1)
    return np.asarray(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1), dtype=np.float64)


def hand_clearance_m(
    character: Character, positions_w: FloatArray, rotations_w: FloatArray
) -> dict[str, FloatArray]:
    """Clearance of each hand point from the torso capsule and the head sphere.

    positions_w: (T, J, 3), rotations_w: (T, J, 4) from forward kinematics.
    Returns {"torso": (T, P), "head": (T, P)} in metres, P = 2 sides × len(HAND_POINTS).
    """
    sk = character.skeleton
    parts = character.space.body_parts
    torso_radius = min(parts["chest"].half_depth_m, parts["abdomen"].half_depth_m)
    head_radius = parts["head"].half_depth_m
    hips = positions_w[:, sk.joint_index("hips")]
    neck = positions_w[:, sk.joint_index("neck")]
    head_joint = sk.joint_index("head")
    leaves = [j.index for j in sk.joints if j.tip_m is not None]
    tips = sk.tip_positions_w(positions_w, rotations_w)
    head_top = tips[:, leaves.index(head_joint)]
    head_centre = 0.5 * (positions_w[:, head_joint] + head_top)
    idx = [sk.joint_index(side + p) for side in ("left", "right") for p in HAND_POINTS]
    points = positions_w[:, idx]  # (T, P, 3)
    torso = _segment_distance(points, hips[:, None], neck[:, None]) - torso_radius
    head = np.linalg.norm(points - head_centre[:, None], axis=-1) - head_radius
    return {"torso": torso, "head": np.asarray(head, dtype=np.float64)}
