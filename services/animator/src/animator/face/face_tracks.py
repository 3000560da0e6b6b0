"""The face of a clip: per-frame weights of the head's morph targets (ARKit names).

mouth: coarticulated articulator tracks (`animator.face.coarticulation`) mapped onto the mouth
targets (`face_shapes.json`); brows: NOVA's eyebrow raises shaped into envelopes; lids: NOVA's
blinks. The face is kinematic in every mode: a dynamic clip gets the same weights, on top of
its simulated body.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from animator.face.coarticulation import articulator_tracks, build_segments
from animator.face.coarticulation_data import coarticulation_tables
from animator.face.envelopes import blink_curve, brow_raise_curve
from animator.face.face_shapes import FaceShapes, face_shapes
from animator.face.segments import FaceScript
from animator.quaternion import FloatArray


@dataclass(frozen=True)
class FaceTracks:
    """Morph-target weights at the clip's frames."""

    target_names: tuple[str, ...]
    weights: FloatArray = field(repr=False)
    """(T, K) in [0, 1], column k drives `target_names[k]`."""
    parameter_names: tuple[str, ...] = ()
    articulators: FloatArray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    """(T, P) the coarticulated articulator tracks the mouth weights come from."""

    def __post_init__(self) -> None:
        if self.weights.ndim != 2 or self.weights.shape[1] != len(self.target_names):
            raise ValueError(
                f"weights must be (T, {len(self.target_names)}), got {self.weights.shape}"
            )
        if not np.all(np.isfinite(self.weights)):
            raise ValueError("face weights contain NaN or infinite values")

    @property
    def frame_count(self) -> int:
        return int(self.weights.shape[0])

    def weight(self, name: str) -> FloatArray:
        """(T,) the weights of one target."""
        return np.asarray(self.weights[:, self.target_names.index(name)], dtype=np.float64)


def mouth_weights(articulators: FloatArray, shapes: FaceShapes) -> FloatArray:
    """(T, P) articulator tracks -> (T, K) weights; only the mouth columns are non-zero."""
    parameters = coarticulation_tables().parameters
    out = np.zeros((articulators.shape[0], len(shapes.targets)))
    for name, terms in shapes.mouth.items():
        column = out[:, shapes.index(name)]
        for term in terms:
            value = term[0] * articulators[:, parameters.index(term[1])]
            if len(term) == 3:
                value = value * articulators[:, parameters.index(term[2])]
            column += value
    return np.clip(out, 0.0, 1.0)


def face_tracks(face: FaceScript, fps: int, frame_count: int) -> FaceTracks:
    """The weights of every morph target at frames k / fps, k < frame_count."""
    shapes = face_shapes()
    tables = coarticulation_tables()
    times_s = np.arange(frame_count, dtype=np.float64) / fps
    duration_s = (frame_count - 1) / fps
    articulators = articulator_tracks(build_segments(face.phoneme_columns, duration_s), times_s)
    weights = mouth_weights(articulators, shapes)
    if face.brow_raises:
        raise_curve = brow_raise_curve(times_s, face.brow_raises)
        for name, gain in shapes.brow_raise.items():
            weights[:, shapes.index(name)] = np.maximum(
                weights[:, shapes.index(name)], gain * raise_curve
            )
    if face.blinks:
        closure = blink_curve(times_s, face.blinks, shapes.blink)
        for name in shapes.blink.targets:
            weights[:, shapes.index(name)] = np.maximum(weights[:, shapes.index(name)], closure)
    return FaceTracks(shapes.targets, np.clip(weights, 0.0, 1.0), tables.parameters, articulators)
