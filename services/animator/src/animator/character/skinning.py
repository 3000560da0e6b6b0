"""Linear blend skinning of the body mesh by a posed skeleton (what a glTF viewer computes).

The bind pose is the rest pose with identity joint rotations, so joint j's skinning transform is
x -> R_j (x - rest_j) + p_j with R_j, p_j its world rotation and position; a vertex moves by the
weighted sum of its joints' transforms (glTF 2.0 §3.7.3.3 with inverse bind = translation(-rest)).
"""

from __future__ import annotations

import numpy as np

from animator import quaternion as quat
from animator.character.mesh import BodyMesh
from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray


def skin_vertices(
    mesh: BodyMesh,
    skeleton: Skeleton,
    positions_w: FloatArray,
    rotations_w: FloatArray,
    rest_vertices_m: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Posed vertex positions and normals.

    positions_w: (..., J, 3) and rotations_w: (..., J, 4) from `Skeleton.forward_kinematics`;
    rest_vertices_m: (..., V, 3) rest positions with morph targets applied (glTF morphs before
    it skins), default the mesh's own. Returns vertices_w (..., V, 3) in metres and unit
    normals (..., V, 3).
    """
    rot = quat.to_matrix(rotations_w)  # (..., J, 3, 3)
    shift = positions_w - np.einsum("...jab,jb->...ja", rot, skeleton.rest_positions_w)
    w = mesh.weights  # (V, 4)
    blended_rot = np.einsum("vk,...vkab->...vab", w, rot[..., mesh.joints, :, :])
    blended_shift = np.einsum("vk,...vka->...va", w, shift[..., mesh.joints, :])
    rest = mesh.vertices_m if rest_vertices_m is None else rest_vertices_m
    vertices = np.einsum("...vab,...vb->...va", blended_rot, rest) + blended_shift
    normals = np.einsum("...vab,vb->...va", blended_rot, mesh.normals)
    normals /= np.maximum(np.linalg.norm(normals, axis=-1, keepdims=True), 1e-12)
    return vertices, normals
