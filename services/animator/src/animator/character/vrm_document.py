"""Reading an uploaded VRM 1.0 file (binary glTF) safely: limits first, then the JSON.

Checks, in order, each a 422 problem naming what was wrong and what would have been right:
the GLB header and chunk table (a .vrm is a binary glTF); the JSON chunk's size and syntax;
the counts of nodes, accessors, skin joints and vertices (read from the accessor `count`s of
the meshes' POSITION attributes, before any buffer is decoded); every buffer must be the GLB's
own binary chunk (no external or data URIs); and the root extension `VRMC_vrm` 1.x. A VRM 0.x
file (root extension `VRM`) is refused with how to convert it: 0.x models face -Z and are not
normalized, and this service does not convert them.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass
from typing import Any

from service_common.domain_errors import DomainError

GLB_MAGIC = 0x46546C67
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942
VRM_EXTENSION = "VRMC_vrm"
VRM0_EXTENSION = "VRM"


class AvatarError(DomainError):
    """An uploaded avatar that cannot be used; `detail` says why and what would work."""

    title = "Unusable Avatar"


@dataclass(frozen=True)
class AvatarLimits:
    """What an upload may contain (settings `ANIMATOR_MAX_AVATAR_*`)."""

    max_bytes: int = 30 * 1024 * 1024
    max_json_bytes: int = 8 * 1024 * 1024
    max_nodes: int = 4096
    max_accessors: int = 8192
    max_vertices: int = 1_000_000
    max_joints: int = 1024


@dataclass(frozen=True)
class VrmDocument:
    """A checked VRM 1.0 file: its glTF JSON and its binary chunk."""

    gltf: dict[str, Any]
    binary: bytes

    @property
    def vrm(self) -> dict[str, Any]:
        """The `VRMC_vrm` extension object."""
        extension: dict[str, Any] = self.gltf["extensions"][VRM_EXTENSION]
        return extension


def _fail(detail: str, **extensions: Any) -> AvatarError:
    return AvatarError(detail, **extensions)


def _chunks(data: bytes, limits: AvatarLimits) -> tuple[bytes, bytes]:
    if len(data) > limits.max_bytes:
        raise _fail(
            f"the avatar is {len(data)} bytes, more than the limit of {limits.max_bytes} bytes",
            limit_bytes=limits.max_bytes,
        )
    if len(data) < 20:
        raise _fail(f"the avatar is not a binary glTF (.vrm): {len(data)} bytes is too short")
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC:
        raise _fail(
            "the avatar is not a binary glTF: a .vrm file starts with the bytes 'glTF' "
            f"(got {data[:4]!r})"
        )
    if version != 2:
        raise _fail(f"the avatar is glTF container version {version}; VRM 1.0 is glTF 2")
    if length != len(data):
        raise _fail(f"the GLB header says {length} bytes but the file has {len(data)}")
    json_length, json_type = struct.unpack_from("<II", data, 12)
    if json_type != CHUNK_JSON or 20 + json_length > len(data):
        raise _fail("the GLB's first chunk must be its JSON chunk and fit inside the file")
    if json_length > limits.max_json_bytes:
        raise _fail(
            f"the glTF JSON is {json_length} bytes, more than {limits.max_json_bytes}",
            limit_bytes=limits.max_json_bytes,
        )
    json_chunk = data[20 : 20 + json_length]
    binary = b""
    offset = 20 + json_length
    if offset + 8 <= len(data):
        bin_length, bin_type = struct.unpack_from("<II", data, offset)
        if bin_type == CHUNK_BIN:
            if offset + 8 + bin_length > len(data):
                raise _fail("the GLB's binary chunk runs past the end of the file")
            binary = data[offset + 8 : offset + 8 + bin_length]
    return json_chunk, binary


def _count(gltf: dict[str, Any], key: str) -> int:
    value = gltf.get(key, [])
    if not isinstance(value, list):
        raise _fail(f"the glTF member {key!r} must be an array")
    return len(value)


def _check_counts(gltf: dict[str, Any], limits: AvatarLimits) -> None:
    for key, limit in (("nodes", limits.max_nodes), ("accessors", limits.max_accessors)):
        n = _count(gltf, key)
        if n > limit:
            raise _fail(f"the avatar has {n} {key}, more than the limit of {limit}", limit=limit)
    joints = 0
    for skin in gltf.get("skins", []):
        joints += len(skin.get("joints", [])) if isinstance(skin, dict) else 0
    if joints > limits.max_joints:
        raise _fail(
            f"the avatar's skins have {joints} joints, more than the limit of {limits.max_joints}",
            limit=limits.max_joints,
        )
    accessors = gltf.get("accessors", [])
    vertices = 0
    for mesh in gltf.get("meshes", []):
        for primitive in mesh.get("primitives", []) if isinstance(mesh, dict) else []:
            index = primitive.get("attributes", {}).get("POSITION")
            if isinstance(index, int) and 0 <= index < len(accessors):
                count = accessors[index].get("count", 0)
                vertices += count if isinstance(count, int) else 0
    if vertices > limits.max_vertices:
        raise _fail(
            f"the avatar's meshes have {vertices} vertices, more than the limit of "
            f"{limits.max_vertices}",
            limit=limits.max_vertices,
        )
    for i, buffer in enumerate(gltf.get("buffers", [])):
        if not isinstance(buffer, dict) or "uri" in buffer or i > 0:
            raise _fail(
                f"buffer {i} is not the GLB's binary chunk; a .vrm must carry all its data "
                "in its one binary chunk (no external or data URIs)"
            )


def read_vrm(data: bytes, limits: AvatarLimits) -> VrmDocument:
    """The checked document of an uploaded .vrm; AvatarError (422) when it is unusable."""
    json_chunk, binary = _chunks(data, limits)
    try:
        gltf = json.loads(json_chunk.rstrip(b" \x00"))
    except (json.JSONDecodeError, UnicodeDecodeError, RecursionError) as error:
        raise _fail(f"the glTF JSON chunk is not valid JSON: {error}") from None
    if not isinstance(gltf, dict):
        raise _fail("the glTF JSON must be an object")
    _check_counts(gltf, limits)
    extensions = gltf.get("extensions") or {}
    if not isinstance(extensions, dict):
        raise _fail("the glTF member 'extensions' must be an object")
    if VRM_EXTENSION not in extensions:
        if VRM0_EXTENSION in extensions:
            raise _fail(
                "the avatar is VRM 0.x (root extension 'VRM'); this service takes VRM 1.0 "
                "(root extension 'VRMC_vrm'). Convert it first, e.g. import it in UniVRM "
                "0.104+ or the VRM Add-on for Blender and export as VRM 1.0.",
                found_version="0.x",
                supported_versions=["1.0"],
            )
        raise _fail(
            "the glTF has no VRMC_vrm extension, so it is not a VRM 1.0 avatar; export it "
            "as VRM 1.0 (a humanoid with VRMC_vrm.humanoid.humanBones)",
            supported_versions=["1.0"],
        )
    vrm = extensions[VRM_EXTENSION]
    spec = vrm.get("specVersion") if isinstance(vrm, dict) else None
    if not isinstance(spec, str) or not spec.startswith("1."):
        raise _fail(
            f"VRMC_vrm.specVersion is {spec!r}; this service reads VRM 1.x",
            supported_versions=["1.0"],
        )
    return VrmDocument(gltf, binary)
