"""The .glb: clean for the Khronos validator, and a glTF reader's pose equals ours.

The reader side (node transforms, animation sampling, skinning) is written here from the glTF
2.0 specification with pygltflib for parsing, not with the exporter's code.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pygltflib
import pytest

from animator import quaternion as quat
from animator.character.mesh import body_mesh
from animator.character.skeleton import load_skeleton
from animator.character.skinning import skin_vertices
from animator.export.gltf import GltfExportError, encode_glb
from animator.frames import vectors_to_y_up
from animator.motion.sampled import SampledMotion
from gesture_tools.synthetic.motion import demo_motion

_NUMPY_OF_COMPONENT = {
    pygltflib.FLOAT: np.float32,
    pygltflib.UNSIGNED_BYTE: np.uint8,
    pygltflib.UNSIGNED_SHORT: np.uint16,
    pygltflib.UNSIGNED_INT: np.uint32,
}
_WIDTH = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def _accessor(gltf: pygltflib.GLTF2, index: int) -> np.ndarray[Any, Any]:
    accessor = gltf.accessors[index]
    view = gltf.bufferViews[accessor.bufferView]
    data = gltf.binary_blob()
    start = (view.byteOffset or 0) + (accessor.byteOffset or 0)
    dtype = _NUMPY_OF_COMPONENT[accessor.componentType]
    width = _WIDTH[accessor.type]
    count = accessor.count * width
    flat = np.frombuffer(data, dtype=dtype, count=count, offset=start)
    return flat.reshape(accessor.count, width) if width > 1 else flat


def _xyzw_matrix(q: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    x, y, z, w = np.moveaxis(q.astype(np.float64), -1, 0)
    return np.stack(
        (
            np.stack((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)), -1),
            np.stack((2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)), -1),
            np.stack((2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)), -1),
        ),
        -2,
    )


def _global_transforms(gltf: pygltflib.GLTF2, frame: int) -> dict[int, np.ndarray[Any, Any]]:
    """4x4 world matrix of every node at an animation key frame (glTF 2.0 §3.5.3, §3.11)."""
    animation = gltf.animations[0]
    rotation: dict[int, np.ndarray[Any, Any]] = {}
    translation: dict[int, np.ndarray[Any, Any]] = {}
    for channel in animation.channels:
        output = _accessor(gltf, animation.samplers[channel.sampler].output)[frame]
        if channel.target.path == "rotation":
            rotation[channel.target.node] = output
        else:
            translation[channel.target.node] = output
    world: dict[int, np.ndarray[Any, Any]] = {}

    def visit(index: int, parent: np.ndarray[Any, Any]) -> None:
        node = gltf.nodes[index]
        local = np.eye(4)
        t = translation.get(index, node.translation or [0.0, 0.0, 0.0])
        r = rotation.get(index, node.rotation or [0.0, 0.0, 0.0, 1.0])
        local[:3, :3] = _xyzw_matrix(np.asarray(r))
        local[:3, 3] = t
        world[index] = parent @ local
        for child in node.children or []:
            visit(child, world[index])

    for root in gltf.scenes[gltf.scene].nodes:
        visit(root, np.eye(4))
    return world


@pytest.fixture(scope="module")
def glb(motion: SampledMotion) -> bytes:
    return encode_glb(motion)


@pytest.fixture(scope="module")
def parsed(glb: bytes) -> pygltflib.GLTF2:
    return pygltflib.GLTF2.load_from_bytes(glb)


def test_validator_reports_no_errors_or_warnings(
    glb: bytes,
    gltf_validator: Callable[[bytes], dict[str, Any]],
    validator_problems: Callable[[dict[str, Any]], list[dict[str, Any]]],
) -> None:
    report = gltf_validator(glb)
    assert report["issues"]["numErrors"] == 0, validator_problems(report)
    assert report["issues"]["numWarnings"] == 0, validator_problems(report)
    assert report["info"]["hasSkins"] and report["info"]["animationCount"] == 1


def test_single_frame_and_odd_fps_clips_are_valid(
    gltf_validator: Callable[[bytes], dict[str, Any]],
    validator_problems: Callable[[dict[str, Any]], list[dict[str, Any]]],
) -> None:
    for duration_s, fps in ((0.0, 30), (1.0, 7), (0.5, 120)):
        report = gltf_validator(encode_glb(demo_motion(duration_s, fps, seed=3)))
        assert validator_problems(report) == [], (duration_s, fps)


def test_document_names_scene_generator_and_vrm_joints(parsed: pygltflib.GLTF2) -> None:
    skeleton = load_skeleton()
    assert parsed.asset.version == "2.0"
    assert parsed.asset.generator and parsed.asset.generator.startswith("animator")
    assert parsed.scenes[parsed.scene].name
    skin = parsed.skins[0]
    assert [parsed.nodes[i].name for i in skin.joints] == list(skeleton.joint_names)
    for joint in skeleton.joints:
        children = parsed.nodes[skin.joints[joint.index]].children or []
        expected = [j.index for j in skeleton.joints if j.parent == joint.index]
        assert children == expected


def test_bind_pose_is_the_t_pose(parsed: pygltflib.GLTF2) -> None:
    skeleton = load_skeleton()
    skin = parsed.skins[0]
    inverse_bind = _accessor(parsed, skin.inverseBindMatrices).reshape(-1, 4, 4).transpose(0, 2, 1)
    # Without animation the nodes' own transforms are the rest pose; IBM · world = identity.
    world: dict[int, np.ndarray[Any, Any]] = {}
    for joint in skeleton.joints:
        local = np.eye(4)
        local[:3, 3] = parsed.nodes[joint.index].translation
        assert parsed.nodes[joint.index].rotation is None
        world[joint.index] = local if joint.parent < 0 else world[joint.parent] @ local
        np.testing.assert_allclose(
            inverse_bind[joint.index] @ world[joint.index], np.eye(4), atol=1e-6
        )
    np.testing.assert_allclose(
        np.array([world[j.index][:3, 3] for j in skeleton.joints]),
        vectors_to_y_up(skeleton.rest_positions_w),
        atol=1e-6,
    )


def test_animation_times_and_channels(parsed: pygltflib.GLTF2, motion: SampledMotion) -> None:
    animation = parsed.animations[0]
    paths = [(c.target.node, c.target.path) for c in animation.channels]
    joints = len(motion.skeleton.joints)
    assert sorted(p for p in paths if p[1] == "rotation") == [
        (j, "rotation") for j in range(joints)
    ]
    assert (0, "translation") in paths
    for sampler in animation.samplers:
        assert sampler.interpolation == "LINEAR"
        times = _accessor(parsed, sampler.input)
        np.testing.assert_allclose(times, np.arange(motion.frame_count) / motion.fps, rtol=1e-6)
        accessor = parsed.accessors[sampler.input]
        assert accessor.min == [float(times.min())] and accessor.max == [float(times.max())]
    for channel in animation.channels:
        if channel.target.path == "rotation":
            q = _accessor(parsed, animation.samplers[channel.sampler].output).astype(np.float64)
            np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)
            # Consecutive keys on one hemisphere, so LINEAR interpolation takes the short way.
            assert np.all(np.sum(q[1:] * q[:-1], axis=1) >= 0)


@pytest.mark.parametrize("frame", [0, 17, 45, 60])
def test_reader_joint_positions_match_our_forward_kinematics(
    parsed: pygltflib.GLTF2, motion: SampledMotion, frame: int
) -> None:
    world = _global_transforms(parsed, frame)
    ours = vectors_to_y_up(motion.world_positions()[frame])
    theirs = np.array([world[j][:3, 3] for j in range(len(motion.skeleton.joints))])
    np.testing.assert_allclose(theirs, ours, atol=1e-5)


def test_reader_skinning_matches_our_skinning(
    parsed: pygltflib.GLTF2, motion: SampledMotion
) -> None:
    """Vertex = Σ w · (global(joint) · inverseBind(joint)) · v, glTF 2.0 §3.7.3.3."""
    frame = 33
    primitive = parsed.meshes[0].primitives[0]
    v = _accessor(parsed, primitive.attributes.POSITION).astype(np.float64)
    joints = _accessor(parsed, primitive.attributes.JOINTS_0).astype(np.int64)
    weights = _accessor(parsed, primitive.attributes.WEIGHTS_0).astype(np.float64)
    skin = parsed.skins[0]
    inverse_bind = _accessor(parsed, skin.inverseBindMatrices).reshape(-1, 4, 4).transpose(0, 2, 1)
    world = _global_transforms(parsed, frame)
    joint_matrices = np.array([world[n] @ inverse_bind[i] for i, n in enumerate(skin.joints)])
    skinning = np.einsum("vk,vkab->vab", weights, joint_matrices[joints])
    theirs = np.einsum("vab,vb->va", skinning[:, :3, :3], v) + skinning[:, :3, 3]
    positions, rotations = motion.skeleton.forward_kinematics(
        motion.local_rotations[frame], motion.root_position_w[frame]
    )
    ours, _ = skin_vertices(body_mesh(), motion.skeleton, positions, rotations)
    np.testing.assert_allclose(theirs, vectors_to_y_up(ours), atol=2e-5)


def test_mesh_attributes_are_normalized(parsed: pygltflib.GLTF2) -> None:
    primitive = parsed.meshes[0].primitives[0]
    normals = _accessor(parsed, primitive.attributes.NORMAL).astype(np.float64)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    weights = _accessor(parsed, primitive.attributes.WEIGHTS_0).astype(np.float64)
    np.testing.assert_allclose(weights.sum(axis=1), 1.0, atol=1e-6)
    assert 5_000 <= parsed.accessors[primitive.attributes.POSITION].count <= 15_000


def _rest_motion() -> SampledMotion:
    skeleton = load_skeleton()
    local = np.tile(quat.IDENTITY, (1, len(skeleton.joints), 1))
    return SampledMotion(skeleton, 30, local, skeleton.rest_positions_w[:1])


def test_character_stands_up_facing_plus_z() -> None:
    gltf = pygltflib.GLTF2.load_from_bytes(encode_glb(_rest_motion()))
    names = [n.name for n in gltf.nodes]
    world = _global_transforms(gltf, 0)
    head, hips = world[names.index("head")][:3, 3], world[names.index("hips")][:3, 3]
    toe = world[names.index("leftFoot")] @ np.array([*vectors_to_y_up(np.array([0.17, 0, 0])), 1])
    ankle = world[names.index("leftFoot")][:3, 3]
    assert head[1] > hips[1] + 0.5  # Y up
    assert toe[2] > ankle[2] + 0.1  # toes point +Z: facing +Z
    assert world[names.index("leftHand")][0, 3] > 0.3  # left is +X


def test_encoding_is_deterministic(motion: SampledMotion) -> None:
    assert encode_glb(motion) == encode_glb(motion)


def test_quaternion_sign_does_not_change_the_pose(
    parsed: pygltflib.GLTF2, motion: SampledMotion
) -> None:
    flipped = SampledMotion(
        motion.skeleton, motion.fps, -motion.local_rotations, motion.root_position_w
    )
    other = pygltflib.GLTF2.load_from_bytes(encode_glb(flipped))
    a, b = _global_transforms(parsed, 20), _global_transforms(other, 20)
    for node in a:
        np.testing.assert_allclose(a[node], b[node], atol=1e-6)


def test_other_skeleton_is_rejected(motion: SampledMotion) -> None:
    import dataclasses

    skeleton = load_skeleton()
    joints = list(skeleton.joints)
    joints[4] = dataclasses.replace(joints[4], name="skull")
    other = dataclasses.replace(skeleton, joints=tuple(joints))
    bad = SampledMotion(other, motion.fps, motion.local_rotations, motion.root_position_w)
    with pytest.raises(GltfExportError, match="skeleton"):
        encode_glb(bad)


def test_root_rotation_is_world_orientation(motion: SampledMotion) -> None:
    """A quarter turn of the root about internal up turns the file's forward about glTF +Y."""
    skeleton = motion.skeleton
    local = np.tile(quat.IDENTITY, (1, len(skeleton.joints), 1))
    local[0, 0] = quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.pi / 2)
    turned = SampledMotion(skeleton, 30, local, skeleton.rest_positions_w[:1])
    gltf = pygltflib.GLTF2.load_from_bytes(encode_glb(turned))
    world = _global_transforms(gltf, 0)
    # Internal: facing +X turned left by 90° faces +Y; in glTF facing +Z turned faces +X.
    np.testing.assert_allclose(world[0][:3, :3] @ [0, 0, 1], [1, 0, 0], atol=1e-6)
