"""A shipped character as a VRM 1.0 avatar (.vrm): our skinned body with `VRMC_vrm`.

The document is the .glb writer's static part (nodes named with VRM humanoid bone names, the
T-pose as rest and bind pose, one skinned mesh; `animator.export.gltf`) plus the root extension
`VRMC_vrm` 1.0: `meta` (name, authors, license fields), `humanoid.humanBones` (every joint of the
skeleton), `lookAt` (expression type, the eyes' offset from the head: the body has no eye bones)
and `expressions`: the face's morph targets (ARKit names, `mesh.extras.targetNames` of the body)
bound to VRM presets and brow customs by the face's table (`animator.face.vrm_expressions`),
each with `isBinary` false and its procedural overrides (`overrideMouth`, `overrideBlink`,
`overrideLookAt`). three-vrm's `expressionManager.setValue("aa", 1)` then sets the body
primitive's `jawOpen` influence to 0.8, and a `.vrma`'s expression tracks drive the mouth.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

from animator.export.glb_container import pack
from animator.export.gltf import static_document
from animator.face.vrm_expressions import VRM_PRESETS, ExpressionBinds, expression_binds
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


def vrm_expressions(expressions: Sequence[ExpressionBinds], body_node: int) -> dict[str, Any]:
    """`VRMC_vrm.expressions`: {"preset": {...}, "custom": {...}} (empty groups left out)."""
    groups: dict[str, dict[str, Any]] = {"preset": {}, "custom": {}}
    for e in sorted(expressions, key=lambda e: e.name):
        if e.preset and e.name not in VRM_PRESETS:
            raise ValueError(f"{e.name!r} is not a VRM 1.0 preset; presets: {VRM_PRESETS}")
        if not e.preset and e.name in VRM_PRESETS:
            raise ValueError(f"custom expression {e.name!r} has a preset's name")
        groups["preset" if e.preset else "custom"][e.name] = {
            "morphTargetBinds": [
                {"node": body_node, "index": int(i), "weight": float(w)} for i, w in e.morph_binds
            ],
            "isBinary": False,
            "overrideBlink": e.overrides.blink,
            "overrideLookAt": e.overrides.look_at,
            "overrideMouth": e.overrides.mouth,
        }
    return {k: v for k, v in groups.items() if v}


def encode_vrm(
    name: str,
    version: str,
    expressions: Sequence[ExpressionBinds] | None = None,
) -> bytes:
    """The character body as .vrm bytes.

    expressions: the VRM expressions of the body mesh; default: the face's table on the
    body's morph targets (`expression_binds`); `()` writes none.
    """
    gltf, binary = static_document()
    document = copy.deepcopy(gltf)
    nodes = document["nodes"]
    bones = {node["name"]: {"node": i} for i, node in enumerate(nodes) if "mesh" not in node}
    body_node = next(i for i, n in enumerate(nodes) if n.get("mesh") == 0)
    if expressions is None:
        target_names = document["meshes"][0].get("extras", {}).get("targetNames", [])
        expressions = expression_binds(target_names)
    extension: dict[str, Any] = {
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
    }
    groups = vrm_expressions(expressions, body_node)
    if groups:
        extension["expressions"] = groups
    document["extensionsUsed"] = [*document.get("extensionsUsed", []), EXTENSION]
    document["extensions"] = {**document.get("extensions", {}), EXTENSION: extension}
    document.pop("buffers", None)
    return pack(document, binary)
