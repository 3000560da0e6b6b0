"""The .vrma and .vrm writers: structure per VRMC_vrm_animation / VRMC_vrm 1.0, the Khronos
validator, exact folding of bones an avatar lacks, determinism."""

from __future__ import annotations

import json
import struct
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from animator import quaternion as quat
from animator.character.character import load_character
from animator.export.humanoid_pose import humanoid_bones, normalized_rotations
from animator.export.vrm import encode_vrm
from animator.export.vrma import encode_vrma
from animator.face.vrm_expressions import vrm_expression_table
from animator.frames import vectors_to_y_up
from animator.motion.sampled import SampledMotion
from animator.planning import realize_kinematic
from gesture_tools.synthetic.scripts import dense_script

ALLOWED_INFOS = {"UNSUPPORTED_EXTENSION", "NODE_EMPTY"}
"""Validator messages allowed: VRM extensions are unknown to it; .vrma leaf bones carry nothing."""


def gltf_json(data: bytes) -> dict[str, Any]:
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert (magic, version, length) == (0x46546C67, 2, len(data))
    json_length, _ = struct.unpack_from("<II", data, 12)
    document: dict[str, Any] = json.loads(data[20 : 20 + json_length])
    return document


def assert_valid(report: dict[str, Any], extension: str) -> None:
    issues = report["issues"]
    assert issues["numErrors"] == 0 and issues["numWarnings"] == 0, issues["messages"][:5]
    codes = {m["code"] for m in issues["messages"]}
    assert codes <= ALLOWED_INFOS, codes
    unsupported = [m["message"] for m in issues["messages"] if m["code"] == "UNSUPPORTED_EXTENSION"]
    assert all(extension in m for m in unsupported)


@pytest.fixture(scope="module")
def clip() -> SampledMotion:
    return realize_kinematic(dense_script(8.0, 2, 4), load_character("default"), fps=30, seed=3)


def test_vrma_has_every_bone_in_t_pose_a_rotation_track_each_and_hips_translation(
    clip: SampledMotion,
) -> None:
    doc = gltf_json(encode_vrma(clip))
    ext = doc["extensions"]["VRMC_vrm_animation"]
    assert doc["extensionsUsed"] == ["VRMC_vrm_animation"]
    assert ext["specVersion"] == "1.0"
    bones = ext["humanoid"]["humanBones"]
    skeleton = clip.skeleton
    assert set(bones) == set(skeleton.joint_names)
    offsets = vectors_to_y_up(skeleton.offsets_m)
    for name, ref in bones.items():
        node = doc["nodes"][ref["node"]]
        assert node["name"] == name
        assert "rotation" not in node  # the rest pose is the T-pose: identity rotations
        assert node["translation"] == pytest.approx(offsets[skeleton.joint_index(name)].tolist())
    channels = doc["animations"][0]["channels"]
    rotated = {c["target"]["node"] for c in channels if c["target"]["path"] == "rotation"}
    assert {ref["node"] for ref in bones.values()} <= rotated
    moved = [c["target"]["node"] for c in channels if c["target"]["path"] == "translation"]
    assert moved == [bones["hips"]["node"]]
    look_at = ext["lookAt"]["node"]
    assert look_at in rotated and doc["nodes"][look_at]["name"] == "lookAt"


def test_vrma_and_vrm_pass_the_khronos_validator(
    clip: SampledMotion, gltf_validator: Callable[[bytes], dict[str, Any]]
) -> None:
    assert_valid(gltf_validator(encode_vrma(clip)), "VRMC_vrm_animation")
    assert_valid(gltf_validator(encode_vrm("default", "1.0")), "VRMC_vrm")


def test_vrm_meta_humanoid_and_look_at() -> None:
    doc = gltf_json(encode_vrm("JL", "0.1.0"))
    vrm = doc["extensions"]["VRMC_vrm"]
    assert vrm["specVersion"] == "1.0"
    meta = vrm["meta"]
    assert meta["name"] == "JL" and meta["authors"] and meta["licenseUrl"].startswith("https://")
    for field in ("avatarPermission", "commercialUsage", "creditNotation", "modification"):
        assert field in meta
    skeleton = load_character("default").skeleton
    bones = vrm["humanoid"]["humanBones"]
    assert set(bones) == set(skeleton.joint_names)
    assert all(doc["nodes"][b["node"]]["name"] == name for name, b in bones.items())
    assert vrm["lookAt"]["type"] == "expression"
    skin_joints = set(doc["skins"][0]["joints"])
    assert {b["node"] for b in bones.values()} == skin_joints


def test_the_same_motion_gives_the_same_bytes(clip: SampledMotion) -> None:
    assert encode_vrma(clip) == encode_vrma(clip)


def test_bones_an_avatar_lacks_are_folded_into_the_bone_below_exactly(
    clip: SampledMotion,
) -> None:
    # zero the offsets of chest, neck and shoulders, as a fitted avatar without them has
    skeleton = clip.skeleton
    written = [
        n
        for n in skeleton.joint_names
        if n not in ("chest", "neck", "leftShoulder", "rightShoulder")
    ]
    bones = humanoid_bones(skeleton, written)
    n = normalized_rotations(clip, bones)
    _, rotations_w = skeleton.forward_kinematics(clip.local_rotations, clip.root_position_w)
    # the world rotation of every written bone is the product of the normalized chain
    world = np.empty_like(n)
    for i, p in enumerate(bones.parents):
        world[:, i] = n[:, i] if p < 0 else quat.multiply(world[:, p], n[:, i])
    expected = rotations_w[:, bones.joint_indices]
    dots = np.abs(np.sum(world * expected, axis=-1))
    assert np.min(dots) > 1 - 1e-12


def test_vrm_expressions_bind_the_face_targets_per_the_table() -> None:
    doc = gltf_json(encode_vrm("JL", "0.1.0"))
    expressions = doc["extensions"]["VRMC_vrm"]["expressions"]
    body = next(i for i, n in enumerate(doc["nodes"]) if n.get("mesh") == 0)
    targets = doc["meshes"][0]["extras"]["targetNames"]
    table = vrm_expression_table()
    assert set(expressions["preset"]) == set(table.presets)
    assert set(expressions["custom"]) == set(table.custom) and "browInnerUp" in table.custom
    for group, binds_of in (("preset", table.presets), ("custom", None)):
        for name, e in expressions[group].items():
            binds = binds_of[name] if binds_of is not None else {name: 1.0}
            assert {targets[b["index"]]: b["weight"] for b in e["morphTargetBinds"]} == binds
            assert all(b["node"] == body for b in e["morphTargetBinds"])
            assert e["isBinary"] is False
            for kind in ("overrideBlink", "overrideLookAt", "overrideMouth"):
                assert e[kind] in ("none", "block", "blend")
    # procedural presets override nothing; emotions blend lip-sync out
    for name in ("aa", "ih", "ou", "ee", "oh", "blink", "blinkLeft", "blinkRight"):
        p = expressions["preset"][name]
        assert (p["overrideMouth"], p["overrideBlink"], p["overrideLookAt"]) == ("none",) * 3
    assert all(expressions["preset"][e]["overrideMouth"] == "blend" for e in ("happy", "sad"))
    assert "expressions" not in gltf_json(encode_vrm("JL", "0.1.0", ()))["extensions"]["VRMC_vrm"]
