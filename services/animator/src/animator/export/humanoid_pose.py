"""A motion as VRM *normalized* humanoid rotations: what .vrma files and VRM runtimes exchange.

In the normalized humanoid every bone's rest (T-pose) local rotation is identity and its axes are
the model's axes, so a bone's animated local rotation is its world rotation relative to the world
rotation of its nearest written ancestor. Our skeleton's rest pose has the same property, so when
every joint is written the normalized rotations are the local rotations themselves; when an
avatar lacks some of our joints (no `chest`, no `neck`, no shoulders, no fingers) the missing
joints' rotations are folded into the nearest written descendant this way. That is exact because
a character built from such an avatar places a missing joint at zero distance from its parent
(`animator.character.avatar_skeleton`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.character.skeleton import Skeleton
from animator.motion.sampled import SampledMotion
from animator.quaternion import FloatArray


@dataclass(frozen=True)
class HumanoidBones:
    """The skeleton joints written as humanoid bones and their parents among themselves."""

    names: tuple[str, ...]
    joint_indices: NDArray[np.int64]
    """(B,) index of each bone in the skeleton."""
    parents: tuple[int, ...]
    """Index into `names` of each bone's nearest written ancestor, -1 for the root."""
    rest_offsets_m: FloatArray
    """(B, 3) rest offset from the written parent (the root: its rest position), internal frame."""
    is_identity_mapping: bool
    """True when the bones are all joints in skeleton order (normalized = local rotations)."""


def humanoid_bones(skeleton: Skeleton, names: Sequence[str] | None = None) -> HumanoidBones:
    """The bones `names` (default: every joint) in skeleton order with their written parents."""
    wanted = set(skeleton.joint_names if names is None else names)
    unknown = sorted(wanted - set(skeleton.joint_names))
    if unknown:
        raise KeyError(f"bones {unknown} are not joints of the skeleton")
    order = [j for j in skeleton.joints if j.name in wanted]
    position = {j.index: i for i, j in enumerate(order)}
    parents: list[int] = []
    for joint in order:
        p = joint.parent
        while p >= 0 and p not in position:
            p = skeleton.joints[p].parent
        parents.append(position[p] if p >= 0 else -1)
    idx = np.array([j.index for j in order], dtype=np.int64)
    rest = skeleton.rest_positions_w[idx]
    offsets = np.array(
        [rest[i] - (rest[p] if p >= 0 else 0.0) for i, p in enumerate(parents)], dtype=np.float64
    )
    identity = len(order) == len(skeleton.joints) and all(
        p == (skeleton.joints[j.index].parent) for j, p in zip(order, parents, strict=True)
    )
    return HumanoidBones(tuple(j.name for j in order), idx, tuple(parents), offsets, identity)


def normalized_rotations(motion: SampledMotion, bones: HumanoidBones) -> FloatArray:
    """(T, B, 4) normalized local rotations (w, x, y, z), internal frame, of the written bones."""
    if bones.is_identity_mapping:
        return np.asarray(motion.local_rotations, dtype=np.float64)
    _, rotations_w = motion.skeleton.forward_kinematics(
        motion.local_rotations, motion.root_position_w
    )
    bone_w = rotations_w[:, bones.joint_indices]
    parent_idx = np.array([max(p, 0) for p in bones.parents])
    parent_w = bone_w[:, parent_idx]
    roots = np.array([p < 0 for p in bones.parents])
    parent_w[:, roots] = quat.IDENTITY
    return np.asarray(quat.multiply(quat.conjugate(parent_w), bone_w), dtype=np.float64)


def chain_world_pose(motion: SampledMotion, joint: str) -> tuple[FloatArray, FloatArray]:
    """World position (T, 3) and rotation (T, 4) of one joint: forward kinematics along its
    chain from the root only (a head needs five joints, not the whole skeleton)."""
    skeleton = motion.skeleton
    chain: list[int] = []
    j = skeleton.joint_index(joint)
    while j >= 0:
        chain.append(j)
        j = skeleton.joints[j].parent
    chain.reverse()
    position = np.asarray(motion.root_position_w, dtype=np.float64)
    rotation = motion.local_rotations[:, chain[0]]
    for j in chain[1:]:
        position = position + quat.rotate(rotation, skeleton.offsets_m[j])
        rotation = quat.multiply(rotation, motion.local_rotations[:, j])
    return position, np.asarray(rotation, dtype=np.float64)


def hemisphere_continuous(q: FloatArray) -> FloatArray:
    """Signs flipped so consecutive quaternions lie in one hemisphere. q: (T, B, 4)."""
    if q.shape[0] < 2:
        return q
    later, earlier = q[1:], q[:-1]
    # the 4-term dot products summed left to right, as `np.sum(..., axis=-1)` does (same bits),
    # without numpy's slow reduction over a length-4 axis
    dots = (
        later[..., 0] * earlier[..., 0]
        + later[..., 1] * earlier[..., 1]
        + later[..., 2] * earlier[..., 2]
        + later[..., 3] * earlier[..., 3]
    )
    # a frame is flipped iff an odd number of sign changes precede it
    flipped = np.zeros(q.shape[:2], dtype=bool)
    np.logical_xor.accumulate(dots < 0.0, axis=0, out=flipped[1:])
    out = np.array(q, dtype=np.float64)
    np.negative(out, out=out, where=flipped[..., None])
    return out
