"""The humanoid rest pose of a VRM 1.0 avatar: where each humanoid bone is in its T-pose.

VRM 1.0 (`VRMC_vrm.humanoid`, T-pose) puts the model's rest pose in its node transforms: Y up,
facing +Z, its left at +X, arms stretched sideways. Node transforms may carry rotations (an
unnormalized model); the world rest transform of every node is kept, so an animation can be
written for the raw nodes (`animator.export.avatar_glb`). Bones are checked against VRM 1.0's
required set; a pose that is not a T-pose (left arm not toward +X, head not above the hips) is
refused, since the gesture space would then be mirrored or upside down.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from animator.character.vrm_document import AvatarError, VrmDocument
from animator.quaternion import FloatArray

REQUIRED_BONES: tuple[str, ...] = (
    "hips", "spine", "head",
    "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg", "rightLowerLeg", "rightFoot",
    "leftUpperArm", "leftLowerArm", "leftHand", "rightUpperArm", "rightLowerArm", "rightHand",
)  # fmt: skip
"""VRM 1.0's required humanoid bones (humanoid.md, "required")."""


@dataclass(frozen=True)
class VrmHumanoid:
    """Rest transforms of an avatar's nodes and which node is which humanoid bone (Y up)."""

    bone_nodes: dict[str, int]
    """VRM humanoid bone name -> node index."""
    parents: tuple[int, ...]
    """(N,) parent node of each node, -1 for scene roots."""
    world_matrices: FloatArray
    """(N, 4, 4) rest world transform of every node (glTF's frame)."""
    local_matrices: FloatArray
    """(N, 4, 4) rest local transform of every node."""

    def bone_position(self, bone: str) -> FloatArray:
        """(3,) rest world position of a bone, glTF's frame, metres."""
        return np.asarray(self.world_matrices[self.bone_nodes[bone], :3, 3], dtype=np.float64)


def _quat_xyzw_to_matrix(q: list[float]) -> FloatArray:
    x, y, z, w = (float(c) for c in q)
    n = np.sqrt(x * x + y * y + z * z + w * w)
    if not np.isfinite(n) or n < 1e-9:
        raise AvatarError(f"a node rotation {q} is not a unit quaternion")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _local_matrix(node: dict[str, Any], index: int) -> FloatArray:
    try:
        if "matrix" in node:
            m = np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major
        else:
            m = np.eye(4)
            scale = np.array(node.get("scale", [1.0, 1.0, 1.0]), dtype=np.float64)
            m[:3, :3] = _quat_xyzw_to_matrix(node.get("rotation", [0.0, 0.0, 0.0, 1.0])) * scale
            m[:3, 3] = np.array(node.get("translation", [0.0, 0.0, 0.0]), dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise AvatarError(f"node {index} has a malformed transform: {error}") from None
    if not np.all(np.isfinite(m)):
        raise AvatarError(f"node {index} has a non-finite transform")
    return m


def read_humanoid(document: VrmDocument) -> VrmHumanoid:
    """The avatar's humanoid rest pose; AvatarError (422) naming missing or bad bones."""
    gltf = document.gltf
    nodes = gltf.get("nodes", [])
    n = len(nodes)
    parents = [-1] * n
    for i, node in enumerate(nodes):
        for child in node.get("children", []) if isinstance(node, dict) else []:
            if not isinstance(child, int) or not 0 <= child < n or parents[child] != -1:
                raise AvatarError(f"node {i} lists child {child!r}, which is not a valid node")
            parents[child] = i
    local = np.array([_local_matrix(node, i) for i, node in enumerate(nodes)]).reshape(n, 4, 4)
    world = np.empty_like(local)
    # parents before children, iteratively (a deep hierarchy must not exhaust the stack)
    order = [i for i in range(n) if parents[i] < 0]
    kids: list[list[int]] = [[] for _ in range(n)]
    for i, p in enumerate(parents):
        if p >= 0:
            kids[p].append(i)
    k = 0
    while k < len(order):
        i = order[k]
        p = parents[i]
        world[i] = local[i] if p < 0 else world[p] @ local[i]
        order.extend(kids[i])
        k += 1
    if len(order) != n:
        raise AvatarError("the node hierarchy has a cycle (some nodes are their own ancestors)")

    humanoid = document.vrm.get("humanoid")
    bones_raw = humanoid.get("humanBones") if isinstance(humanoid, dict) else None
    if not isinstance(bones_raw, dict):
        raise AvatarError(
            "VRMC_vrm.humanoid.humanBones is missing; a VRM 1.0 avatar maps its humanoid bones "
            f"to nodes there (required: {', '.join(REQUIRED_BONES)})",
            missing_bones=list(REQUIRED_BONES),
        )
    bone_nodes: dict[str, int] = {}
    for name, bone in bones_raw.items():
        node = bone.get("node") if isinstance(bone, dict) else None
        if not isinstance(node, int) or not 0 <= node < n:
            raise AvatarError(f"humanBones.{name}.node is {node!r}, not a node index (0-{n - 1})")
        bone_nodes[str(name)] = node
    missing = [b for b in REQUIRED_BONES if b not in bone_nodes]
    if missing:
        raise AvatarError(
            f"the avatar lacks required humanoid bones: {', '.join(missing)} (VRM 1.0 requires "
            f"{', '.join(REQUIRED_BONES)})",
            missing_bones=missing,
        )
    result = VrmHumanoid(bone_nodes, tuple(parents), world, local)
    _check_t_pose(result)
    return result


def _check_t_pose(h: VrmHumanoid) -> None:
    hips, head = h.bone_position("hips"), h.bone_position("head")
    if not hips[1] > 0.1 or not head[1] > hips[1] + 0.05:
        raise AvatarError(
            f"the rest pose is not a standing VRM T-pose: hips at y = {hips[1]:.3f} m, head at "
            f"y = {head[1]:.3f} m (VRM 1.0: Y up, feet on y = 0, head above the hips)"
        )
    for side, sign in (("left", 1.0), ("right", -1.0)):
        upper, hand = h.bone_position(f"{side}UpperArm"), h.bone_position(f"{side}Hand")
        reach = hand - upper
        if sign * reach[0] < 0.8 * float(np.linalg.norm(reach)):
            raise AvatarError(
                f"the {side} arm is not stretched toward {'+' if sign > 0 else '-'}X in the rest "
                "pose; VRM 1.0 avatars rest in a T-pose facing +Z with their left at +X "
                "(a VRM 0.x model faces -Z: convert it to VRM 1.0)"
            )
