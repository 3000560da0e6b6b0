"""The face in glTF: the body mesh's morph targets and their `weights` animation channel.

Morph targets (glTF 2.0 §3.7.2.2) are POSITION offsets in the asset's Y-up frame, written as
sparse accessors (only the face's vertices move; the rest are implicit zeros), one per target,
named in `mesh.extras.targetNames` (the convention three.js and Blender read; ARKit names).
The `weights` channel (§3.11) animates all targets of the body node: per keyframe K floats, in
target order, LINEAR.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pygltflib
from numpy.typing import NDArray

from animator.face.face_mesh import MorphTargets
from animator.frames import vectors_to_y_up
from animator.quaternion import FloatArray

_FLOAT = pygltflib.FLOAT


def _pad4(data: bytes) -> bytes:
    return data + b"\x00" * (-len(data) % 4)


def add_morph_targets(
    gltf: dict[str, Any], binary: bytes, targets: MorphTargets, mesh_index: int = 0
) -> tuple[dict[str, Any], bytes]:
    """The document (a JSON dict) and its padded binary buffer, with `targets` on every
    primitive of mesh `mesh_index` (a new dict; `gltf` is not changed)."""
    index_type = (
        pygltflib.UNSIGNED_SHORT if targets.vertex_count < 65536 else pygltflib.UNSIGNED_INT
    )
    index_dtype = np.uint16 if index_type == pygltflib.UNSIGNED_SHORT else np.uint32
    index_blob = b""
    value_blob = b""
    sparse: list[tuple[int, int, int, NDArray[np.float32]]] = []
    for offsets in targets.offsets_m:
        moved = np.flatnonzero(np.any(np.abs(offsets) > 1e-9, axis=1))
        values = vectors_to_y_up(offsets[moved]).astype(np.float32)
        indices = targets.vertex_indices[moved].astype(index_dtype)
        sparse.append((len(moved), len(index_blob), len(value_blob), values))
        index_blob = _pad4(index_blob + indices.tobytes())
        value_blob += values.tobytes()
    views = list(gltf["bufferViews"])
    index_view = len(views)
    views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(index_blob)})
    binary = _pad4(binary + index_blob)
    value_view = len(views)
    views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(value_blob)})
    binary = _pad4(binary + value_blob)
    accessors = list(gltf["accessors"])
    first = len(accessors)
    for count, index_offset, value_offset, values in sparse:
        # min/max of every vertex's offset: the implicit zeros of the unmoved ones count.
        low = np.minimum(values.min(axis=0, initial=0.0), 0.0)
        high = np.maximum(values.max(axis=0, initial=0.0), 0.0)
        accessor: dict[str, Any] = {
            "componentType": _FLOAT,
            "count": targets.vertex_count,
            "type": "VEC3",
            "min": [float(x) for x in low],
            "max": [float(x) for x in high],
        }
        if count:  # a target that moves nothing is all zeros: no sparse part (count >= 1)
            accessor["sparse"] = {
                "count": count,
                "indices": {
                    "bufferView": index_view,
                    "byteOffset": index_offset,
                    "componentType": index_type,
                },
                "values": {"bufferView": value_view, "byteOffset": value_offset},
            }
        accessors.append(accessor)
    meshes = [dict(m) for m in gltf["meshes"]]
    mesh = meshes[mesh_index]
    names = list(targets.names)
    mesh["primitives"] = [
        {**p, "targets": [{"POSITION": first + k} for k in range(len(names))]}
        for p in mesh["primitives"]
    ]
    mesh["weights"] = [0.0] * len(names)
    mesh["extras"] = {**mesh.get("extras", {}), "targetNames": names}
    document = {
        **gltf,
        "bufferViews": views,
        "accessors": accessors,
        "meshes": meshes,
        "buffers": [{"byteLength": len(binary)}],
    }
    return document, binary


def weights_channel(
    weights: FloatArray, times_accessor: int, node: int, byte_offset: int, buffer_view: int
) -> tuple[bytes, dict[str, Any], dict[str, Any], dict[str, Any]]:
    """The `weights` channel of `node` from (T, K) weights: its bytes (to be placed at
    `byte_offset` of `buffer_view`), output accessor, sampler (output index to be set by the
    caller as `len(accessors)`) and channel (sampler index to be set likewise)."""
    data = np.ascontiguousarray(np.clip(weights, 0.0, 1.0), dtype=np.float32).tobytes()
    accessor = {
        "bufferView": buffer_view,
        "byteOffset": byte_offset,
        "componentType": _FLOAT,
        "count": int(weights.size),
        "type": "SCALAR",
    }
    sampler = {"input": times_accessor, "interpolation": "LINEAR"}
    channel = {"target": {"node": node, "path": "weights"}}
    return data, accessor, sampler, channel
