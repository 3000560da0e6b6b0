"""A `SampledMotion` as VRM Animation (.vrma): glTF binary with `VRMC_vrm_animation` 1.0.

What three-vrm (`@pixiv/three-vrm-animation`), UniVRM and VRM apps read (glTF is Y up and the
model faces +Z; `animator.frames`):

* one node per humanoid bone, named with its VRM 1.0 name, in the rest pose: the VRM T-pose,
  identity rotation, the rest offset from its parent bone as translation; `humanoid.humanBones`
  maps each bone name to its node;
* one animation: a LINEAR rotation channel per bone (normalized humanoid rotations,
  `animator.export.humanoid_pose`) and the hips' translation channel (model space);
* gaze as the `lookAt` node, a child of `head` at the eyes whose rotation turns the head's +Z
  (straight ahead) toward the gaze target, yaw then pitch (three-vrm's `VRMLookAtQuaternionProxy`
  reads it as the eyes' yaw and pitch);
* expressions (preset or custom, by name), each a node whose translation's x is the weight.

The rest pose is the character's own, so a .vrma made for an uploaded avatar carries its
proportions; a player scales the hips' translation by the ratio of hips heights.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from animator import quaternion as quat
from animator.export.glb_container import GlbBuilder, pack
from animator.export.humanoid_pose import (
    chain_world_pose,
    hemisphere_continuous,
    humanoid_bones,
    normalized_rotations,
)
from animator.export.vrm_expression_weights import VRMA_PRESETS
from animator.frames import quaternions_to_gltf_xyzw, vectors_to_y_up
from animator.motion.sampled import SampledMotion
from animator.poses.gaze import EYE_OFFSET_HEAD_M
from animator.quaternion import FloatArray

SPEC_VERSION = "1.0"
EXTENSION = "VRMC_vrm_animation"
ANIMATION_NAME = "gesture"
LOOK_AT_NODE_NAME = "lookAt"


class VrmaExportError(ValueError):
    """The motion cannot be written as .vrma (too few frames, times not distinct)."""


def look_at_rotations(motion: SampledMotion, eye_offset_m: FloatArray) -> FloatArray | None:
    """(T, 4) glTF (x, y, z, w) head-relative gaze rotations, or None without a gaze track.

    eye_offset_m: (3,) eyes relative to the head joint, internal frame. The rotation is
    R_y(yaw) R_x(pitch), which takes the head's +Z to the direction from the eyes to the target.
    """
    if motion.gaze_target_w is None:
        return None
    head_w, head_q = chain_world_pose(motion, "head")
    eyes_w = head_w + quat.rotate(head_q, eye_offset_m)
    direction_head = vectors_to_y_up(
        quat.rotate(quat.conjugate(head_q), motion.gaze_target_w - eyes_w)
    )
    dx, dy, dz = direction_head[:, 0], direction_head[:, 1], direction_head[:, 2]
    yaw = np.arctan2(dx, dz)
    pitch = np.arctan2(-dy, np.hypot(dx, dz))
    q_yaw = np.stack([np.cos(yaw / 2), 0 * yaw, np.sin(yaw / 2), 0 * yaw], axis=-1)
    q_pitch = np.stack([np.cos(pitch / 2), np.sin(pitch / 2), 0 * yaw, 0 * yaw], axis=-1)
    q = quat.multiply(q_yaw, q_pitch)  # (w, x, y, z) in glTF's frame already
    q = hemisphere_continuous(q[:, None, :])[:, 0, :]
    return np.ascontiguousarray(q[:, (1, 2, 3, 0)])


def encode_vrma(
    motion: SampledMotion,
    bone_names: Sequence[str] | None = None,
    expressions: Mapping[str, FloatArray] | None = None,
    eye_offset_m: FloatArray = EYE_OFFSET_HEAD_M,
) -> bytes:
    """The motion as .vrma bytes.

    bone_names: the humanoid bones to write (default: every joint of the skeleton; an uploaded
    avatar's own bones otherwise). expressions: name -> (T,) weights in [0, 1].
    """
    frame_count = motion.frame_count
    times = (np.arange(frame_count, dtype=np.float64) / motion.fps).astype(np.float32)
    if frame_count > 1 and not np.all(np.diff(times) > 0):
        raise VrmaExportError(
            f"{frame_count} frames at {motion.fps} fps do not have distinct float32 times"
        )
    bones = humanoid_bones(motion.skeleton, bone_names)
    rotations = quaternions_to_gltf_xyzw(hemisphere_continuous(normalized_rotations(motion, bones)))
    rotations_32 = rotations.astype(np.float32)
    rotations_32 /= np.linalg.norm(rotations_32, axis=-1, keepdims=True)
    root_translation = vectors_to_y_up(motion.root_position_w).astype(np.float32)

    builder = GlbBuilder()
    t_acc = builder.add(times, min_max=True)
    nodes: list[dict[str, Any]] = []
    children: dict[int, list[int]] = {i: [] for i in range(len(bones.names))}
    offsets_y_up = vectors_to_y_up(bones.rest_offsets_m)
    for i, name in enumerate(bones.names):
        nodes.append({"name": name, "translation": [float(x) for x in offsets_y_up[i]]})
        if bones.parents[i] >= 0:
            children[bones.parents[i]].append(i)
    samplers: list[dict[str, Any]] = []
    channels: list[dict[str, Any]] = []

    def channel(node: int, path: str, values: np.ndarray[Any, Any]) -> None:
        out = builder.add(np.ascontiguousarray(values))
        samplers.append({"input": t_acc, "output": out, "interpolation": "LINEAR"})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})

    root = bones.parents.index(-1)
    channel(root, "translation", root_translation)
    for i in range(len(bones.names)):
        channel(i, "rotation", rotations_32[:, i])

    extension: dict[str, Any] = {
        "specVersion": SPEC_VERSION,
        "humanoid": {"humanBones": {name: {"node": i} for i, name in enumerate(bones.names)}},
    }
    scene_roots = [root]
    look_at = look_at_rotations(motion, eye_offset_m) if "head" in bones.names else None
    if look_at is not None:
        head = bones.names.index("head")
        node = len(nodes)
        nodes.append(
            {
                "name": LOOK_AT_NODE_NAME,
                "translation": [float(x) for x in vectors_to_y_up(eye_offset_m)],
            }
        )
        children[head].append(node)
        channel(node, "rotation", look_at.astype(np.float32))
        extension["lookAt"] = {"node": node}
    if expressions:
        preset: dict[str, Any] = {}
        custom: dict[str, Any] = {}
        for name in sorted(expressions):
            weights = np.clip(np.asarray(expressions[name], dtype=np.float64), 0.0, 1.0)
            if weights.shape != (frame_count,):
                raise VrmaExportError(
                    f"expression {name!r} has {weights.shape} weights, expected ({frame_count},)"
                )
            node = len(nodes)
            nodes.append({"name": f"expression.{name}"})
            scene_roots.append(node)
            values = np.zeros((frame_count, 3), dtype=np.float32)
            values[:, 0] = weights
            channel(node, "translation", values)
            (preset if name in VRMA_PRESETS else custom)[name] = {"node": node}
        extension["expressions"] = {k: v for k, v in (("preset", preset), ("custom", custom)) if v}
    for i, kids in children.items():
        if kids:
            nodes[i]["children"] = kids
    document: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": "animator (VRM Animation writer)"},
        "extensionsUsed": [EXTENSION],
        "extensions": {EXTENSION: extension},
        "scene": 0,
        "scenes": [{"name": "vrm-animation", "nodes": scene_roots}],
        "nodes": nodes,
        "accessors": builder.accessors,
        "bufferViews": builder.buffer_views,
        "animations": [{"name": ANIMATION_NAME, "samplers": samplers, "channels": channels}],
    }
    return pack(document, bytes(builder.binary))
