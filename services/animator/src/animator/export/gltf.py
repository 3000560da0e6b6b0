"""A `SampledMotion` as a binary glTF 2.0 file (.glb): the skinned body and one animation.

Layout of the document (glTF is Y up, the asset faces +Z; `animator.frames`):

* nodes 0..J-1 are the skeleton's joints, named with their VRM 1.0 humanoid bone names, in
  skeleton order, each child of its parent joint, with the rest offset (converted) as its
  translation; node J is the body mesh, a root node without a transform, skinned by skin 0.
  The scene (named) holds `hips` and the body.
* The bind pose is the rest pose, VRM's T-pose, where every joint's local frame is identity, so
  the inverse bind matrix of joint j is a translation by minus its rest position.
* One animation: a LINEAR rotation channel per joint, (x, y, z, w) unit quaternions made
  hemisphere-continuous frame to frame, and the root's translation channel; times k / fps as a
  float32 accessor with min and max.
* The face: the body mesh has the head's morph targets (ARKit names in
  `mesh.extras.targetNames`), and a clip with a face animates them in a `weights` channel of
  the body node (`animator.export.gltf_morph`).

Speed: the static part (the JSON of mesh, skin, nodes and its binary buffer) is built once per
process with pygltflib and kept as bytes; per clip only the animation accessors are encoded,
vectorized, and the GLB container is assembled directly (glTF 2.0 §4.4).
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass
from functools import cache
from importlib.metadata import version
from typing import Any

import numpy as np
import pygltflib

from animator.character.mesh import BodyMesh, body_mesh, face_morph_targets
from animator.character.skeleton import Skeleton, load_skeleton
from animator.export.gltf_morph import add_morph_targets, weights_channel
from animator.export.humanoid_pose import hemisphere_continuous
from animator.frames import quaternions_to_gltf_xyzw, vectors_to_y_up
from animator.motion.sampled import SampledMotion
from animator.quaternion import FloatArray

GLB_MAGIC = 0x46546C67  # "glTF"
GLB_VERSION = 2
CHUNK_JSON = 0x4E4F534A  # "JSON"
CHUNK_BIN = 0x004E4942  # "BIN\0"

SCENE_NAME = "gesture-character"
ANIMATION_NAME = "gesture"
BODY_NODE_NAME = "body"

_FLOAT = pygltflib.FLOAT
_UNSIGNED_BYTE = pygltflib.UNSIGNED_BYTE
_UNSIGNED_SHORT = pygltflib.UNSIGNED_SHORT
_UNSIGNED_INT = pygltflib.UNSIGNED_INT


class GltfExportError(ValueError):
    """The motion cannot be written as glTF (wrong skeleton, too few frames)."""


@dataclass(frozen=True)
class _StaticDocument:
    """The clip-independent part of every file: JSON (as a dict) and its binary buffer."""

    gltf: dict[str, Any]
    binary: bytes
    """Padded to a multiple of 4 bytes."""
    skeleton: Skeleton


def _pad4(data: bytes, pad: bytes = b"\x00") -> bytes:
    return data + pad * (-len(data) % 4)


def _generator() -> str:
    return f"animator {version('animator')} (pygltflib {version('pygltflib')})"


def _build_static(skeleton: Skeleton, mesh: BodyMesh) -> _StaticDocument:
    joint_count = len(skeleton.joints)
    if joint_count > 255:
        raise GltfExportError(
            f"JOINTS_0 is written as bytes: at most 255 joints, got {joint_count}"
        )
    positions = vectors_to_y_up(mesh.vertices_m).astype(np.float32)
    normals = vectors_to_y_up(mesh.normals)
    normals = (normals / np.linalg.norm(normals, axis=1, keepdims=True)).astype(np.float32)
    colors = mesh.colors.astype(np.float32)
    joints = mesh.joints.astype(np.uint8)
    weights = mesh.weights.astype(np.float32)
    index_type = _UNSIGNED_SHORT if mesh.vertex_count < 65535 else _UNSIGNED_INT
    indices = mesh.faces.astype(np.uint16 if index_type == _UNSIGNED_SHORT else np.uint32)
    rest_y_up = vectors_to_y_up(skeleton.rest_positions_w)
    inverse_bind = np.tile(np.eye(4), (joint_count, 1, 1))
    inverse_bind[:, :3, 3] = -rest_y_up
    # glTF matrices are column-major: the transpose's rows are the columns.
    inverse_bind_bytes = np.ascontiguousarray(inverse_bind.transpose(0, 2, 1)).astype(np.float32)

    blobs: list[tuple[bytes, int | None]] = [
        (positions.tobytes(), pygltflib.ARRAY_BUFFER),
        (normals.tobytes(), pygltflib.ARRAY_BUFFER),
        (colors.tobytes(), pygltflib.ARRAY_BUFFER),
        (joints.tobytes(), pygltflib.ARRAY_BUFFER),
        (weights.tobytes(), pygltflib.ARRAY_BUFFER),
        (indices.tobytes(), pygltflib.ELEMENT_ARRAY_BUFFER),
        (inverse_bind_bytes.tobytes(), None),
    ]
    buffer_views = []
    binary = b""
    for blob, target in blobs:
        buffer_views.append(
            pygltflib.BufferView(
                buffer=0, byteOffset=len(binary), byteLength=len(blob), target=target
            )
        )
        binary = _pad4(binary + blob)
    vertex_count = mesh.vertex_count
    accessors = [
        pygltflib.Accessor(
            bufferView=0,
            componentType=_FLOAT,
            count=vertex_count,
            type=pygltflib.VEC3,
            min=[float(x) for x in positions.min(axis=0)],
            max=[float(x) for x in positions.max(axis=0)],
        ),
        pygltflib.Accessor(
            bufferView=1, componentType=_FLOAT, count=vertex_count, type=pygltflib.VEC3
        ),
        pygltflib.Accessor(
            bufferView=2, componentType=_FLOAT, count=vertex_count, type=pygltflib.VEC3
        ),
        pygltflib.Accessor(
            bufferView=3, componentType=_UNSIGNED_BYTE, count=vertex_count, type=pygltflib.VEC4
        ),
        pygltflib.Accessor(
            bufferView=4, componentType=_FLOAT, count=vertex_count, type=pygltflib.VEC4
        ),
        pygltflib.Accessor(
            bufferView=5,
            componentType=index_type,
            count=int(indices.size),
            type=pygltflib.SCALAR,
            min=[int(indices.min())],
            max=[int(indices.max())],
        ),
        pygltflib.Accessor(
            bufferView=6, componentType=_FLOAT, count=joint_count, type=pygltflib.MAT4
        ),
    ]
    children: dict[int, list[int]] = {j.index: [] for j in skeleton.joints}
    for j in skeleton.joints:
        if j.parent >= 0:
            children[j.parent].append(j.index)
    offsets_y_up = vectors_to_y_up(skeleton.offsets_m)
    nodes = [
        pygltflib.Node(
            name=j.name,
            translation=[float(x) for x in offsets_y_up[j.index]],
            children=children[j.index] or None,
        )
        for j in skeleton.joints
    ]
    nodes.append(pygltflib.Node(name=BODY_NODE_NAME, mesh=0, skin=0))
    root = next(j.index for j in skeleton.joints if j.parent < 0)
    document = pygltflib.GLTF2(
        asset=pygltflib.Asset(version="2.0", generator=_generator()),
        scene=0,
        scenes=[pygltflib.Scene(name=SCENE_NAME, nodes=[root, joint_count])],
        nodes=nodes,
        meshes=[
            pygltflib.Mesh(
                name=BODY_NODE_NAME,
                primitives=[
                    pygltflib.Primitive(
                        attributes=pygltflib.Attributes(
                            POSITION=0, NORMAL=1, COLOR_0=2, JOINTS_0=3, WEIGHTS_0=4
                        ),
                        indices=5,
                        material=0,
                        mode=pygltflib.TRIANGLES,
                    )
                ],
            )
        ],
        materials=[
            pygltflib.Material(
                name="body",
                pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
                    baseColorFactor=[1.0, 1.0, 1.0, 1.0], metallicFactor=0.0, roughnessFactor=0.8
                ),
            )
        ],
        skins=[
            pygltflib.Skin(
                name="skeleton",
                joints=list(range(joint_count)),
                skeleton=root,
                inverseBindMatrices=6,
            )
        ],
        accessors=accessors,
        bufferViews=buffer_views,
        buffers=[pygltflib.Buffer(byteLength=len(binary))],
    )
    as_dict: dict[str, Any] = json.loads(document.to_json())
    return _StaticDocument(as_dict, binary, skeleton)


@cache
def _static_document() -> _StaticDocument:
    static = _build_static(load_skeleton(), body_mesh())
    gltf, binary = add_morph_targets(static.gltf, static.binary, face_morph_targets())
    return _StaticDocument(gltf, binary, static.skeleton)


def _unit_float32(q: FloatArray) -> FloatArray:
    """q: (..., 4) rounded to float32, then scaled to unit length (the norm of the float32
    values taken in float64; the squares summed left to right, the bits of `np.linalg.norm`)."""
    q32 = q.astype(np.float32)
    wide = q32.astype(np.float64)
    squares = wide * wide
    norm = np.sqrt(squares[..., 0] + squares[..., 1] + squares[..., 2] + squares[..., 3])
    return np.asarray((q32 / norm[..., None]).astype(np.float32), dtype=np.float32)


def encode_glb(motion: SampledMotion) -> bytes:
    """The motion as .glb bytes: skinned body in T-pose bind pose and one animation."""
    static = _static_document()
    skeleton = static.skeleton
    if motion.skeleton.joint_names != skeleton.joint_names:
        raise GltfExportError(
            "the motion's skeleton differs from the character's: joints "
            f"{len(motion.skeleton.joints)} vs {len(skeleton.joints)}"
        )
    frame_count = motion.frame_count
    joint_count = len(skeleton.joints)
    times = (np.arange(frame_count, dtype=np.float64) / motion.fps).astype(np.float32)
    if frame_count > 1 and not np.all(np.diff(times) > 0):
        raise GltfExportError(
            f"{frame_count} frames at {motion.fps} fps do not have distinct float32 times"
        )
    q = hemisphere_continuous(quaternions_to_gltf_xyzw(motion.local_rotations))
    # elementwise, so rounded before the transpose (which then moves half the bytes)
    rotations = np.ascontiguousarray(_unit_float32(q).transpose(1, 0, 2))  # (J, T, 4)
    translations = vectors_to_y_up(motion.root_position_w).astype(np.float32)

    base = len(static.binary)
    # the arrays' own buffers (C-contiguous: the bytes of `tobytes()`), joined once with
    # everything else at the end: each `tobytes` or `+` of megabytes is a copy
    times_bytes = np.ascontiguousarray(times).data.cast("B")
    translation_bytes = np.ascontiguousarray(translations).data.cast("B")
    rotation_bytes = rotations.data.cast("B")
    animation_parts: list[bytes | memoryview] = [times_bytes, translation_bytes, rotation_bytes]
    animation_length = len(times_bytes) + len(translation_bytes) + len(rotation_bytes)
    gltf = static.gltf
    view_index = len(gltf["bufferViews"])
    accessor_index = len(gltf["accessors"])
    buffer_views = [
        *gltf["bufferViews"],
        {"buffer": 0, "byteOffset": base, "byteLength": animation_length},
    ]
    accessors: list[dict[str, Any]] = [
        *gltf["accessors"],
        {
            "bufferView": view_index,
            "byteOffset": 0,
            "componentType": _FLOAT,
            "count": frame_count,
            "type": "SCALAR",
            "min": [float(times[0])],
            "max": [float(times[-1])],
        },
        {
            "bufferView": view_index,
            "byteOffset": len(times_bytes),
            "componentType": _FLOAT,
            "count": frame_count,
            "type": "VEC3",
        },
    ]
    rotation_start = len(times_bytes) + len(translation_bytes)
    joint_stride = frame_count * 16
    accessors += [
        {
            "bufferView": view_index,
            "byteOffset": rotation_start + j * joint_stride,
            "componentType": _FLOAT,
            "count": frame_count,
            "type": "VEC4",
        }
        for j in range(joint_count)
    ]
    times_accessor = accessor_index
    root = next(j.index for j in skeleton.joints if j.parent < 0)
    samplers = [
        {"input": times_accessor, "output": accessor_index + 2 + j, "interpolation": "LINEAR"}
        for j in range(joint_count)
    ]
    samplers.append(
        {"input": times_accessor, "output": accessor_index + 1, "interpolation": "LINEAR"}
    )
    channels = [
        {"sampler": j, "target": {"node": j, "path": "rotation"}} for j in range(joint_count)
    ]
    channels.append({"sampler": joint_count, "target": {"node": root, "path": "translation"}})
    if motion.face is not None:
        names = gltf["meshes"][0]["extras"]["targetNames"]
        if list(motion.face.target_names) != names:
            raise GltfExportError(
                f"the clip's face targets {list(motion.face.target_names)} differ from the "
                f"mesh's {names}"
            )
        data, accessor, sampler, channel = weights_channel(
            motion.face.weights, times_accessor, joint_count, animation_length, view_index
        )
        animation_parts.append(data)
        animation_length += len(data)
        buffer_views[-1]["byteLength"] = animation_length
        samplers.append({**sampler, "output": len(accessors)})
        channels.append({**channel, "sampler": len(samplers) - 1})
        accessors.append(accessor)
    padding = b"\x00" * (-animation_length % 4)
    binary_length = len(static.binary) + animation_length + len(padding)
    document = {
        **gltf,
        "accessors": accessors,
        "bufferViews": buffer_views,
        "buffers": [{"byteLength": binary_length}],
        "animations": [{"name": ANIMATION_NAME, "samplers": samplers, "channels": channels}],
    }
    json_chunk = _pad4(json.dumps(document, separators=(",", ":")).encode("utf-8"), b" ")
    total = 12 + 8 + len(json_chunk) + 8 + binary_length
    return b"".join(
        (
            struct.pack("<III", GLB_MAGIC, GLB_VERSION, total),
            struct.pack("<II", len(json_chunk), CHUNK_JSON),
            json_chunk,
            struct.pack("<II", binary_length, CHUNK_BIN),
            static.binary,
            *animation_parts,
            padding,
        )
    )


def static_document() -> tuple[dict[str, Any], bytes]:
    """The clip-independent document (skinned body, T-pose) and its binary buffer, for writers
    that extend it (`animator.export.vrm`). The dict is shared: copy before changing it."""
    static = _static_document()
    return static.gltf, static.binary
