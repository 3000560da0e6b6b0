"""The physical effects of the dynamic mode, measured against the kinematic clip (Table X, §6.6).

§6.6 lists what simulation adds: natural smoothing, "the transfer of force from rapid arm
movements into the torso", damping that "will limit the speed of any movements with unreasonably
high velocities", and "small end-effects ... such as pendular arm sway when a character brings
his arms to his side or passive movements of the fingers"; Table X adds "small oscillations/
overshoot at the end of movements". Each function here measures one of them on a pair of clips
of the same script (same frame times), so that the report and the tests state them as numbers:

* `arm_drops`: after a retraction to the side, how far the wrist swings past where it comes to
  rest, how often it reverses, whether it has settled before the next gesture;
* `stroke_end_overshoot_deg`: how far the elbow passes its stroke-end angle where the
  kinematic elbow comes to rest there;
* `torso_response_deg`: how far chest and neck leave the kinematic angles while the arms move
  fast and the kinematic torso and neck keep still;
* `passive_finger_motion_deg`: how much relaxed fingers move while the hand swings at rest
  (kinematic fingers hold still);
* `peak_wrist_speeds_m_s`: the wrists' peak speed per stroke in both clips;
* `gesture_wrist_distance_m`: the mean distance of the gesturing wrists from the kinematic
  clip's over every gesture phase.

Frames: motions (T, ...) at the same fps; times in script seconds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np

from animator.motion.sampled import SampledMotion
from animator.quaternion import FloatArray
from gesture_schemas import GestureScript, Handedness
from gesture_schemas.enums import RestPose

SIDES: Final = ("left", "right")
HAND_SIDES: Final = {
    Handedness.LH: ("left",),
    Handedness.RH: ("right",),
    Handedness.BOTH: ("left", "right"),
}
MIN_REST_S: Final = 1.2
"""An arm drop is measured where the rest after the retraction starts lasts this long."""
MIN_DROP_M: Final = 0.10
"""...and the wrist falls at least this far (an arm already at rest does not drop)."""
REVERSAL_MIN_M: Final = 0.003
"""A reversal of the swing counts when the wrist travels this far back, metres."""
SETTLED_M_S: Final = 0.03
"""The kinematic wrist rests where it is slower than this."""
SETTLED_WINDOW_S: Final = 0.3
"""The swing is settling when, over the last `SETTLED_WINDOW_S` of the rest, the wrist moves
(along its fall) less than half its swing past rest, or less than `SETTLED_SPAN_M`."""
SETTLED_SPAN_M: Final = 0.003
STROKE_WINDOW_S: Final = 0.3
"""Overshoot is looked for this long after a stroke end..."""
STILL_DEG: Final = 0.5
"""...where the kinematic elbow moves less than this in the window (it comes to rest)."""
MIN_STROKE_TRAVEL_DEG: Final = 5.0
FAST_WRIST_M_S: Final = 0.6
"""Arm motion this fast (either wrist) counts as fast for the torso response."""


def _wrists(motion: SampledMotion) -> dict[str, FloatArray]:
    positions = motion.world_positions()
    return {s: positions[:, motion.skeleton.joint_index(f"{s}Hand")] for s in SIDES}


def _frame(motion: SampledMotion, time_s: float) -> int:
    return int(np.clip(round(time_s * motion.fps), 0, motion.frame_count - 1))


@dataclass(frozen=True)
class ArmDrop:
    """One wrist coming to rest at the side after a retraction."""

    side: str
    retraction_s: float
    rest_end_s: float
    drop_m: float
    """How far the wrist fell (start of the retraction to its rest), metres."""
    overshoot_m: float
    """How far it passed its rest along the direction it came from, metres."""
    reversals: int
    """How often it turned back by at least `REVERSAL_MIN_M`."""
    settled: bool
    """The swing has decayed by the end of the rest (see `SETTLED_WINDOW_S`)."""


def arm_drops(
    motion: SampledMotion, kinematic: SampledMotion, script: GestureScript
) -> list[ArmDrop]:
    """Every at-side retraction followed by at least `MIN_REST_S` of rest, per falling wrist.

    The rest is where the kinematic wrist stands still (slower than `SETTLED_M_S`): it ends
    when the kinematic wrist moves again, when the next gesture of either hand starts, or with
    the clip. The resting
    position of `motion` is where its wrist is at the end of the rest (mean of the last 0.1 s).
    """
    wrists, kin_wrists = _wrists(motion), _wrists(kinematic)
    out = []
    for unit in script.units:
        r = unit.retraction
        if r.pose is not RestPose.AT_SIDE:
            continue
        a = _frame(motion, r.start)
        later = [g.start for g in script.gestures() if g.start > r.start + 1e-6]
        next_gesture = _frame(motion, min(later)) if later else motion.frame_count - 1
        for side in SIDES:
            kin_speed = np.linalg.norm(np.diff(kin_wrists[side][a:], axis=0), axis=-1) * motion.fps
            still = np.flatnonzero(kin_speed < SETTLED_M_S)
            if not still.size:
                continue
            moving = np.flatnonzero(kin_speed[still[0] :] >= SETTLED_M_S)
            b = a + (still[0] + moving[0] if moving.size else kin_speed.shape[0])
            # a gesture of the other hand ends the rest too: its force reaches this arm
            b = min(b, next_gesture)
            if (b - a) / motion.fps < MIN_REST_S:
                continue
            path = wrists[side][a : b + 1]
            tail = max(1, round(0.1 * motion.fps))
            rest = path[-tail:].mean(axis=0)
            fall = rest - path[0]
            drop = float(np.linalg.norm(fall))
            if drop < MIN_DROP_M:
                continue
            along = (path - rest) @ (fall / drop)  # < 0 before rest, > 0 past it
            overshoot = float(max(0.0, along.max()))
            residual = float(np.ptp(along[-max(2, round(SETTLED_WINDOW_S * motion.fps)) :]))
            settled = residual < max(SETTLED_SPAN_M, 0.5 * overshoot)
            out.append(
                ArmDrop(
                    side,
                    float(r.start),
                    b / motion.fps,
                    drop,
                    overshoot,
                    _reversals(along),
                    settled,
                )
            )
    return out


def _reversals(x: FloatArray) -> int:
    """Turns of a 1-D path by at least `REVERSAL_MIN_M` (a zig-zag filter)."""
    count, direction = 0, 1  # the wrist starts out falling toward its rest
    extreme = float(x[0])
    for value in x[1:].tolist():
        if (direction >= 0 and value > extreme) or (direction <= 0 and value < extreme):
            extreme = value
        if direction >= 0 and value < extreme - REVERSAL_MIN_M:
            count += direction > 0
            direction, extreme = -1, value
        elif direction <= 0 and value > extreme + REVERSAL_MIN_M:
            count += direction < 0
            direction, extreme = 1, value
    return count


def _elbows(motion: SampledMotion) -> dict[str, FloatArray]:
    angles = motion.skeleton.hinge_angles(motion.local_rotations)
    return {s: angles[:, motion.skeleton.dof_index(f"{s}LowerArm.flexion")] for s in SIDES}


def stroke_end_overshoot_deg(
    dynamic: SampledMotion, kinematic: SampledMotion, script: GestureScript
) -> tuple[FloatArray, FloatArray]:
    """(dynamic, kinematic) elbow overshoot past the stroke-end angle, degrees, per stroke end.

    Only stroke ends where the kinematic elbow travels at least `MIN_STROKE_TRAVEL_DEG` in the
    stroke and then rests (moves less than `STILL_DEG` in the `STROKE_WINDOW_S` after). The
    overshoot is the largest excursion past the kinematic end angle, in the stroke's direction,
    within that window.
    """
    dyn, kin = _elbows(dynamic), _elbows(kinematic)
    window = round(STROKE_WINDOW_S * kinematic.fps)
    found_dyn, found_kin = [], []
    for g in script.gestures():
        if g.stroke is None:
            continue
        for side in HAND_SIDES[g.handedness]:
            start = _frame(kinematic, g.stroke.end - g.stroke.duration)
            end = _frame(kinematic, g.stroke.end)
            after = kin[side][end : end + window + 1]
            travel = np.degrees(kin[side][end] - kin[side][start])
            if abs(travel) < MIN_STROKE_TRAVEL_DEG or after.size <= window:
                continue
            if np.degrees(np.ptp(after)) >= STILL_DEG:
                continue
            sign = np.sign(travel)
            target = kin[side][end]
            found_dyn.append(
                max(
                    0.0,
                    float(np.degrees(sign * (dyn[side][end : end + window + 1] - target)).max()),
                )
            )
            found_kin.append(max(0.0, float(np.degrees(sign * (after - target)).max())))
    return np.array(found_dyn), np.array(found_kin)


TORSO_DOFS: Final = (
    "chest.flexion",
    "chest.lateral",
    "chest.axial",
    "neck.flexion",
    "neck.lateral",
    "neck.axial",
)


def torso_response_deg(
    dynamic: SampledMotion, kinematic: SampledMotion
) -> tuple[float, float, int]:
    """(dynamic, kinematic) 95th percentile of chest and neck motion, degrees, and the frames.

    Over the frames where either wrist of the kinematic clip moves faster than
    `FAST_WRIST_M_S` and the kinematic chest and neck stay within 0.05° of where they were
    0.2 s before: how far each clip's chest and neck angles moved in those 0.2 s (the largest
    over the DOFs).
    """
    lag = round(0.2 * kinematic.fps)
    skeleton = kinematic.skeleton
    names = {d.full_name for d in skeleton.dofs}
    cols = [skeleton.dof_index(n) for n in TORSO_DOFS if n in names]
    kin = skeleton.hinge_angles(kinematic.local_rotations)[:, cols]
    dyn = skeleton.hinge_angles(dynamic.local_rotations)[:, cols]
    wrists = _wrists(kinematic)
    speed = np.max(
        [np.linalg.norm(np.gradient(w, axis=0), axis=-1) * kinematic.fps for w in wrists.values()],
        axis=0,
    )
    kin_move = np.degrees(np.abs(kin[lag:] - kin[:-lag]).max(axis=1))
    dyn_move = np.degrees(np.abs(dyn[lag:] - dyn[:-lag]).max(axis=1))
    mask = (speed[lag:] > FAST_WRIST_M_S) & (kin_move < 0.05)
    if not mask.any():
        return 0.0, 0.0, 0
    return (
        float(np.percentile(dyn_move[mask], 95)),
        float(np.percentile(kin_move[mask], 95)),
        int(mask.sum()),
    )


def passive_finger_motion_deg(
    dynamic: SampledMotion, kinematic: SampledMotion, drops: list[ArmDrop]
) -> tuple[FloatArray, FloatArray]:
    """(dynamic, kinematic) per arm drop: the mean over the side's finger DOFs of their range
    of motion (max − min) during the rest after the retraction, degrees.

    The rest starts 0.4 s after the retraction starts (the kinematic hand has reached its
    relaxed shape by then)."""
    skeleton = kinematic.skeleton
    kin = skeleton.hinge_angles(kinematic.local_rotations)
    dyn = skeleton.hinge_angles(dynamic.local_rotations)
    fingers = ("Thumb", "Index", "Middle", "Ring", "Little")
    out_dyn, out_kin = [], []
    for drop in drops:
        cols = [
            i
            for i, d in enumerate(skeleton.dofs)
            if d.joint.startswith(drop.side) and any(f in d.joint for f in fingers)
        ]
        a, b = _frame(kinematic, drop.retraction_s + 0.4), _frame(kinematic, drop.rest_end_s)
        out_dyn.append(float(np.degrees(np.ptp(dyn[a:b, cols], axis=0).mean())))
        out_kin.append(float(np.degrees(np.ptp(kin[a:b, cols], axis=0).mean())))
    return np.array(out_dyn), np.array(out_kin)


def peak_wrist_speeds_m_s(
    dynamic: SampledMotion, kinematic: SampledMotion, script: GestureScript
) -> tuple[FloatArray, FloatArray]:
    """(dynamic, kinematic) per stroke and performing wrist: the peak speed during the stroke
    (from its start to 0.1 s after its scripted end), m/s."""
    speeds = []
    for motion in (dynamic, kinematic):
        speeds.append(
            {
                s: np.linalg.norm(np.gradient(w, axis=0), axis=-1) * motion.fps
                for s, w in _wrists(motion).items()
            }
        )
    peaks: tuple[list[float], list[float]] = ([], [])
    for g in script.gestures():
        if g.stroke is None:
            continue
        a = _frame(kinematic, g.stroke.end - g.stroke.duration)
        b = _frame(kinematic, g.stroke.end + 0.1) + 1
        for side in HAND_SIDES[g.handedness]:
            for k in range(2):
                peaks[k].append(float(speeds[k][side][a:b].max()))
    return np.array(peaks[0]), np.array(peaks[1])


def gesture_wrist_distance_m(
    dynamic: SampledMotion, kinematic: SampledMotion, script: GestureScript
) -> float:
    """Mean distance of the performing wrists from the kinematic clip's over every gesture
    phase (each gesture from its start to its end), metres."""
    dyn, kin = _wrists(dynamic), _wrists(kinematic)
    distance = {s: np.linalg.norm(dyn[s] - kin[s], axis=-1) for s in SIDES}
    taken = {s: np.zeros(kinematic.frame_count, dtype=bool) for s in SIDES}
    times = kinematic.times_s
    for g in script.gestures():
        for side in HAND_SIDES[g.handedness]:
            taken[side] |= (times >= g.start) & (times <= g.end)
    values = np.concatenate([distance[s][taken[s]] for s in SIDES])
    return float(values.mean()) if values.size else 0.0
