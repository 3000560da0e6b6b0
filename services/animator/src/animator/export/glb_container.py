"""Assembling a binary glTF (GLB, glTF 2.0 §4.4) from a JSON document and accessor data.

`GlbBuilder` appends arrays to one binary buffer, each in its own 4-byte aligned buffer view
with an accessor, and `pack` writes the container. Used by the .vrm, .vrma and uploaded-avatar
writers; arrays are little-endian as numpy writes them on every platform we run on.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass, field
from typing import Any

import numpy as np

GLB_MAGIC = 0x46546C67  # "glTF"
GLB_VERSION = 2
CHUNK_JSON = 0x4E4F534A  # "JSON"
CHUNK_BIN = 0x004E4942  # "BIN\0"

FLOAT = 5126
UNSIGNED_BYTE = 5121
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963

_COMPONENT_TYPES: dict[str, int] = {
    "float32": FLOAT,
    "uint8": UNSIGNED_BYTE,
    "uint16": UNSIGNED_SHORT,
    "uint32": UNSIGNED_INT,
}
_TYPES: dict[int, str] = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}


def pad4(data: bytes, pad: bytes = b"\x00") -> bytes:
    """`data` padded to a multiple of 4 bytes (zeros for binary, spaces for JSON)."""
    return data + pad * (-len(data) % 4)


@dataclass
class GlbBuilder:
    """Accessors and buffer views over one growing binary buffer (buffer 0)."""

    binary: bytearray = field(default_factory=bytearray)
    buffer_views: list[dict[str, Any]] = field(default_factory=list)
    accessors: list[dict[str, Any]] = field(default_factory=list)

    def add(
        self,
        array: np.ndarray[Any, Any],
        *,
        target: int | None = None,
        min_max: bool = False,
        normalized: bool = False,
    ) -> int:
        """Append `array` of shape (N,) or (N, k) (or (N, 4, 4) matrices, column-major already);
        return its accessor index."""
        component = _COMPONENT_TYPES[str(array.dtype)]
        count = int(array.shape[0])
        width = int(np.prod(array.shape[1:])) if array.ndim > 1 else 1
        data = np.ascontiguousarray(array).tobytes()
        view: dict[str, Any] = {
            "buffer": 0,
            "byteOffset": len(self.binary),
            "byteLength": len(data),
        }
        if target is not None:
            view["target"] = target
        self.buffer_views.append(view)
        self.binary += pad4(data)
        accessor: dict[str, Any] = {
            "bufferView": len(self.buffer_views) - 1,
            "componentType": component,
            "count": count,
            "type": _TYPES[width],
        }
        if normalized:
            accessor["normalized"] = True
        if min_max:
            flat = array.reshape(count, width)
            cast = float if component == FLOAT else int
            accessor["min"] = [cast(x) for x in flat.min(axis=0)]
            accessor["max"] = [cast(x) for x in flat.max(axis=0)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1


def pack(document: dict[str, Any], binary: bytes) -> bytes:
    """The GLB container of `document` (its `buffers` set here to the one binary chunk)."""
    body = pad4(bytes(binary))
    doc = {**document, "buffers": [{"byteLength": len(body)}]} if body else document
    json_chunk = pad4(json.dumps(doc, separators=(",", ":")).encode("utf-8"), b" ")
    total = 12 + 8 + len(json_chunk) + (8 + len(body) if body else 0)
    parts = [
        struct.pack("<III", GLB_MAGIC, GLB_VERSION, total),
        struct.pack("<II", len(json_chunk), CHUNK_JSON),
        json_chunk,
    ]
    if body:
        parts += [struct.pack("<II", len(body), CHUNK_BIN), body]
    return b"".join(parts)
