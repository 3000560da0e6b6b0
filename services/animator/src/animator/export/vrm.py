"""A shipped character as a VRM 1.0 avatar (.vrm): our skinned body with `VRMC_vrm`.

The document is the .glb writer's static part (nodes named with VRM humanoid bone names, the
T-pose as rest and bind pose, one skinned mesh; `animator.export.gltf`) plus the root extension
`VRMC_vrm` 1.0: `meta` (name, authors, license fields), `humanoid.humanBones` (every joint of the
skeleton), `lookAt` (expression type, the eyes' offset from the head: the body has no eye bones)
and `expressions`, bound to morph targets where the mesh has them (`morph_binds`).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from animator.export.glb_container import pack
from animator.export.gltf import static_document
from animator.frames import vectors_to_y_up
from animator.poses.gaze import EYE_OFFSET_HEAD_M

EXTENSION = "VRMC_vrm"
SPEC_VERSION = "1.0"
LICENSE_URL = "https://vrm.dev/licenses/1.0/"
"""The VRM Public License 1.0, which the meta's permission fields below fill in."""

RANGE_MAP = {"inputMaxValue": 90.0, "outputScale": 1.0}
"""LookAt range maps: yaw and pitch up to 90° map to expression weights 0-1."""


def vrm_meta(name: str, version: str) -> dict[str, Any]:
    """`VRMC_vrm.meta`: who made the avatar and what others may do with it."""
    return {
        "name": name,
        "version": version,
        "authors": ["animator (gesture workspace)"],
        "licenseUrl": LICENSE_URL,
        "avatarPermission": "everyone",
        "allowExcessivelyViolentUsage": False,
        "allowExcessivelySexualUsage": False,
        "commercialUsage": "corporation",
        "allowPoliticalOrReligiousUsage": False,
        "allowAntisocialOrHateUsage": False,
        "creditNotation": "unnecessary",
        "allowRedistribution": True,
        "modification": "allowModificationRedistribution",
    }


def encode_vrm(
    name: str,
    version: str,
    morph_binds: Mapping[str, Mapping[int, float]] | None = None,
) -> bytes:
    """The character body as .vrm bytes.

    morph_binds: VRM expression name -> {morph target index of the body mesh: weight} for the
    expressions the mesh can show (the face's ARKit targets through its VRM table); none
    without a face.
    """
    gltf, binary = static_document()
    document = copy.deepcopy(gltf)
    nodes = document["nodes"]
    bones = {node["name"]: {"node": i} for i, node in enumerate(nodes) if "mesh" not in node}
    expressions: dict[str, Any] = {"preset": {}, "custom": {}}
    body_node = next(i for i, n in enumerate(nodes) if n.get("mesh") == 0)
    for expression, binds in sorted((morph_binds or {}).items()):
        group = "preset" if expression in _PRESETS else "custom"
        expressions[group][expression] = {
            "morphTargetBinds": [
                {"node": body_node, "index": int(i), "weight": float(w)}
                for i, w in sorted(binds.items())
            ],
            "isBinary": False,
        }
    extension = {
        "specVersion": SPEC_VERSION,
        "meta": vrm_meta(name, version),
        "humanoid": {"humanBones": bones},
        "lookAt": {
            "type": "expression",
            "offsetFromHeadBone": [float(x) for x in vectors_to_y_up(EYE_OFFSET_HEAD_M)],
            "rangeMapHorizontalInner": RANGE_MAP,
            "rangeMapHorizontalOuter": RANGE_MAP,
            "rangeMapVerticalDown": RANGE_MAP,
            "rangeMapVerticalUp": RANGE_MAP,
        },
        "expressions": {k: v for k, v in expressions.items() if v},
    }
    document["extensionsUsed"] = [*document.get("extensionsUsed", []), EXTENSION]
    document["extensions"] = {**document.get("extensions", {}), EXTENSION: extension}
    document.pop("buffers", None)
    return pack(document, binary)


_PRESETS = frozenset(
    {
        "happy", "angry", "sad", "relaxed", "surprised",
        "aa", "ih", "ou", "ee", "oh",
        "blink", "blinkLeft", "blinkRight",
        "lookUp", "lookDown", "lookLeft", "lookRight",
        "neutral",
    }
)  # fmt: skip
