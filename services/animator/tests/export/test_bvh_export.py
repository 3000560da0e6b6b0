"""The .bvh: parsed by the independent `bvh` package, its forward kinematics (written here from
the BVH format: parent · translate(OFFSET) · rotations in channel order) reproduces our joints."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from bvh import Bvh

from animator import quaternion as quat
from animator.character.skeleton import load_skeleton
from animator.export.bvh import BvhExportError, encode_bvh, euler_zxy_deg
from animator.frames import vectors_to_y_up
from animator.motion.sampled import SampledMotion
from gesture_tools.synthetic.motion import demo_motion

_AXIS = {
    "X": np.array([1.0, 0.0, 0.0]),
    "Y": np.array([0.0, 1.0, 0.0]),
    "Z": np.array([0.0, 0.0, 1.0]),
}

BLENDER_FROM_BVH_DEFAULT = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
"""Blender's importer defaults axis_forward='-Z', axis_up='Y': file -Z -> Blender +Y (forward),
file +Y -> Blender +Z (up), and so file +X -> Blender +X."""


def _rotation(axis: str, angle_deg: float) -> np.ndarray[Any, Any]:
    a = np.radians(angle_deg)
    c, s = np.cos(a), np.sin(a)
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _bvh_world_positions(mocap: Bvh, frame: int) -> dict[str, np.ndarray[Any, Any]]:
    """World position of each joint and of each end site (`<joint>/end`) at a frame."""
    out: dict[str, np.ndarray[Any, Any]] = {}

    def visit(node: Any, parent: np.ndarray[Any, Any]) -> None:
        name = node.value[1]
        local = np.eye(4)
        local[:3, 3] = [float(x) for x in node["OFFSET"]]
        channels = mocap.joint_channels(name)
        values = mocap.frame_joint_channels(frame, name, channels)
        rotation = np.eye(3)
        for channel, value in zip(channels, values, strict=True):
            if channel.endswith("position"):
                local[:3, 3] += value * _AXIS[channel[0]]
            else:
                rotation = rotation @ _rotation(channel[0], value)
        local[:3, :3] = rotation
        world = parent @ local
        out[name] = world[:3, 3]
        for end in node.filter("End"):
            tip = np.array([*(float(x) for x in end["OFFSET"]), 1.0])
            out[name + "/end"] = (world @ tip)[:3]
        for child in node.filter("JOINT"):
            visit(child, world)

    visit(next(mocap.root.filter("ROOT")), np.eye(4))
    return out


@pytest.fixture(scope="module")
def mocap(motion: SampledMotion) -> Bvh:
    return Bvh(encode_bvh(motion).decode("ascii"))


def test_header_frames_and_channels(mocap: Bvh, motion: SampledMotion) -> None:
    skeleton = motion.skeleton
    assert sorted(mocap.get_joints_names()) == sorted(skeleton.joint_names)
    assert mocap.nframes == motion.frame_count == len(mocap.frames)
    assert mocap.frame_time == pytest.approx(1.0 / motion.fps)
    assert mocap.joint_channels("hips") == [
        "Xposition",
        "Yposition",
        "Zposition",
        "Zrotation",
        "Xrotation",
        "Yrotation",
    ]
    for name in skeleton.joint_names[1:]:
        assert mocap.joint_channels(name) == ["Zrotation", "Xrotation", "Yrotation"]
    for joint in skeleton.joints:
        parent = mocap.joint_parent(joint.name)
        assert (parent.name if parent is not None else None) == (
            skeleton.joints[joint.parent].name if joint.parent >= 0 else None
        )


@pytest.mark.parametrize("frame", [0, 13, 30, 60])
def test_parsed_forward_kinematics_matches_ours(
    mocap: Bvh, motion: SampledMotion, frame: int
) -> None:
    skeleton = motion.skeleton
    theirs = _bvh_world_positions(mocap, frame)
    positions, rotations = skeleton.forward_kinematics(
        motion.local_rotations[frame], motion.root_position_w[frame]
    )
    ours = vectors_to_y_up(positions)
    for joint in skeleton.joints:
        np.testing.assert_allclose(theirs[joint.name], ours[joint.index], atol=1e-3)
    tips = vectors_to_y_up(skeleton.tip_positions_w(positions, rotations))
    leaves = [j for j in skeleton.joints if j.tip_m is not None]
    for joint, tip in zip(leaves, tips, strict=True):
        np.testing.assert_allclose(theirs[joint.name + "/end"], tip, atol=1e-3)


def test_centimetres_scale_lengths_only(motion: SampledMotion) -> None:
    in_m = Bvh(encode_bvh(motion, unit="m").decode("ascii"))
    in_cm = Bvh(encode_bvh(motion, unit="cm").decode("ascii"))
    a, b = _bvh_world_positions(in_m, 21), _bvh_world_positions(in_cm, 21)
    for name in a:
        np.testing.assert_allclose(b[name] / 100.0, a[name], atol=1e-5)


def test_unknown_unit_is_rejected(motion: SampledMotion) -> None:
    with pytest.raises(BvhExportError, match="units: m, cm"):
        encode_bvh(motion, unit="mm")  # type: ignore[arg-type]


def test_euler_angles_rebuild_the_rotation() -> None:
    q = quat.normalize(np.random.default_rng(4).normal(size=(200, 4)))
    z, x, y = np.moveaxis(euler_zxy_deg(q), -1, 0)
    for i in range(len(q)):
        rebuilt = _rotation("Z", z[i]) @ _rotation("X", x[i]) @ _rotation("Y", y[i])
        np.testing.assert_allclose(rebuilt, quat.to_matrix(q[i]), atol=1e-9)


def test_blender_default_import_stands_upright_facing_front() -> None:
    """Rest pose through Blender's default axis conversion: head up (+Z), toes towards the
    front-view camera (-Y, as Blender's front view looks along +Y), left hand at +X."""
    skeleton = load_skeleton()
    rest = SampledMotion(
        skeleton,
        30,
        np.tile(quat.IDENTITY, (1, len(skeleton.joints), 1)),
        skeleton.rest_positions_w[:1],
    )
    world = _bvh_world_positions(Bvh(encode_bvh(rest).decode("ascii")), 0)
    blender = {name: BLENDER_FROM_BVH_DEFAULT @ p for name, p in world.items()}
    assert blender["head/end"][2] > blender["hips"][2] + 0.7
    assert blender["hips"][2] == pytest.approx(0.98)
    toe, ankle = blender["leftFoot/end"], blender["leftFoot"]
    assert toe[1] < ankle[1] - 0.1  # toes point to -Y: facing the front view
    assert blender["leftHand"][0] > 0.5 and blender["rightHand"][0] < -0.5


def test_angles_are_continuous_in_time() -> None:
    """A full turn of the root over the clip never jumps by ±360° between frames."""
    skeleton = load_skeleton()
    t = np.linspace(0.0, 1.0, 61)
    local = np.tile(quat.IDENTITY, (len(t), len(skeleton.joints), 1))
    local[:, 0] = quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), 2 * np.pi * t)
    spin = SampledMotion(skeleton, 60, local, np.tile(skeleton.rest_positions_w[0], (len(t), 1)))
    mocap = Bvh(encode_bvh(spin).decode("ascii"))
    yaw = np.array(mocap.frames_joint_channels("hips", ["Yrotation"]))[:, 0]
    assert np.max(np.abs(np.diff(yaw))) < 10.0
    assert yaw[-1] - yaw[0] == pytest.approx(360.0, abs=1e-3)


def test_encoding_is_deterministic() -> None:
    motion = demo_motion(0.5, 24, seed=11)
    assert encode_bvh(motion) == encode_bvh(motion)
