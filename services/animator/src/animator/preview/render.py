"""Render frames of a clip: the skinned body seen from the front, lit softly, on a floor.

`View.camera` "body" frames the whole character from a fixed point; "face" is a close-up that
follows the head (translation only), for the lip-sync and the brows. The head's morph targets
are applied at their weights before skinning, as a glTF viewer does.

World frame is the internal one (Z up, the character faces +X). The camera stands on the +X
side looking back along -X, so the character faces it; pyrender cameras look along their local
-Z with +Y up, hence the camera's axes below are (x, y, z) = (world +Y, world +Z, world +X),
and the character's left hand appears on the right of the image, as when facing a person.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from animator.character.mannequin import body_mesh_for
from animator.character.mesh import face_morph_targets
from animator.character.skinning import skin_vertices
from animator.motion.sampled import SampledMotion
from animator.preview.osmesa import offscreen_renderer
from animator.quaternion import FloatArray
from service_common.cancellation import raise_if_cancelled

_CAMERA_FROM_WORLD_AXES = np.array(
    [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ]
)
"""Columns: the camera's x, y, z axes in world coordinates (right = +Y, up = +Z, back = +X)."""


@dataclass(frozen=True)
class View:
    """Image size and camera placement."""

    width_px: int = 480
    height_px: int = 360
    yfov_deg: float = 32.0
    distance_m: float = 3.4
    """Camera distance in front of the character's mean root position."""
    target_height_m: float = 0.92
    """Height of the point the camera looks at."""
    camera_height_m: float = 1.15
    floor_color: tuple[float, float, float] = (0.62, 0.62, 0.60)
    background: tuple[float, float, float] = (0.93, 0.94, 0.96)
    batch_frames: int = 64
    """Frames skinned per numpy batch (bounds memory)."""
    camera: Literal["body", "face"] = "body"
    face_distance_m: float = 0.62
    """Close-up: camera distance in front of the head."""
    face_yfov_deg: float = 26.0
    face_above_head_joint_m: float = 0.075
    """Close-up: height of the point looked at above the head joint (about the eyes' level)."""


def _look_at_pose(eye: FloatArray, target: FloatArray) -> FloatArray:
    """(4, 4) camera-to-world pose looking from `eye` at `target`, world +Z up."""
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(np.array([0.0, 0.0, 1.0]), back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, up, back, eye
    return pose


def render_frames(
    motion: SampledMotion, frame_indices: NDArray[np.int64], view: View | None = None
) -> NDArray[np.uint8]:
    """RGB images of the given frames. frame_indices: (N,) -> (N, H, W, 3) uint8."""
    view = view or View()
    frames = np.asarray(frame_indices, dtype=np.int64)
    if frames.size and (frames.min() < 0 or frames.max() >= motion.frame_count):
        raise IndexError(
            f"frame indices must lie in [0, {motion.frame_count - 1}], got "
            f"{frames.min()}..{frames.max()}"
        )
    out = np.empty((len(frames), view.height_px, view.width_px, 3), dtype=np.uint8)
    if len(frames) == 0:
        return out
    mesh = body_mesh_for(motion.skeleton)
    skeleton = motion.skeleton
    centre = motion.root_position_w[:, :2].mean(axis=0)
    with offscreen_renderer(view.width_px, view.height_px) as renderer:
        import pyrender  # only now: offscreen_renderer has selected the OSMesa platform

        scene = pyrender.Scene(bg_color=(*view.background, 1.0), ambient_light=(0.28, 0.28, 0.30))
        target = np.array([centre[0], centre[1], view.target_height_m])
        eye = np.array([centre[0] + view.distance_m, centre[1], view.camera_height_m])
        close_up = view.camera == "face"
        camera = pyrender.PerspectiveCamera(
            yfov=np.radians(view.face_yfov_deg if close_up else view.yfov_deg),
            aspectRatio=view.width_px / view.height_px,
        )
        camera_node = scene.add(camera, pose=_look_at_pose(eye, target))
        head = skeleton.joint_index("head")
        # Soft key light from front-left above, a fill from front-right, a rim from behind.
        for direction, intensity in (
            ((1.0, 0.6, 1.4), 2.6),
            ((1.0, -0.9, 0.5), 1.2),
            ((-1.0, 0.2, 0.8), 0.8),
        ):
            d = np.asarray(direction)
            scene.add(
                pyrender.DirectionalLight(color=np.ones(3), intensity=intensity),
                pose=_look_at_pose(target + d, target),
            )
        floor = pyrender.Mesh(
            [
                pyrender.Primitive(
                    positions=np.array(
                        [[-4.0, -4.0, 0.0], [4.0, -4.0, 0.0], [4.0, 4.0, 0.0], [-4.0, 4.0, 0.0]]
                    )
                    + np.array([centre[0], centre[1], 0.0]),
                    normals=np.tile([0.0, 0.0, 1.0], (4, 1)),
                    indices=np.array([[0, 1, 2], [0, 2, 3]]),
                    material=pyrender.MetallicRoughnessMaterial(
                        baseColorFactor=(*view.floor_color, 1.0),
                        metallicFactor=0.0,
                        roughnessFactor=1.0,
                    ),
                )
            ]
        )
        scene.add(floor)
        material = pyrender.MetallicRoughnessMaterial(
            baseColorFactor=(1.0, 1.0, 1.0, 1.0), metallicFactor=0.0, roughnessFactor=0.75
        )
        body_node = None
        for start in range(0, len(frames), view.batch_frames):
            batch = frames[start : start + view.batch_frames]
            positions, rotations = skeleton.forward_kinematics(
                motion.local_rotations[batch], motion.root_position_w[batch]
            )
            rest = None
            if motion.face is not None:
                targets = face_morph_targets()
                rest = np.repeat(mesh.vertices_m[None], len(batch), axis=0)
                rest[:, targets.vertex_indices] += targets.offsets_at(motion.face.weights[batch])
            vertices, normals = skin_vertices(mesh, skeleton, positions, rotations, rest)
            for i in range(len(batch)):
                raise_if_cancelled()  # a frame takes milliseconds: stop soon after the client left
                if close_up:
                    look = positions[i, head] + np.array([0.0, 0.0, view.face_above_head_joint_m])
                    eye_i = look + np.array([view.face_distance_m, 0.0, 0.0])
                    scene.set_pose(camera_node, _look_at_pose(eye_i, look))
                primitive = pyrender.Primitive(
                    positions=vertices[i].astype(np.float32),
                    normals=normals[i].astype(np.float32),
                    color_0=mesh.colors.astype(np.float32),
                    indices=mesh.faces,
                    material=material,
                )
                if body_node is not None:
                    scene.remove_node(body_node)
                body_node = scene.add(pyrender.Mesh([primitive]))
                color, _ = renderer.render(scene)
                out[start + i] = color[..., :3]
    return out
