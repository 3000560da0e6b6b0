"""Our 89-DOF skeleton fitted to an uploaded avatar's humanoid rest pose.

Every joint of the shipped skeleton stays (same names, DOFs and limits, so every planner and
exporter works unchanged); only the rest offsets, segment tips, radii and masses change:

* a joint the avatar has is placed at its bone's rest position (converted from glTF's Y-up
  frame to ours). The forearm and hand offsets are laid along the arm's axis (±Y) and the shin
  and foot offsets straight down, keeping the avatar's lengths: the analytic arm and leg IK
  assume straight segments, and VRM's T-pose has them straight anyway;
* a joint it lacks where VRM makes the bone optional is placed on its child's position, at zero
  distance from its parent (`chest` on `spine`, `neck` on `head`, a shoulder on its upper arm),
  so the writers can fold its rotation into the bone below exactly
  (`animator.export.humanoid_pose`); `upperChest`, which we do not have, is covered by `chest`;
* a finger it lacks keeps our finger, scaled with the forearm, so hand shapes still plan; the
  writers do not write it (`present_bones`);
* tips (head top, fingertips, toes), segment radii and masses scale with the avatar's height
  (masses with its cube), so the MuJoCo model stays plausible.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from animator.character.skeleton import Joint, Skeleton
from animator.character.vrm_humanoid import VrmHumanoid
from animator.frames import vectors_from_y_up
from animator.quaternion import FloatArray

FOLDED_ONTO_CHILD: dict[str, str] = {
    "chest": "spine",
    "neck": "head",
    "leftShoulder": "leftUpperArm",
    "rightShoulder": "rightUpperArm",
}
"""Optional VRM bones we have: when missing, placed where this bone is (zero offset)."""

STRAIGHT_SEGMENTS: dict[str, tuple[float, float, float]] = {
    "leftLowerArm": (0.0, 1.0, 0.0),
    "leftHand": (0.0, 1.0, 0.0),
    "rightLowerArm": (0.0, -1.0, 0.0),
    "rightHand": (0.0, -1.0, 0.0),
    "leftLowerLeg": (0.0, 0.0, -1.0),
    "leftFoot": (0.0, 0.0, -1.0),
    "rightLowerLeg": (0.0, 0.0, -1.0),
    "rightFoot": (0.0, 0.0, -1.0),
}
"""Offsets laid along a fixed direction (internal frame), keeping the avatar's length."""

FINGERS = ("Thumb", "Index", "Middle", "Ring", "Little")


@dataclass(frozen=True)
class FittedSkeleton:
    """Our skeleton on the avatar's body, and how the two correspond."""

    skeleton: Skeleton
    present_bones: tuple[str, ...]
    """Our joints the avatar has as humanoid bones (the ones written to its files)."""
    height_scale: float
    """Avatar head height over ours (scales tips, radii, the gesture space)."""
    arm_scale: float
    """Avatar upper arm + forearm length over ours."""


def _arm_length(positions: dict[str, FloatArray]) -> float:
    return float(
        np.linalg.norm(positions["leftLowerArm"] - positions["leftUpperArm"])
        + np.linalg.norm(positions["leftHand"] - positions["leftLowerArm"])
    )


def fit_skeleton(base: Skeleton, humanoid: VrmHumanoid) -> FittedSkeleton:
    """Our skeleton with the avatar's proportions (see the module doc)."""
    avatar = {
        b: vectors_from_y_up(humanoid.bone_position(b))
        for b in humanoid.bone_nodes
        if b in base.joint_names
    }
    ours = {j.name: base.rest_positions_w[j.index] for j in base.joints}
    height_scale = float(avatar["head"][2] / ours["head"][2])
    arm_scale = _arm_length(avatar) / _arm_length(ours)
    positions: dict[str, FloatArray] = {}
    for joint in base.joints:
        name = joint.name
        if name in avatar:
            positions[name] = avatar[name]
        elif name in FOLDED_ONTO_CHILD:
            positions[name] = avatar[FOLDED_ONTO_CHILD[name]]
        else:  # a finger: ours, scaled with the arm, hung from its parent
            parent = base.joints[joint.parent].name
            positions[name] = positions[parent] + arm_scale * np.asarray(joint.offset_m)
    joints: list[Joint] = []
    offsets = np.zeros((len(base.joints), 3))
    for joint in base.joints:
        if joint.parent < 0:
            offset = positions[joint.name]
        else:
            offset = positions[joint.name] - positions[base.joints[joint.parent].name]
            if joint.name in STRAIGHT_SEGMENTS:
                offset = float(np.linalg.norm(offset)) * np.array(STRAIGHT_SEGMENTS[joint.name])
        offsets[joint.index] = offset
        tip = joint.tip_m
        scale = arm_scale if any(f in joint.name for f in FINGERS) else height_scale
        joints.append(
            replace(
                joint,
                offset_m=(float(offset[0]), float(offset[1]), float(offset[2])),
                tip_m=None if tip is None else tuple(float(scale * c) for c in tip),  # type: ignore[arg-type]
                radius_m=joint.radius_m * height_scale,
                mass_kg=joint.mass_kg * height_scale**3,
            )
        )
    rest = np.zeros_like(offsets)
    for j in joints:
        rest[j.index] = offsets[j.index] if j.parent < 0 else rest[j.parent] + offsets[j.index]
    skeleton = Skeleton(tuple(joints), base.parents.copy(), offsets, rest)
    present = tuple(j.name for j in base.joints if j.name in avatar)
    return FittedSkeleton(skeleton, present, height_scale, arm_scale)
