"""A `SampledMotion` as a BioVision Hierarchy (.bvh) file.

HIERARCHY: the skeleton's joints with their VRM 1.0 names; `ROOT hips` has the six channels
`Xposition Yposition Zposition Zrotation Xrotation Yrotation`, every other joint the three
rotations `Zrotation Xrotation Yrotation`; leaves end in an `End Site` at the segment's tip
(`Joint.tip_m`). MOTION: `Frames`, `Frame Time` (1 / fps seconds) and one line per frame.

Channel meaning, as BVH readers apply it: a joint's transform relative to its parent is
translation(OFFSET) · Rz(Zrotation) · Rx(Xrotation) · Ry(Yrotation), rotations in degrees about
the parent-aligned axes, in the order the channels are listed. The root's OFFSET is 0 0 0 and its
position channels are the hips' absolute position: readers that add the channels to the root
offset and readers that replace it then agree. Offsets are metres by default (`unit="cm"` scales
offsets and root positions by 100). The rest pose (all channels 0) is VRM's T-pose.

Axes. Blender's BVH importer (io_anim_bvh) reads with `axis_forward='-Z', axis_up='Y'` by
default, i.e. it maps the file's -Z to Blender's forward +Y and the file's +Y to Blender's up +Z
(Blender's front view looks along +Y, so a figure that faces the front-view camera faces -Y).
A file character that stands along +Y and faces +Z therefore imports upright, facing -Y: facing
the front view. That is the Y-up, +Z-facing frame of `animator.frames` (the same as glTF),
and the character's left is the file's +X. Every vector and rotation is converted with it.
"""

from __future__ import annotations

import io
from typing import Literal

import numpy as np

from animator import quaternion as quat
from animator.character.skeleton import Skeleton
from animator.frames import quaternions_to_y_up, vectors_to_y_up
from animator.motion.sampled import SampledMotion
from animator.quaternion import FloatArray

BvhUnit = Literal["m", "cm"]
UNIT_SCALE: dict[str, float] = {"m": 1.0, "cm": 100.0}
"""Length unit of offsets and root positions -> factor from metres."""

ROTATION_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")
"""Rotation channel order of every joint: R = Rz · Rx · Ry (intrinsic, as listed)."""
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")

_DECIMALS = 6


class BvhExportError(ValueError):
    """The motion cannot be written as BVH (unknown unit)."""


def euler_zxy_deg(q_wxyz: FloatArray) -> FloatArray:
    """Angles (z, x, y) in degrees with R(q) = Rz(z) · Rx(x) · Ry(y). q: (..., 4) -> (..., 3).

    From R = Rz Rx Ry: R[2,1] = sin x, R[0,1] = -sin z cos x, R[1,1] = cos z cos x,
    R[2,0] = -cos x sin y, R[2,2] = cos x cos y.
    """
    r = quat.to_matrix(q_wxyz)
    x = np.arcsin(np.clip(r[..., 2, 1], -1.0, 1.0))
    z = np.arctan2(-r[..., 0, 1], r[..., 1, 1])
    y = np.arctan2(-r[..., 2, 0], r[..., 2, 2])
    return np.asarray(np.degrees(np.stack((z, x, y), axis=-1)), dtype=np.float64)


def _format(values: tuple[float, ...] | FloatArray) -> str:
    return " ".join(f"{float(v):.{_DECIMALS}f}" for v in values)


def _hierarchy(skeleton: Skeleton, scale: float) -> list[str]:
    offsets = vectors_to_y_up(skeleton.offsets_m) * scale
    children: dict[int, list[int]] = {j.index: [] for j in skeleton.joints}
    for j in skeleton.joints:
        if j.parent >= 0:
            children[j.parent].append(j.index)
    lines = ["HIERARCHY"]

    def emit(index: int, depth: int) -> None:
        joint = skeleton.joints[index]
        pad = "\t" * depth
        channels: tuple[str, ...]
        if joint.parent < 0:
            lines.append(f"{pad}ROOT {joint.name}")
            offset = np.zeros(3)
            channels = (*POSITION_CHANNELS, *ROTATION_CHANNELS)
        else:
            lines.append(f"{pad}JOINT {joint.name}")
            offset = offsets[index]
            channels = ROTATION_CHANNELS
        lines.append(f"{pad}{{")
        lines.append(f"{pad}\tOFFSET {_format(offset)}")
        lines.append(f"{pad}\tCHANNELS {len(channels)} {' '.join(channels)}")
        for child in children[index]:
            emit(child, depth + 1)
        if joint.tip_m is not None:
            tip = vectors_to_y_up(np.asarray(joint.tip_m)) * scale
            lines.extend(
                [
                    f"{pad}\tEnd Site",
                    f"{pad}\t{{",
                    f"{pad}\t\tOFFSET {_format(tip)}",
                    f"{pad}\t}}",
                ]
            )
        lines.append(f"{pad}}}")

    roots = [j.index for j in skeleton.joints if j.parent < 0]
    for root in roots:
        emit(root, 0)
    return lines


def _joint_order(skeleton: Skeleton) -> list[int]:
    """Joints in the depth-first order the HIERARCHY lists them (the channel order)."""
    children: dict[int, list[int]] = {j.index: [] for j in skeleton.joints}
    for j in skeleton.joints:
        if j.parent >= 0:
            children[j.parent].append(j.index)
    order: list[int] = []

    def visit(index: int) -> None:
        order.append(index)
        for child in children[index]:
            visit(child)

    for j in skeleton.joints:
        if j.parent < 0:
            visit(j.index)
    return order


def motion_channels(motion: SampledMotion, unit: BvhUnit = "m") -> FloatArray:
    """(T, 6 + 3 (J - 1)) channel values in file order: root position, then rotations (deg)."""
    if unit not in UNIT_SCALE:
        raise BvhExportError(f"unknown unit {unit!r}; units: {', '.join(UNIT_SCALE)}")
    order = _joint_order(motion.skeleton)
    local_y_up = quaternions_to_y_up(motion.local_rotations[:, order, :])
    angles = euler_zxy_deg(local_y_up)  # (T, J, 3)
    # Keep each angle continuous in time (Euler angles are defined modulo 360°).
    angles = np.unwrap(angles, period=360.0, axis=0)
    position = vectors_to_y_up(motion.root_position_w) * UNIT_SCALE[unit]
    return np.concatenate((position, angles.reshape(motion.frame_count, -1)), axis=1)


def encode_bvh(motion: SampledMotion, unit: BvhUnit = "m") -> bytes:
    """The motion as BVH text (UTF-8 bytes; joint names are ASCII)."""
    if unit not in UNIT_SCALE:
        raise BvhExportError(f"unknown unit {unit!r}; units: {', '.join(UNIT_SCALE)}")
    lines = _hierarchy(motion.skeleton, UNIT_SCALE[unit])
    lines += [
        "MOTION",
        f"Frames: {motion.frame_count}",
        f"Frame Time: {1.0 / motion.fps:.8f}",
    ]
    values = motion_channels(motion, unit)
    # Rounding removes -0.0 artefacts so identical motions print identically.
    values = np.round(values, _DECIMALS) + 0.0
    out = io.StringIO()
    out.write("\n".join(lines) + "\n")
    np.savetxt(out, values, fmt=f"%.{_DECIMALS}f", delimiter=" ")
    return out.getvalue().encode("ascii")
