"""Per-speaker gesture space, amplitude and timing reach the motion (issue 15, item 2c).

Each test plants one difference between two copies of a profile, in the data where the profile
carries it (the GestureDB samples' positions, §4.2 / §5.2.4; the ΔT_end table, §4.2), plans the
same speech and seed with both through NOVA's planner, realizes both scripts with the
animator's kinematic core and measures the difference in the wrists of the motion, as the motion
observer sees it (`motion_features`) or as the timing table measures it (`stroke_timing`). A
planner or animator that dropped the property (a fixed position, a pooled offset) fails here.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import pytest

from animator.planning.realize import realize_kinematic
from gesture_schemas.enums import Handedness
from gesture_schemas.position import Distance, Height, Position, Radial
from gesture_schemas.profile import GestureProfile, GestureSample, MeanStd
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.motion_features import MOTION_FEATURES
from gesture_tools.evaluation.motion_study import _character, clip_features
from gesture_tools.evaluation.stroke_timing import movement_ends_s, wrist_speeds
from gesture_tools.synthetic.speech import bench_speech
from nova.pipeline import generate_script
from nova.planner.options import GenerationOptions
from nova.profile.shipped import shipped_profiles
from nova.speech import SpeechAnalyzer

FPS = 15
SEED = 3
OPTIONS = GenerationOptions(selection="sample")


@functools.cache
def _analyzer() -> SpeechAnalyzer:
    return SpeechAnalyzer.load()


def _base() -> GestureProfile:
    return shipped_profiles()["jl"]


def _with_samples(
    profile: GestureProfile, change: Callable[[GestureSample], GestureSample]
) -> GestureProfile:
    return profile.model_copy(update={"gesture_db": tuple(change(s) for s in profile.gesture_db)})


def _placed(start: Position, end: Position) -> Callable[[GestureSample], GestureSample]:
    def change(sample: GestureSample) -> GestureSample:
        separation = 0.9 if sample.handedness is Handedness.BOTH else None
        return sample.model_copy(
            update={
                "start_position": start.model_copy(update={"hand_separation": separation}),
                "end_position": (
                    None
                    if sample.end_position is None
                    else end.model_copy(update={"hand_separation": separation})
                ),
            }
        )

    return change


def _script(profile: GestureProfile) -> GestureScript:
    return generate_script(bench_speech(), profile, _analyzer(), seed=SEED, options=OPTIONS)


def _feature(profile: GestureProfile, name: str) -> float:
    return clip_features(_script(profile), FPS).values[MOTION_FEATURES.index(name)]


def _at(height: Height, distance: Distance = Distance.NORMAL, radial: Radial = Radial.FRONT):
    return Position(height=height, distance=distance, radial=radial)


def test_a_speaker_who_gestures_higher_is_seen_gesturing_higher() -> None:
    high, low = _at(Height.SHOULDER), _at(Height.ABDOMEN)
    raised = _feature(_with_samples(_base(), _placed(high, high)), "height")
    lowered = _feature(_with_samples(_base(), _placed(low, low)), "height")
    # shoulder and abdomen are two of Table III's buckets apart: a fifth of the hips-to-shoulder
    # height at least
    assert raised - lowered > 0.2


def test_a_speaker_who_reaches_farther_is_seen_reaching_farther() -> None:
    far, close = _at(Height.CHEST, Distance.FAR), _at(Height.CHEST, Distance.CLOSE)
    reach_far = _feature(_with_samples(_base(), _placed(far, far)), "forward_m")
    reach_close = _feature(_with_samples(_base(), _placed(close, close)), "forward_m")
    assert reach_far - reach_close > 0.1


def test_strokes_that_travel_farther_are_seen_moving_faster_and_more() -> None:
    # the stroke's extent is location 1 -> location 2 of the sample (Table V); the motion shows
    # it in the wrist speed and its peaks (the RMS spread `amplitude_m` also holds the preps)
    wide = _with_samples(
        _base(),
        _placed(
            _at(Height.SHOULDER, Distance.FAR, Radial.OUT), _at(Height.ABDOMEN, Distance.CLOSE)
        ),
    )
    still = _with_samples(_base(), _placed(_at(Height.CHEST), _at(Height.CHEST)))
    assert _feature(wide, "speed_m_s") > 1.3 * _feature(still, "speed_m_s")
    assert _feature(wide, "peaks_per_min") > 1.3 * _feature(still, "peaks_per_min")


def test_two_handed_gestures_held_wider_apart_are_seen_wider() -> None:
    def separated(by: float) -> Callable[[GestureSample], GestureSample]:
        def change(sample: GestureSample) -> GestureSample:
            if sample.handedness is not Handedness.BOTH:
                return sample
            update: dict[str, object] = {
                "start_position": sample.start_position.model_copy(update={"hand_separation": by})
            }
            if sample.end_position is not None:
                update["end_position"] = sample.end_position.model_copy(
                    update={"hand_separation": by}
                )
            return sample.model_copy(update=update)

        return change

    wide = _feature(_with_samples(_base(), separated(1.6)), "width_m")
    narrow = _feature(_with_samples(_base(), separated(0.3)), "width_m")
    assert wide - narrow > 0.15


def _with_delta_t_end(profile: GestureProfile, mean_s: float) -> GestureProfile:
    table = {lexeme: MeanStd(mean=mean_s, std=0.0, n=stats.n) for lexeme, stats in
             profile.delta_t_end.items()}  # fmt: skip
    return profile.model_copy(update={"delta_t_end": table})


def _measured_main_stroke_ends(script: GestureScript, fps: int) -> dict[tuple[str, float], float]:
    """(lexeme, trigger start) -> the movement end measured in the clip nearest the scripted
    main stroke end, for gestures of one hand."""
    motion = realize_kinematic(script, _character(), fps=fps, seed=0, face=False)
    speeds = wrist_speeds(motion.world_positions(), motion.skeleton.joint_names, fps)
    ends = {"LH": movement_ends_s(speeds["leftHand"], fps),
            "RH": movement_ends_s(speeds["rightHand"], fps)}  # fmt: skip
    out = {}
    for g in script.gestures():
        if g.stroke is None or g.handedness.value not in ends or g.provenance is None:
            continue
        candidates = ends[g.handedness.value]
        if candidates.size and g.provenance.trigger_start is not None:
            nearest = candidates[np.argmin(np.abs(candidates - g.stroke.end))]
            out[(g.lexeme, g.provenance.trigger_start)] = float(nearest)
    return out


def test_a_speaker_whose_strokes_end_earlier_is_seen_ending_them_earlier() -> None:
    # ΔT_end = affiliate end − stroke end (§4.2): +0.25 s strokes end 0.5 s before −0.25 s ones
    early = _measured_main_stroke_ends(_script(_with_delta_t_end(_base(), 0.25)), 60)
    late = _measured_main_stroke_ends(_script(_with_delta_t_end(_base(), -0.25)), 60)
    common = sorted(set(early) & set(late))
    assert len(common) >= 5
    lead_s = np.array([late[k] - early[k] for k in common])
    assert float(np.median(lead_s)) == pytest.approx(0.5, abs=0.05)
