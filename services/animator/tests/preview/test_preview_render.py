"""Offscreen previews: the character is upright, faces the camera, and the files decode."""

from __future__ import annotations

import ctypes.util
import io
import math
import subprocess
import tempfile
from typing import Any

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from animator import quaternion as quat
from animator.character.skeleton import load_skeleton
from animator.motion.sampled import Marker, SampledMotion
from animator.preview.contact_sheet import (
    LABEL_HEIGHT_PX,
    MAX_COLUMNS,
    PreviewError,
    encode_contact_sheet,
    sheet_tiles,
)
from animator.preview.render import View, render_frames
from animator.preview.video import encode_mp4
from gesture_tools.synthetic.motion import demo_motion

pytestmark = pytest.mark.skipif(
    ctypes.util.find_library("OSMesa") is None,
    reason="OSMesa is not installed (Debian package libosmesa6), so nothing can be rendered",
)

VIEW = View(width_px=320, height_px=240)


def _pose(**angles_deg: tuple[str, float]) -> SampledMotion:
    """One frame: each keyword is joint=(axis, degrees) of a local rotation."""
    skeleton = load_skeleton()
    local = np.tile(quat.IDENTITY, (1, len(skeleton.joints), 1))
    for joint, (axis, degrees) in angles_deg.items():
        vector = {"x": [1.0, 0, 0], "y": [0, 1.0, 0], "z": [0, 0, 1.0]}[axis]
        local[0, skeleton.joint_index(joint)] = quat.from_axis_angle(
            np.array(vector), math.radians(degrees)
        )
    return SampledMotion(skeleton, 30, local, skeleton.rest_positions_w[:1])


def _mask(image: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """Pixels of the character: not the sky-blue-grey background nor the grey floor."""
    rgb = image.astype(np.int64)
    greyish = (np.max(rgb, axis=-1) - np.min(rgb, axis=-1)) < 12
    return np.asarray(~greyish)


def test_arms_at_side_is_upright_and_centred() -> None:
    image = render_frames(
        _pose(leftUpperArm=("x", -88), rightUpperArm=("x", 88)), np.array([0]), VIEW
    )[0]
    rows, cols = np.nonzero(_mask(image))
    height, width = rows.max() - rows.min(), cols.max() - cols.min()
    assert height > 2.5 * width  # a standing figure, not lying down
    assert abs((cols.max() + cols.min()) / 2 - VIEW.width_px / 2) < 0.05 * VIEW.width_px


def _eye_pixels(image: np.ndarray[Any, Any]) -> int:
    """Dark, colourless pixels: the eyes (hair is dark too, but brown)."""
    rgb = image.astype(np.int64)
    top, spread = rgb.max(axis=-1), rgb.max(axis=-1) - rgb.min(axis=-1)
    return int(np.sum((top < 110) & (spread < 25)))


def test_face_looks_at_the_camera() -> None:
    """The dark eyes show only when the head faces the camera."""
    face_view = View(
        width_px=240, height_px=240, distance_m=0.8, target_height_m=1.68, camera_height_m=1.68
    )
    front = render_frames(_pose(), np.array([0]), face_view)[0]
    back = render_frames(_pose(hips=("z", 180)), np.array([0]), face_view)[0]
    assert _eye_pixels(front) > 20
    assert _eye_pixels(back) == 0


def test_left_hand_appears_on_the_right_of_the_image() -> None:
    """Facing the camera, the character's left side is on the viewer's right."""
    image = render_frames(_pose(leftUpperArm=("x", -80)), np.array([0]), VIEW)[0]
    mask = _mask(image)
    below_shoulders = mask[VIEW.height_px // 3 :, :]
    left_half = below_shoulders[:, : VIEW.width_px // 2].sum()
    right_half = below_shoulders[:, VIEW.width_px // 2 :].sum()
    assert right_half > 1.2 * left_half  # the lowered left arm adds pixels on the right


def test_contact_sheet_has_a_labelled_tile_per_stroke_end() -> None:
    motion = demo_motion(3.0, 15, seed=2)
    tiles = sheet_tiles(motion)
    assert [t.label for t in tiles[1:-1]] == [m.label for m in motion.markers]
    image = Image.open(io.BytesIO(encode_contact_sheet(motion, VIEW)))
    assert image.format == "PNG"
    columns = min(MAX_COLUMNS, len(tiles))
    rows = math.ceil(len(tiles) / columns)
    assert image.size[0] % columns == 0 and image.size[1] % rows == 0
    tile_w, cell_h = image.size[0] // columns, image.size[1] // rows
    pixels = np.asarray(image.convert("RGB"))
    for i in range(len(tiles)):
        x, y = (i % columns) * tile_w, (i // columns) * cell_h
        label_strip = pixels[y + cell_h - LABEL_HEIGHT_PX : y + cell_h, x : x + tile_w]
        assert np.sum(np.max(label_strip, axis=-1) < 100) > 20, f"tile {i} has no label"


def test_marker_outside_the_clip_is_an_error() -> None:
    motion = demo_motion(1.0, 10, seed=0)
    late = SampledMotion(
        motion.skeleton,
        motion.fps,
        motion.local_rotations,
        motion.root_position_w,
        markers=(Marker(5.0, "Beat"),),
    )
    with pytest.raises(PreviewError, match="outside the clip"):
        sheet_tiles(late)


def test_mp4_decodes_to_every_frame() -> None:
    motion = demo_motion(1.0, 12, seed=5)
    data = encode_mp4(motion, View(width_px=160, height_px=128))
    assert data[4:8] == b"ftyp"
    with tempfile.NamedTemporaryFile(suffix=".mp4") as file:
        file.write(data)
        file.flush()
        decoded = subprocess.run(
            [
                imageio_ffmpeg.get_ffmpeg_exe(),
                "-v",
                "error",
                "-i",
                file.name,
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgb24",
                "-",
            ],
            capture_output=True,
            check=True,
        ).stdout
    frame_bytes = 160 * 128 * 3
    assert len(decoded) % frame_bytes == 0
    assert len(decoded) // frame_bytes == motion.frame_count
