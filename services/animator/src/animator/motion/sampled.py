"""A motion sampled at a frame rate: what realization produces and exporters consume."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from animator.character.skeleton import Skeleton
from animator.face.face_tracks import FaceTracks
from animator.quaternion import FloatArray


@dataclass(frozen=True)
class Marker:
    """A labelled instant of the clip, e.g. a stroke end (used for previews and reports)."""

    time_s: float
    label: str
    kind: str = "stroke-end"


@dataclass(frozen=True)
class SampledMotion:
    """Joint rotations and root translation at `fps` frames per second.

    Frame k is at time k / fps seconds. Rotations are local (relative to the parent joint, in the
    Z-up, +X-facing character frame of `animator.character.skeleton`), quaternions (w, x, y, z);
    the root's entry is its world orientation.
    """

    skeleton: Skeleton
    fps: int
    local_rotations: FloatArray = field(repr=False)
    """(T, J, 4) unit quaternions."""
    root_position_w: FloatArray = field(repr=False)
    """(T, 3) world position of the root joint (hips), metres."""
    markers: tuple[Marker, ...] = ()
    face: FaceTracks | None = None
    """Morph-target weights of the head at the same frames (None: a clip without a face)."""
    gaze_target_w: FloatArray | None = field(default=None, repr=False)
    """(T, 3) world point the eyes look at, metres, when the realizer knows it (else None)."""

    def __post_init__(self) -> None:
        t = self.local_rotations.shape[0]
        if self.face is not None and self.face.frame_count != t:
            raise ValueError(f"face weights have {self.face.frame_count} frames, the motion {t}")
        j = len(self.skeleton.joints)
        if self.local_rotations.shape != (t, j, 4):
            raise ValueError(
                f"local_rotations must be (T, {j}, 4), got {self.local_rotations.shape}"
            )
        if self.root_position_w.shape != (t, 3):
            raise ValueError(f"root_position_w must be ({t}, 3), got {self.root_position_w.shape}")
        if self.gaze_target_w is not None and self.gaze_target_w.shape != (t, 3):
            raise ValueError(f"gaze_target_w must be ({t}, 3), got {self.gaze_target_w.shape}")
        if self.fps < 1:
            raise ValueError(f"fps must be >= 1, got {self.fps}")
        if not (
            np.all(np.isfinite(self.local_rotations)) and np.all(np.isfinite(self.root_position_w))
        ):
            raise ValueError("motion contains NaN or infinite values")

    def with_face(self, face: FaceTracks | None) -> SampledMotion:
        """This motion with `face` at its frames. The body arrays were checked when this motion
        was built and are shared, not checked again (a scan of every rotation of the clip,
        which cost the face a tenth of its share of a kinematic clip)."""
        if face is not None and face.frame_count != self.frame_count:
            raise ValueError(
                f"face weights have {face.frame_count} frames, the motion {self.frame_count}"
            )
        copied = copy.copy(self)
        object.__setattr__(copied, "face", face)
        return copied

    @property
    def frame_count(self) -> int:
        return int(self.local_rotations.shape[0])

    @property
    def duration_s(self) -> float:
        """Time of the last frame in seconds."""
        return (self.frame_count - 1) / self.fps

    @property
    def times_s(self) -> FloatArray:
        """(T,) frame times in seconds."""
        return np.arange(self.frame_count, dtype=np.float64) / self.fps

    def world_positions(self) -> FloatArray:
        """(T, J, 3) world joint positions, metres."""
        positions, _ = self.skeleton.forward_kinematics(self.local_rotations, self.root_position_w)
        return positions
