"""When does a stroke end in the motion? Measured from the wrists, compared with the script.

§5.2.4 times each main stroke (and after-stroke) to *end* with its word(s); §7 reports that the
kinematic and the simulated animation differ a little in timing but stay synchronized. This
module measures how far the realized stroke ends are from the scripted ones.

Measure. The speed of a wrist (`leftHand`, `rightHand` world positions of the animator's JSON
clip, differences of consecutive frames) falls to a minimum where a movement comes to rest. A
*movement end* is a local speed minimum (the first sample of a flat minimum, so the start of a
hold) that was preceded, within `PEAK_WINDOW_S`, by a speed at least `MIN_PEAK_SPEED_M_S` and at
least `PEAK_TO_REST_RATIO` times the minimum (so jitter in a hold is no movement end). Its time
is found between frames where the falling and the rising speed meet (`movement_ends_s`). For
each scripted stroke end (every main stroke end and after-stroke end) the nearest movement end
of the gesture's hand (LH: left wrist, RH: right wrist, 2H: the mean speed of both) within
`MATCH_WINDOW_S` is taken; the error is its time minus the scripted time (positive: late).
Stroke ends with no movement end that near are counted as unmatched.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
import numpy.typing as npt

from gesture_schemas.script import GestureScript

FloatArray = npt.NDArray[np.float64]

HAND_JOINTS: Final[Mapping[str, tuple[str, ...]]] = {
    "LH": ("leftHand",),
    "RH": ("rightHand",),
    "2H": ("leftHand", "rightHand"),
}
"""VRM 1.0 joint names of the wrists that perform a gesture of each handedness."""
MATCH_WINDOW_S: Final = 0.4
"""A movement end farther than this from a scripted stroke end does not match it."""
PEAK_WINDOW_S: Final = 0.3
"""How far back the movement that comes to rest must have been fast."""
MIN_PEAK_SPEED_M_S: Final = 0.1
PEAK_TO_REST_RATIO: Final = 2.0
FIT_OFFSETS: Final = (2, 3)
"""Samples this far before and after a minimum define the lines that locate it."""


@dataclass(frozen=True)
class StrokeTimingErrors:
    """Signed errors of the matched stroke ends (s; positive: the motion is late)."""

    errors_s: FloatArray
    """(M,) measured minus scripted stroke end, for the matched stroke ends."""
    scripted: int
    """How many stroke ends the script has (M of them matched)."""

    @property
    def unmatched(self) -> int:
        return self.scripted - len(self.errors_s)


def wrist_speeds(
    world_positions_m: FloatArray, joint_names: Sequence[str], fps: float
) -> dict[str, FloatArray]:
    """Speed in m/s of each wrist of `HAND_JOINTS` between frames, by joint name.

    Sample k is the mean speed from frame k to frame k + 1, so it belongs at time
    (k + 0.5) / fps (an exact value there for motion whose speed changes linearly).

    Args:
        world_positions_m: (T, J, 3) joint positions per frame, metres.
        joint_names: (J,) names of the joints.

    Returns:
        (T - 1,) speeds per wrist name.
    """
    if world_positions_m.ndim != 3 or world_positions_m.shape[1:] != (len(joint_names), 3):
        raise ValueError(
            f"world positions must be (T, {len(joint_names)}, 3), got {world_positions_m.shape}"
        )
    if world_positions_m.shape[0] < 2 * FIT_OFFSETS[-1] + 2:
        raise ValueError(f"a clip needs at least {2 * FIT_OFFSETS[-1] + 2} frames")
    wrists = sorted({name for names in HAND_JOINTS.values() for name in names})
    missing = [w for w in wrists if w not in joint_names]
    if missing:
        raise ValueError(f"the clip's skeleton has no joint {missing}; it has {list(joint_names)}")
    index = [list(joint_names).index(w) for w in wrists]
    step = np.diff(world_positions_m[:, index, :], axis=0)
    speed = np.linalg.norm(step, axis=-1) * fps
    return {name: speed[:, k] for k, name in enumerate(wrists)}


def movement_ends_s(speed_m_s: FloatArray, fps: float) -> FloatArray:
    """Times (s) of the movement ends in a (N,) between-frame speed curve, ascending.

    Sample k of `speed_m_s` is at (k + 0.5) / fps (`wrist_speeds`). A movement end is a local
    minimum preceded by a fast enough movement (module docstring). Its time is where the line
    through the samples 2 and 3 before the minimum meets the line through the samples 2 and 3
    after it: the apex of a V (a hand reversing) or the corner where a hand comes to rest
    (falling line meets the flat one), found between samples; the samples next to the minimum
    are left out because they average over the instant sought. Without two such lines (near
    the clip's ends, or not falling then rising) the minimum's own sample time is used.
    """
    s = speed_m_s
    previous, current, following = s[:-2], s[1:-1], s[2:]
    # First sample of a minimum: strictly lower than before, not higher than after.
    k = np.flatnonzero((current < previous) & (current <= following)) + 1
    if len(k) == 0:
        return np.zeros(0)
    window = max(1, round(PEAK_WINDOW_S * fps))
    padded = np.concatenate((np.full(window - 1, -np.inf), s))
    peak_before = np.lib.stride_tricks.sliding_window_view(padded, window)[: len(s)].max(axis=1)
    # peak_before[k - 1]: the highest speed in the `window` samples before sample k.
    peaks = peak_before[k - 1]
    k = k[(peaks >= MIN_PEAK_SPEED_M_S) & (peaks >= PEAK_TO_REST_RATIO * s[k])]
    near, far = FIT_OFFSETS
    fits = (k - far >= 0) & (k + far < len(s))
    kf = np.where(fits, k, far)  # any valid index where there is no fit; masked below
    falling = (s[kf - near] - s[kf - far]) / (far - near)
    rising = (s[kf + far] - s[kf + near]) / (far - near)
    v_shaped = fits & (falling < 0) & (rising >= 0) & (rising - falling > 0)
    # Lines in sample units about kf: s_f(x) = s[kf - near] + falling (x + near),
    # s_r(x) = s[kf + near] + rising (x - near); they meet at x*.
    denominator = np.where(v_shaped, rising - falling, 1.0)
    x = (s[kf - near] + falling * near - s[kf + near] + rising * near) / denominator
    x = np.where(v_shaped & (np.abs(x) <= near), x, 0.0)
    times_s: FloatArray = (k + x + 0.5) / fps
    return times_s


def scripted_stroke_ends(script: GestureScript) -> list[tuple[str, float]]:
    """(handedness, time in s) of every main stroke end and after-stroke end, in script order."""
    return [
        (g.handedness.value, t)
        for g in script.gestures()
        if g.stroke is not None
        for t in (g.stroke.end, *g.stroke.after_stroke_ends)
    ]


def nearest_within(candidates_s: FloatArray, targets_s: FloatArray, window_s: float) -> FloatArray:
    """For each target, the nearest candidate minus the target; NaN if none within `window_s`.

    Args:
        candidates_s: (C,) ascending times.
        targets_s: (N,) times.
    """
    if len(candidates_s) == 0:
        return np.full(len(targets_s), np.nan)
    right = np.clip(np.searchsorted(candidates_s, targets_s), 0, len(candidates_s) - 1)
    left = np.clip(right - 1, 0, len(candidates_s) - 1)
    d_right = candidates_s[right] - targets_s
    d_left = candidates_s[left] - targets_s
    nearest = np.where(np.abs(d_left) <= np.abs(d_right), d_left, d_right)
    return np.where(np.abs(nearest) <= window_s, nearest, np.nan)


def stroke_end_errors(
    script: GestureScript,
    world_positions_m: FloatArray,
    joint_names: Sequence[str],
    fps: float,
) -> StrokeTimingErrors:
    """Measured minus scripted stroke ends of `script` in a clip realized from it.

    Args:
        world_positions_m: (T, J, 3) joint positions of the clip, frame k at k / fps seconds.
    """
    ends = scripted_stroke_ends(script)
    speeds = wrist_speeds(world_positions_m, joint_names, fps)
    errors = []
    for hand, wrists in HAND_JOINTS.items():
        targets = np.array([t for h, t in ends if h == hand])
        if len(targets) == 0:
            continue
        speed = np.mean([speeds[w] for w in wrists], axis=0)
        errors.append(nearest_within(movement_ends_s(speed, fps), targets, MATCH_WINDOW_S))
    found = np.concatenate(errors) if errors else np.zeros(0)
    return StrokeTimingErrors(errors_s=found[np.isfinite(found)], scripted=len(ends))
