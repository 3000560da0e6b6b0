"""Motion quality of a simulated clip against its kinematic counterpart (§6.6, Table X).

Measures, all on `SampledMotion`s so that kinematic and dynamic clips are measured alike:

* hips height range (the character must not fall) and foot drift (the welds must hold);
* joint-angle RMS of the dynamic clip against the kinematic one, per body part;
* stroke-end timing: for each gesture's main stroke, the time the wrist arrives near its end
  target (the kinematic clip's wrist at the scripted end), in both clips, against the script;
* movement-end timing, the measure NOVA's evaluation uses (`movement_end_errors_s`): the wrist's
  speed falls to a local minimum after a fast enough movement; each scripted stroke end (main
  and after-strokes) is matched with the nearest such minimum of its hand;
* pendular overshoot of a wrist that comes to rest (how far it passes its final position).

`python -m gesture_tools.sim.report [--character jl] [--script FILE]`, run from the repository root,
prints the table for the contract's appendix script (or FILE). `python -m
gesture_tools.sim.effects_report [--tension T]` prints the effects and the stroke timing on NOVA's
scripts for the evaluation texts, both speakers.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Final

import numpy as np

from animator.character.character import load_character
from animator.motion.sampled import SampledMotion
from animator.planning.planner import plan_tracks
from animator.quaternion import FloatArray
from animator.sim.characters import character_sim
from animator.sim.dynamic import plan_dynamic, simulate_tracks
from animator.sim.model import BODY_PARTS, body_part
from gesture_schemas import Gesture, GestureScript, Handedness

ARRIVAL_FRACTION: Final = 0.15
"""A stroke has arrived when the wrist is within this fraction of the stroke's travel of its end
target."""
ARRIVAL_MIN_M: Final = 0.01
"""...or within this distance, whichever is larger (strokes that barely move), metres."""
STROKE_SEARCH_AFTER_S: Final = 0.35
"""How long after the scripted stroke end the speed drop is looked for, seconds."""


def hinge_angles(motion: SampledMotion) -> FloatArray:
    """(T, D) hinge angles of a clip."""
    return motion.skeleton.hinge_angles(motion.local_rotations)


def angle_rms_deg_by_part(dynamic: SampledMotion, kinematic: SampledMotion) -> dict[str, float]:
    """RMS over frames and DOFs of the angle difference, degrees, per body part."""
    diff = hinge_angles(dynamic) - hinge_angles(kinematic)
    diff = (diff + np.pi) % (2 * np.pi) - np.pi
    parts = np.array([body_part(d.joint) for d in dynamic.skeleton.dofs])
    return {
        part: float(np.degrees(np.sqrt(np.mean(diff[:, parts == part] ** 2))))
        for part in BODY_PARTS
    }


def foot_drift_m(motion: SampledMotion) -> float:
    """Largest distance of either ankle from where it stood in the first frame, metres."""
    positions = motion.world_positions()
    feet = [motion.skeleton.joint_index(n) for n in ("leftFoot", "rightFoot")]
    drift = np.linalg.norm(positions[:, feet] - positions[:1, feet], axis=-1)
    return float(drift.max())


def stroke_end_times_s(
    motion: SampledMotion, reference: SampledMotion, script: GestureScript
) -> list[tuple[float, float | None]]:
    """For each gesture with a stroke: (scripted main-stroke end, measured end or None).

    The end target is where the `reference` (kinematic) clip has the wrist at the scripted
    stroke end. Measured end: the first time in [stroke start, end + STROKE_SEARCH_AFTER_S] at
    which the wrist comes within `ARRIVAL_FRACTION` of the stroke's travel (at least
    `ARRIVAL_MIN_M`) of that target; for 2H gestures the mean over both wrists. None when the
    wrist never gets there (the stroke's extent was lost).
    """
    times = motion.times_s
    wrists = {
        side: motion.world_positions()[:, motion.skeleton.joint_index(f"{side}Hand")]
        for side in ("left", "right")
    }
    reference_wrists = {
        side: reference.world_positions()[:, reference.skeleton.joint_index(f"{side}Hand")]
        for side in ("left", "right")
    }
    out: list[tuple[float, float | None]] = []
    for gesture in script.gestures():
        stroke = gesture.stroke
        if stroke is None:
            continue
        sides = {Handedness.LH: ("left",), Handedness.RH: ("right",)}.get(
            gesture.handedness, ("left", "right")
        )
        arrivals: list[float] = []
        for side in sides:
            path = reference_wrists[side]
            target = path[int(np.argmin(np.abs(reference.times_s - stroke.end)))]
            origin = path[int(np.argmin(np.abs(reference.times_s - stroke.start)))]
            tolerance = max(
                ARRIVAL_MIN_M, ARRIVAL_FRACTION * float(np.linalg.norm(target - origin))
            )
            window = (times >= stroke.start) & (times <= stroke.end + STROKE_SEARCH_AFTER_S)
            near = window & (np.linalg.norm(wrists[side] - target, axis=-1) <= tolerance)
            hits = np.flatnonzero(near)
            if hits.size:
                arrivals.append(float(times[hits[0]]))
        measured = float(np.mean(arrivals)) if len(arrivals) == len(sides) else None
        out.append((stroke.end, measured))
    return out


MOVEMENT_PEAK_WINDOW_S: Final = 0.3
"""A speed minimum ends a movement if, within this long before it, the wrist was fast..."""
MOVEMENT_PEAK_MIN_M_S: Final = 0.1
"""...at least this fast, m/s..."""
MOVEMENT_PEAK_TO_REST: Final = 2.0
"""...and at least this many times faster than at the minimum (jitter in a hold is no end)."""
MOVEMENT_MATCH_WINDOW_S: Final = 0.4
"""A movement end farther than this from a scripted stroke end does not match it."""
_LINE_SAMPLES: Final = (2, 3)
"""The falling and rising lines that locate a minimum run through the samples this far away."""


def movement_ends_s(speed_m_s: FloatArray, fps: float) -> FloatArray:
    """Times (s) at which a (N,) wrist speed curve comes to rest after a movement, ascending.

    Sample k is the mean speed between frames k and k + 1, at time (k + 0.5) / fps. A candidate
    is the first sample of a local minimum; it counts if the highest speed in the
    `MOVEMENT_PEAK_WINDOW_S` before it passes both peak thresholds. Its time is refined to where
    the line through the samples 2 and 3 before it meets the line through the samples 2 and 3
    after it (the corner of a V or of a stop), if that lies within two samples; the samples
    next to the minimum average across the instant sought and are left out.
    """
    s = np.asarray(speed_m_s, dtype=np.float64)
    n = s.shape[0]
    if n < 3:
        return np.zeros(0)
    k = 1 + np.flatnonzero((s[1:-1] < s[:-2]) & (s[1:-1] <= s[2:]))
    window = max(1, round(MOVEMENT_PEAK_WINDOW_S * fps))
    # highest speed over samples [k - window, k - 1]: a running maximum via a padded view
    padded = np.concatenate((np.full(window, -np.inf), s))
    before = np.lib.stride_tricks.sliding_window_view(padded, window)[k]
    peak = before.max(axis=1)
    k = k[(peak >= MOVEMENT_PEAK_MIN_M_S) & (peak >= MOVEMENT_PEAK_TO_REST * s[k])]
    a, b = _LINE_SAMPLES
    inside = (k >= b) & (k + b < n)
    kk = np.where(inside, k, b)
    fall = s[kk - a] - s[kk - b]  # slope per sample of the falling line
    rise = s[kk + b] - s[kk + a]
    corner = inside & (fall < 0.0) & (rise >= 0.0)
    # s[kk-a] + fall (x + a) = s[kk+a] + rise (x - a), x in samples from kk
    x = (s[kk - a] - s[kk + a] + a * (fall + rise)) / np.where(corner, rise - fall, 1.0)
    x = np.where(corner & (np.abs(x) <= a), x, 0.0)
    return np.asarray((k + x + 0.5) / fps, dtype=np.float64)


def movement_end_errors_s(motion: SampledMotion, script: GestureScript) -> FloatArray:
    """(M,) signed errors (s, positive: late) of the matched scripted stroke ends.

    Every main stroke end and after-stroke end of `script` is matched with the nearest movement
    end (`movement_ends_s`) of its hand within `MOVEMENT_MATCH_WINDOW_S`: the left wrist for LH,
    the right for RH, the mean speed of both for 2H. Unmatched stroke ends are left out.
    """
    errors = stroke_end_matches_s(motion, script)
    return np.asarray(errors[~np.isnan(errors)], dtype=np.float64)


def stroke_end_matches_s(motion: SampledMotion, script: GestureScript) -> FloatArray:
    """(E,) signed errors (s) of every main stroke end and after-stroke end of `script`, in
    the order of `scripted_stroke_ends`, NaN where no movement end matched (see
    `movement_end_errors_s`): the same stroke end of two clips of a script at the same index."""
    positions = motion.world_positions()
    speed = {
        side: np.linalg.norm(
            np.diff(positions[:, motion.skeleton.joint_index(f"{side}Hand")], axis=0), axis=-1
        )
        * motion.fps
        for side in ("left", "right")
    }
    by_hand = {
        Handedness.LH: speed["left"],
        Handedness.RH: speed["right"],
        Handedness.BOTH: 0.5 * (speed["left"] + speed["right"]),
    }
    ends = {hand: movement_ends_s(v, motion.fps) for hand, v in by_hand.items()}
    errors: list[float] = []
    for gesture, scripted in scripted_stroke_ends(script):
        found = ends[gesture.handedness]
        nearest = (
            float(found[int(np.argmin(np.abs(found - scripted)))] - scripted)
            if found.size
            else np.inf
        )
        errors.append(nearest if abs(nearest) <= MOVEMENT_MATCH_WINDOW_S else np.nan)
    return np.asarray(errors, dtype=np.float64)


def scripted_stroke_ends(script: GestureScript) -> list[tuple[Gesture, float]]:
    """(gesture, scripted time) of every main stroke end and after-stroke end, in order."""
    return [
        (gesture, end)
        for gesture in script.gestures()
        if gesture.stroke is not None
        for end in (gesture.stroke.end, *gesture.stroke.after_stroke_ends)
    ]


def pendular_overshoot_m(motion: SampledMotion, side: str, after_s: float) -> float:
    """How far the wrist passes its final resting position after `after_s`, metres.

    The wrist's path after `after_s` is projected on the direction it arrives from (from its
    position at `after_s` toward its final one); the overshoot is how far the projection goes
    beyond the final position.
    """
    wrist = motion.world_positions()[:, motion.skeleton.joint_index(f"{side}Hand")]
    start = int(np.searchsorted(motion.times_s, after_s))
    path = wrist[start:]
    final = path[-1]
    direction = final - path[0]
    length = float(np.linalg.norm(direction))
    if length < 1e-6:
        return 0.0
    along = (path - final) @ (direction / length)
    return float(max(0.0, along.max()))


@dataclass(frozen=True)
class QualityReport:
    """The quality table of one script on one character."""

    hips_height_range_m: float
    foot_drift_m: float
    rms_deg_by_part: dict[str, float]
    stroke_error_kinematic_s: tuple[float, ...]
    stroke_error_dynamic_s: tuple[float, ...]

    @property
    def median_stroke_error_dynamic_s(self) -> float:
        return float(np.median(np.abs(self.stroke_error_dynamic_s)))

    @property
    def median_stroke_error_kinematic_s(self) -> float:
        return float(np.median(np.abs(self.stroke_error_kinematic_s)))

    @property
    def median_stroke_lag_s(self) -> float:
        """Median |dynamic − kinematic| arrival: the definition's own bias cancels."""
        lag = np.subtract(self.stroke_error_dynamic_s, self.stroke_error_kinematic_s)
        return float(np.median(np.abs(lag)))

    def table(self) -> str:
        lines = [
            f"{'hips height range':<34}{self.hips_height_range_m * 100:8.2f} cm  (limit 2 cm)",
            f"{'foot drift':<34}{self.foot_drift_m * 100:8.3f} cm  (limit 1 cm)",
        ]
        for part, value in self.rms_deg_by_part.items():
            lines.append(f"{'angle RMS vs kinematic, ' + part:<34}{value:8.2f} °")
        lines.append(
            f"{'stroke end error, kinematic':<34}"
            f"{self.median_stroke_error_kinematic_s * 1000:8.0f} ms median |Δ| over "
            f"{len(self.stroke_error_kinematic_s)} gestures"
        )
        lines.append(
            f"{'stroke end error, dynamic':<34}"
            f"{self.median_stroke_error_dynamic_s * 1000:8.0f} ms median |Δ| (limit 80 ms)"
        )
        lines.append(
            f"{'stroke end, dynamic − kinematic':<34}"
            f"{self.median_stroke_lag_s * 1000:8.0f} ms median |Δ| (limit 80 ms)"
        )
        per_gesture = ", ".join(
            f"{k * 1000:+.0f}/{d * 1000:+.0f}"
            for k, d in zip(self.stroke_error_kinematic_s, self.stroke_error_dynamic_s, strict=True)
        )
        lines.append(f"{'  per gesture, kin/dyn vs script':<34}{per_gesture} ms")
        return "\n".join(lines)


def _errors(ends: Sequence[tuple[float, float | None]]) -> tuple[float, ...]:
    return tuple(
        (measured - scripted) if measured is not None else np.inf for scripted, measured in ends
    )


def quality_report(
    script: GestureScript, character_id: str, *, fps: int = 60, seed: int = 0
) -> QualityReport:
    """Plan the script both ways, simulate the dynamic one and compare."""
    character = load_character(character_id)
    kinematic = plan_tracks(script, character, seed=seed).sample(fps)
    result = simulate_tracks(
        plan_dynamic(script, character, seed=seed), character_sim(character_id), fps
    )
    dynamic = result.motion
    hips = dynamic.root_position_w[:, 2]
    return QualityReport(
        hips_height_range_m=float(hips.max() - hips.min()),
        foot_drift_m=foot_drift_m(dynamic),
        rms_deg_by_part=angle_rms_deg_by_part(dynamic, kinematic),
        stroke_error_kinematic_s=_errors(stroke_end_times_s(kinematic, kinematic, script)),
        stroke_error_dynamic_s=_errors(stroke_end_times_s(dynamic, kinematic, script)),
    )


DEFAULT_SCRIPT: Final = Path("api-schemas/examples/gesture-script.appendix.json")
"""The contract's example script (the paper's appendix), relative to the repository root."""


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.sim.report")
    parser.add_argument("--character", default=None, help="jl for --script, default otherwise")
    parser.add_argument(
        "--script",
        type=Path,
        default=DEFAULT_SCRIPT,
        help=f"GestureScript JSON (default: {DEFAULT_SCRIPT})",
    )
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    script = GestureScript.model_validate_json(args.script.read_text("utf-8"))
    print(quality_report(script, args.character or "jl", seed=args.seed).table())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
