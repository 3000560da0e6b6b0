"""What an onlooker sees of a clip, computed from joint positions only (the motion observer).

Input: world joint positions of a rendered clip, (T, J, 3) in metres, Z up, the character facing
+X with its left at +Y (DESIGN §5), and the joint names. Everything is measured relative to the
hips, in the frame `frame` names (`MOTION_FRAMES`, below), and heights are scaled by the
hips-to-shoulder height of the first frame so that a taller character does not look like
another speaker. A wrist is *active* when it is raised above the hips by more than ACTIVE_HEIGHT
of that height or reaches forward more than ACTIVE_FORWARD_M; a frame where neither is active is
a rest frame (hands hanging, clasped low or in pockets).

Features (`MOTION_FEATURES`, one value per clip):

    rest_share          share of rest frames
    height              mean scaled height of the active wrists (gesture space, up-down)
    forward_m           mean forward reach of the active wrists, m
    width_m             mean distance between the wrists when both are active, m (2H space)
    amplitude_m         RMS distance of the active wrists from their mean position, m
    both_share          share of active frames with both wrists active (handedness: 2H)
    left_bias           (left-only − right-only active frames) / active frames
    peaks_per_min       local maxima of the faster wrist's speed above PEAK_SPEED_M_S, per min
    speed_m_s           mean speed of the active wrists, m/s
    excursions_per_min  rest -> active transitions per minute (g-units as seen)
    excursion_s         mean length of an excursion, s (g-unit length as seen)
    rest_height         mean scaled wrist height in rest frames (clasped vs at side vs pockets)
    rest_width_m        mean distance between the wrists in rest frames, m
    rest_together_share share of rest frames with the wrists closer than HANDS_TOGETHER_M
                        (hands clasped)
    rest_apart_share    share of rest frames with the wrists farther apart than HANDS_APART_M
                        (hands hanging at the sides)

The frame. Gesture space is the speaker's, not the room's (McNeill's gesture space; the paper's
Table III locations are relative to the body), so by default ("body") the wrists are measured in
a frame that turns with the torso: origin at the hips, up = world up (heights unchanged),
left = the horizontal part of the rightShoulder -> leftShoulder vector, forward = left × up. The
animator turns §5.3's body rotations into pelvis, abdomen (spine) and chest yaw (§6.3.2,
`animator.planning.track_emission.emit_body_rotations`); the arms hang from the chest, and the
two shoulder (clavicle) joints are the chest's children, so their positions turn by exactly the
sum of the three (the turn the arms are carried through), whatever the clavicles themselves do.
The hips' own frame would miss the abdomen and chest parts; the upper arms' line would move with
every shrug. An unturned body gives the world-axis figures: the shoulder line of the default
character is along the world Y axis. "world" measures in world axes (forward = world +X, as
before issue 15's third round) and is kept so those figures stay reproducible. Speeds and
amplitudes are then those of the wrists in the body frame: the torso's own turn does not count
as wrist motion.

The two rest shares tell the rest poses apart, as §7.1's reviewers did ("others paid more
attention to rest pose"): a mean width over the rest frames mixes them (on the default
character the wrists are 0.09 m apart clasped, 0.32 m in the pockets, 0.47 m at the sides, so
more clasping and fewer pockets can leave the mean unchanged). `left_bias` is taken over all
active frames: over the one-hand frames only, a clip of 2H gestures scored ±1 from the few
frames where one wrist crossed the activity line before the other.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final, Literal

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

ACTIVE_HEIGHT: Final = 0.35
"""A wrist is active above hips + this share of the hips-to-shoulder height (ours)."""
ACTIVE_FORWARD_M: Final = 0.3
"""... or more than this far in front of the hips (ours)."""
HANDS_TOGETHER_M: Final = 0.2
"""Rest wrists closer than this are together (clasped; ours)."""
HANDS_APART_M: Final = 0.4
"""Rest wrists farther apart than this hang at the sides (ours)."""
PEAK_SPEED_M_S: Final = 0.5
"""A speed maximum counts as a movement peak above this wrist speed (ours)."""
MOTION_FEATURES: Final = (
    "rest_share",
    "height",
    "forward_m",
    "width_m",
    "amplitude_m",
    "both_share",
    "left_bias",
    "peaks_per_min",
    "speed_m_s",
    "excursions_per_min",
    "excursion_s",
    "rest_height",
    "rest_width_m",
    "rest_together_share",
    "rest_apart_share",
)


MotionFrame = Literal["body", "world"]
MOTION_FRAMES: Final[tuple[MotionFrame, ...]] = ("body", "world")
"""The frames the wrists can be measured in (module docstring); the first is the default."""


@dataclass(frozen=True)
class MotionFeatures:
    """One clip's features (module docstring), in `MOTION_FEATURES` order, shape (F,)."""

    values: tuple[float, ...]
    duration_s: float

    def as_array(self) -> FloatArray:
        return np.asarray(self.values, dtype=np.float64)

    @property
    def gesture_count(self) -> int:
        """1 when the clip leaves the rest pose at all, else 0 (such a clip can only be guessed)."""
        return int(self.values[0] < 1.0)


def _mean(values: FloatArray) -> float:
    return float(values.mean()) if values.size else 0.0


def wrists_from_hips(
    positions_w: FloatArray, joint_names: Sequence[str], frame: MotionFrame = "body"
) -> tuple[FloatArray, float]:
    """The (left, right) wrists relative to the hips in `frame`, (T, 2, 3) m as (forward, left,
    up), and the hips-to-shoulder height of the first frame, m (the height scale)."""
    index = {name: k for k, name in enumerate(joint_names)}
    hips = positions_w[:, index["hips"]]  # (T, 3)
    wrists = positions_w[:, [index["leftHand"], index["rightHand"]]] - hips[:, None, :]  # (T,2,3)
    scale = max(float(positions_w[0, index["leftUpperArm"], 2] - hips[0, 2]), 1e-3)
    if frame == "world":
        return wrists, scale
    if frame != "body":
        raise ValueError(f"frame must be one of {MOTION_FRAMES}, got {frame!r}")
    across = positions_w[:, index["leftShoulder"]] - positions_w[:, index["rightShoulder"]]
    left = across * np.array((1.0, 1.0, 0.0))  # (T, 3), horizontal
    left /= np.maximum(np.linalg.norm(left, axis=1, keepdims=True), 1e-9)
    forward = np.cross(left, np.array((0.0, 0.0, 1.0)))  # (T, 3): left × up
    wrists_b = np.stack(
        (
            np.einsum("tkc,tc->tk", wrists, forward),
            np.einsum("tkc,tc->tk", wrists, left),
            wrists[..., 2],
        ),
        axis=-1,
    )  # (T, 2, 3)
    return wrists_b, scale


def active_wrists(wrists: FloatArray, scale: float) -> npt.NDArray[np.bool_]:
    """(T, 2) whether each wrist of `wrists` (`wrists_from_hips`) is active (module docstring)."""
    active: npt.NDArray[np.bool_] = ((wrists[..., 2] / scale) > ACTIVE_HEIGHT) | (
        wrists[..., 0] > ACTIVE_FORWARD_M
    )
    return active


def motion_features(
    positions_w: FloatArray,
    joint_names: Sequence[str],
    fps: float,
    frame: MotionFrame = "body",
) -> MotionFeatures:
    """The features of one clip; positions_w (T, J, 3) m, T >= 2, wrists measured in `frame`."""
    if positions_w.ndim != 3 or positions_w.shape[0] < 2 or positions_w.shape[2] != 3:
        raise ValueError(f"positions_w must be (T >= 2, J, 3), got {positions_w.shape}")
    wrists, scale = wrists_from_hips(positions_w, joint_names, frame)  # (T, 2, 3)
    height = wrists[..., 2] / scale  # (T, 2)
    forward = wrists[..., 0]
    active = active_wrists(wrists, scale)  # (T, 2)
    any_active: npt.NDArray[np.bool_] = np.any(active, axis=1)  # (T,)
    both: npt.NDArray[np.bool_] = np.all(active, axis=1)
    left_only = int(np.sum(active[:, 0] & ~active[:, 1]))
    right_only = int(np.sum(active[:, 1] & ~active[:, 0]))
    duration_s = (positions_w.shape[0] - 1) / fps
    minutes = max(duration_s / 60.0, 1e-9)

    velocity = np.diff(wrists, axis=0) * fps  # (T-1, 2, 3)
    speed = np.linalg.norm(velocity, axis=2)  # (T-1, 2)
    fastest = speed.max(axis=1)
    inner = fastest[1:-1]
    peaks = int(np.sum((inner > fastest[:-2]) & (inner >= fastest[2:]) & (inner > PEAK_SPEED_M_S)))
    active_points = wrists[active]  # (N, 3)
    amplitude = (
        float(np.sqrt(np.mean(np.sum((active_points - active_points.mean(0)) ** 2, axis=1))))
        if len(active_points)
        else 0.0
    )
    rest_widths = np.linalg.norm(wrists[~any_active, 0] - wrists[~any_active, 1], axis=1)
    starts = int(np.sum(any_active[1:] & ~any_active[:-1])) + int(any_active[0])
    values = (
        float(1.0 - any_active.mean()),
        _mean(height[active]),
        _mean(forward[active]),
        _mean(np.linalg.norm(wrists[both, 0] - wrists[both, 1], axis=1)),
        amplitude,
        float(both.sum() / any_active.sum()) if any_active.any() else 0.0,
        (left_only - right_only) / int(any_active.sum()) if any_active.any() else 0.0,
        peaks / minutes,
        _mean(speed[active[1:]]),
        starts / minutes,
        float(any_active.sum() / fps / starts) if starts else 0.0,
        _mean(height[~any_active].ravel()),
        _mean(rest_widths),
        _mean((rest_widths < HANDS_TOGETHER_M).astype(np.float64)),
        _mean((rest_widths > HANDS_APART_M).astype(np.float64)),
    )
    return MotionFeatures(values=values, duration_s=duration_s)
