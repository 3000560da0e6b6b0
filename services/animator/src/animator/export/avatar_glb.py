"""An uploaded avatar's own .vrm, animated: its mesh, skin and materials with our clip (.glb).

The avatar's document is kept as it is (every extension too, so the file is still a VRM) and
gets one animation, replacing any it had, appended to its binary chunk. The clip's normalized
humanoid rotations (`animator.export.humanoid_pose`) are turned into rotations of the raw nodes
as a VRM runtime does (three-vrm's `VRMHumanoidRig`): with P the rest world rotation of the
node's parent and R its rest local rotation, raw = P⁻¹ · N · P · R, so a node whose rest
transform carries a rotation still turns about the model's axes. The hips' translation is the
clip's root position brought into the hips' parent's rest frame.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from animator import quaternion as quat
from animator.character.avatar import Avatar
from animator.export.glb_container import GlbBuilder, pack, pad4
from animator.export.humanoid_pose import (
    hemisphere_continuous,
    humanoid_bones,
    normalized_rotations,
)
from animator.frames import quaternions_to_y_up, vectors_to_y_up
from animator.motion.sampled import SampledMotion
from animator.quaternion import FloatArray

ANIMATION_NAME = "gesture"


def _rotation_of(matrix: FloatArray) -> FloatArray:
    """(4,) w, x, y, z of a transform's rotation (its scale divided out)."""
    r = matrix[:3, :3] / np.linalg.norm(matrix[:3, :3], axis=0, keepdims=True)
    return np.asarray(quat.from_matrix(r), dtype=np.float64)


def _as_trs(node: dict[str, Any], local: FloatArray) -> None:
    """An animated node must not use `matrix` (glTF 2.0 §3.5.3): rewrite it as T, R, S."""
    if "matrix" not in node:
        return
    del node["matrix"]
    scale = np.linalg.norm(local[:3, :3], axis=0)
    w, x, y, z = _rotation_of(local)
    node["translation"] = [float(c) for c in local[:3, 3]]
    node["rotation"] = [float(x), float(y), float(z), float(w)]
    node["scale"] = [float(c) for c in scale]


def encode_avatar_glb(motion: SampledMotion, avatar: Avatar) -> bytes:
    """The avatar's document with the motion as its one animation, as .glb bytes."""
    humanoid = avatar.humanoid
    bones = humanoid_bones(motion.skeleton, avatar.present_bones)
    normalized = quaternions_to_y_up(normalized_rotations(motion, bones))  # (T, B, 4) wxyz
    nodes = [humanoid.bone_nodes[name] for name in bones.names]
    parent_nodes = [humanoid.parents[n] for n in nodes]
    identity = np.eye(4)
    parent_w = np.array(
        [_rotation_of(humanoid.world_matrices[p] if p >= 0 else identity) for p in parent_nodes]
    )  # (B, 4)
    rest_local = np.array([_rotation_of(humanoid.local_matrices[n]) for n in nodes])
    raw = quat.multiply(
        quat.multiply(quat.multiply(quat.conjugate(parent_w), normalized), parent_w), rest_local
    )
    raw = hemisphere_continuous(raw)
    raw_xyzw = raw[..., (1, 2, 3, 0)].astype(np.float32)
    raw_xyzw /= np.linalg.norm(raw_xyzw, axis=-1, keepdims=True)

    hips = bones.names.index("hips")
    hips_parent = parent_nodes[hips]
    to_parent = np.linalg.inv(
        humanoid.world_matrices[hips_parent] if hips_parent >= 0 else identity
    )
    root_y_up = vectors_to_y_up(motion.root_position_w)
    hips_local = (root_y_up @ to_parent[:3, :3].T + to_parent[:3, 3]).astype(np.float32)
    times = (np.arange(motion.frame_count) / motion.fps).astype(np.float32)

    document: dict[str, Any] = copy.deepcopy(avatar.document.gltf)
    for node in nodes:
        _as_trs(document["nodes"][node], humanoid.local_matrices[node])
    base = pad4(avatar.document.binary)
    builder = GlbBuilder(binary=bytearray(base))
    builder.buffer_views = list(document.get("bufferViews", []))
    builder.accessors = list(document.get("accessors", []))
    t_acc = builder.add(times, min_max=True)
    samplers: list[dict[str, Any]] = []
    channels: list[dict[str, Any]] = []

    def channel(node: int, path: str, values: np.ndarray[Any, Any]) -> None:
        out = builder.add(np.ascontiguousarray(values))
        samplers.append({"input": t_acc, "output": out, "interpolation": "LINEAR"})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})

    channel(nodes[hips], "translation", hips_local)
    for i, node in enumerate(nodes):
        channel(node, "rotation", raw_xyzw[:, i])
    document["bufferViews"] = builder.buffer_views
    document["accessors"] = builder.accessors
    document["animations"] = [{"name": ANIMATION_NAME, "samplers": samplers, "channels": channels}]
    return pack(document, bytes(builder.binary))
