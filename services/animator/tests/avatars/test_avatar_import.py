"""Reading uploaded VRM 1.0 avatars: the fitted skeleton, scaled gesture space, and every kind
of unusable file refused with a 422 that names the problem."""

from __future__ import annotations

import json
import struct
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.character.avatar import build_avatar
from animator.character.character import load_character
from animator.character.vrm_document import AvatarError, AvatarLimits
from animator.export.vrm import encode_vrm
from gesture_schemas.enums import Distance
from service_common.problems import problem_kind

LIMITS = AvatarLimits()


def glb(document: dict[str, Any], binary: bytes = b"") -> bytes:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    if binary:
        binary += b"\0" * (-len(binary) % 4)
        body += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def split(data: bytes) -> tuple[dict[str, Any], bytes]:
    n, _ = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20 : 20 + n])
    rest = data[20 + n :]
    return doc, rest[8:] if rest else b""


def test_our_own_vrm_round_trips_to_our_skeleton() -> None:
    avatar = build_avatar(encode_vrm("default", "1"), "mine", LIMITS)
    ours = load_character("default").skeleton
    assert np.allclose(avatar.character.skeleton.offsets_m, ours.offsets_m, atol=1e-6)
    assert avatar.present_bones == ours.joint_names
    assert avatar.height_scale == pytest.approx(1.0)


def test_a_short_long_armed_avatar_without_fingers_or_neck_is_fitted(
    make_vrm: Callable[..., bytes],
) -> None:
    data = make_vrm(height_m=1.5, arm_factor=1.3, fingers=False, neck=False, rest_rotations=True)
    avatar = build_avatar(data, "short", LIMITS)
    c, base = avatar.character, load_character("default")
    sk = c.skeleton
    assert avatar.height_scale < 0.9 and avatar.arm_scale > 1.05
    assert not any("Index" in b or "Thumb" in b for b in avatar.present_bones)
    assert "neck" not in avatar.present_bones and "chest" in avatar.present_bones
    # the missing neck sits on the head (zero offset), the head where the avatar has it
    assert np.linalg.norm(sk.offsets_m[sk.joint_index("head")]) == pytest.approx(0.0)
    head_y = 0.87 * 1.5  # make_vrm's head height
    assert sk.rest_positions_w[sk.joint_index("head"), 2] == pytest.approx(head_y, abs=1e-6)
    # arm lengths are the avatar's: upper arm 0.17*1.3*1.5 m, forearm 0.15*1.3*1.5 m
    assert np.linalg.norm(sk.offsets_m[sk.joint_index("leftLowerArm")]) == pytest.approx(
        0.17 * 1.3 * 1.5, abs=1e-6
    )
    assert np.linalg.norm(sk.offsets_m[sk.joint_index("rightHand")]) == pytest.approx(
        0.15 * 1.3 * 1.5, abs=1e-6
    )
    # the same DOFs and limits, 89 in all
    assert sk.dof_count == 89
    assert np.array_equal(c.dof_limits_rad, base.dof_limits_rad)
    # gesture-space distances scale with the body
    s = avatar.height_scale
    assert c.space.distance_m[Distance.NORMAL] == pytest.approx(
        base.space.distance_m[Distance.NORMAL] * s
    )


def test_limits_are_checked_before_any_buffer_is_decoded(make_vrm: Callable[..., bytes]) -> None:
    doc, binary = split(make_vrm())
    # claims of a million vertices with no data behind them: refused on the counts alone
    doc["accessors"][0]["count"] = 2_000_000
    with pytest.raises(AvatarError, match="2000000 vertices, more than the limit of 1000000"):
        build_avatar(glb(doc, binary), "big", LIMITS)
    doc, binary = split(make_vrm())
    doc["skins"][0]["joints"] = list(range(2000))
    with pytest.raises(AvatarError, match="2000 joints"):
        build_avatar(glb(doc, binary), "joints", LIMITS)
    doc["accessors"] = doc["accessors"] * 3000
    with pytest.raises(AvatarError, match="accessors, more than the limit"):
        build_avatar(glb(doc, binary), "acc", LIMITS)
    with pytest.raises(AvatarError, match="more than the limit of 1000 bytes"):
        build_avatar(make_vrm(), "size", AvatarLimits(max_bytes=1000))


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda d: d.__setitem__("extensions", {}), "no VRMC_vrm extension"),
        (lambda d: d.__setitem__("extensions", {"VRM": {"meta": {}}}), "VRM 0.x"),
        (lambda d: d["extensions"]["VRMC_vrm"].__setitem__("specVersion", "0.0"), "1.x"),
        (lambda d: d["buffers"][0].__setitem__("uri", "http://x/y.bin"), "binary chunk"),
    ],
)
def test_files_that_are_not_vrm_1_are_refused_with_a_reason(
    make_vrm: Callable[..., bytes], mutate: Callable[[dict[str, Any]], None], message: str
) -> None:
    doc, binary = split(make_vrm())
    mutate(doc)
    with pytest.raises(AvatarError, match=message):
        build_avatar(glb(doc, binary), "bad", LIMITS)


def test_not_a_gltf_is_refused() -> None:
    with pytest.raises(AvatarError, match="not a binary glTF"):
        build_avatar(b"PK\x03\x04" + b"\0" * 100, "zip", LIMITS)
    with pytest.raises(AvatarError, match="not valid JSON"):
        data = glb({"asset": {"version": "2.0"}})
        build_avatar(data.replace(b'"asset"', b'{asset"'), "json", LIMITS)


def test_missing_required_bones_are_named(make_vrm: Callable[..., bytes]) -> None:
    data = make_vrm(drop_bones=("leftLowerArm", "spine"))
    doc, _ = split(data)
    with pytest.raises(AvatarError) as caught:
        build_avatar(data, "armless", LIMITS)
    assert problem_kind(caught.value, ANIMATOR_PROBLEMS).status == 422
    assert caught.value.extensions["missing_bones"] == ["spine", "leftLowerArm"]
    assert "spine, leftLowerArm" in caught.value.detail
    assert doc  # the file itself was a fine glTF


def test_a_model_facing_minus_z_is_refused(make_vrm: Callable[..., bytes]) -> None:
    doc, binary = split(make_vrm())
    doc["nodes"][0]["rotation"] = [0.0, 1.0, 0.0, 0.0]  # half a turn about Y: faces -Z
    with pytest.raises(AvatarError, match="T-pose facing \\+Z"):
        build_avatar(glb(doc, binary), "turned", LIMITS)
