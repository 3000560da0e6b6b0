"""A `SampledMotion` as a small, versioned JSON document of joint tracks.

The document (`format: "gesture-clip"`, `version: "1.0"`) states its own conventions so a reader
needs nothing else: internal frame (Z up, the character faces +X, its left is +Y), metres,
seconds, unit quaternions (w, x, y, z), frame k at time k / fps. Per frame it carries every
joint's local rotation (relative to its parent; the root's is its world orientation), the
root's world position, and every joint's world position from forward kinematics; plus the
skeleton (names, parents, rest offsets) and the clip's markers (stroke ends with their lexeme).
Version 1.1 adds `face` (null for a clip without one): the head's morph-target names (ARKit
blendshapes) and their per-frame weights in [0, 1], plus the coarticulated articulator tracks
the mouth weights come from. Numbers are rounded to `DECIMALS` places.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from animator.face.face_tracks import FaceTracks
from animator.motion.sampled import SampledMotion

FORMAT = "gesture-clip"
VERSION = "1.1"
DECIMALS = 6
"""Decimal places written (1 µm, 1e-6 in quaternion components)."""

CONVENTIONS = {
    "frame": "Z up; the character faces +X; its left is +Y (right-handed)",
    "length_unit": "m",
    "time_unit": "s",
    "quaternion_order": "wxyz",
    "rotations": "local: relative to the parent joint; the root's entry is its world orientation",
    "frame_time": "frame k is at time k / fps",
    "rest_pose": "VRM 1.0 T-pose; identity local rotations",
}


def _rounded(values: np.ndarray[Any, Any]) -> Any:
    return (np.round(values, DECIMALS) + 0.0).tolist()


def clip_document(motion: SampledMotion) -> dict[str, Any]:
    """The JSON-ready document of a motion (plain lists and numbers)."""
    skeleton = motion.skeleton
    return {
        "format": FORMAT,
        "version": VERSION,
        "conventions": CONVENTIONS,
        "fps": motion.fps,
        "frame_count": motion.frame_count,
        "duration_s": motion.duration_s,
        "skeleton": {
            "joint_names": list(skeleton.joint_names),
            "parents": [j.parent for j in skeleton.joints],
            "rest_offsets_m": _rounded(skeleton.offsets_m),
        },
        "markers": [{"time_s": m.time_s, "label": m.label, "kind": m.kind} for m in motion.markers],
        "local_rotations_wxyz": _rounded(motion.local_rotations),
        "root_position_m": _rounded(motion.root_position_w),
        "world_positions_m": _rounded(motion.world_positions()),
        "face": None if motion.face is None else _face_document(motion.face),
    }


def _face_document(face: FaceTracks) -> dict[str, Any]:
    return {
        "target_names": list(face.target_names),
        "naming": "ARKit blendshapes (their VRM 1.0 preset mapping: GET /v1/face)",
        "weights": _rounded(face.weights),
        "articulator_names": list(face.parameter_names),
        "articulators": _rounded(face.articulators),
    }


def encode_json_clip(motion: SampledMotion) -> bytes:
    """The motion as compact UTF-8 JSON bytes."""
    return json.dumps(clip_document(motion), separators=(",", ":")).encode("utf-8")
