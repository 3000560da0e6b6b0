"""Previews show the face: the close-up camera frames the head, and the morph targets change
what it sees (rendered offscreen with OSMesa, as the png and mp4 formats are)."""

from __future__ import annotations

import io

import numpy as np
from PIL import Image

from animator.character.skeleton import load_skeleton
from animator.export.clip_formats import encode_clip
from animator.face.face_shapes import face_shapes
from animator.face.face_tracks import FaceTracks
from animator.motion.sampled import SampledMotion
from animator.preview.render import View, render_frames
from gesture_schemas import ClipFormat


def _still(weights: np.ndarray) -> SampledMotion:
    skeleton = load_skeleton()
    t = len(weights)
    local = np.zeros((t, len(skeleton.joints), 4))
    local[..., 0] = 1.0
    root = np.tile(skeleton.rest_positions_w[0], (t, 1))
    return SampledMotion(skeleton, 30, local, root, (), FaceTracks(face_shapes().targets, weights))


def test_the_close_up_sees_the_mouth_open_and_the_lids_close() -> None:
    names = face_shapes().targets
    weights = np.zeros((3, len(names)))
    weights[1, names.index("jawOpen")] = 1.0
    weights[2, names.index("eyeBlinkLeft")] = weights[2, names.index("eyeBlinkRight")] = 1.0
    rest, jaw, blink = render_frames(
        _still(weights), np.arange(3), View(width_px=160, height_px=160, camera="face")
    ).astype(np.int64)

    def dark(image: np.ndarray) -> np.ndarray:  # the mouth's interior, the eyes, the brows
        return np.asarray(image.sum(axis=-1) < 300)

    # The head fills the close-up: most pixels differ from the background.
    background = np.array([0.93, 0.94, 0.96]) * 255
    assert (np.abs(rest - background).sum(axis=-1) > 30).mean() > 0.4
    mouth_rows, eye_rows = slice(95, 150), slice(60, 80)
    assert dark(jaw[mouth_rows]).sum() > dark(rest[mouth_rows]).sum() + 50  # an open mouth
    assert dark(rest[eye_rows]).sum() > 40  # the eyes, seen ...
    assert dark(blink[eye_rows]).sum() == 0  # ... and hidden by the lids
    # The body camera sees the whole character, the face as a few pixels.
    body = render_frames(_still(weights[:1]), np.arange(1), View(width_px=160, height_px=160))
    assert not np.array_equal(body[0], rest)


def test_png_preview_takes_the_face_camera() -> None:
    names = face_shapes().targets
    weights = np.zeros((2, len(names)))
    weights[1, names.index("jawOpen")] = 0.8
    motion = _still(weights)
    face = Image.open(io.BytesIO(encode_clip(motion, ClipFormat.PNG, camera="face")))
    body = Image.open(io.BytesIO(encode_clip(motion, ClipFormat.PNG)))
    assert face.size == body.size
    assert not np.array_equal(np.asarray(face), np.asarray(body))
