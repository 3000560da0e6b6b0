"""The motion observer: features of synthetic motions with a known answer, and its tests.

Identical speakers give exactly 0.5, a speaker against a shuffled copy of itself is at chance,
a planted difference in one feature is found, and the features of a real kinematic clip (the
animator's core in this process) are finite and within their ranges.
"""

from __future__ import annotations

import numpy as np
import pytest

from gesture_tools.evaluation.motion_features import (
    MOTION_FEATURES,
    MotionFeatures,
    motion_features,
)
from gesture_tools.evaluation.motion_observer import learn_observers
from gesture_tools.evaluation.motion_study import clip_features
from gesture_tools.evaluation.recognizability import LabelledScript, recognizability
from gesture_tools.synthetic.scripts import dense_script

NAMES = ("hips", "leftUpperArm", "leftHand", "rightHand", "leftShoulder", "rightShoulder")
FPS = 15
SHOULDER_Z_M = 0.45


def _motion(duration_s: float, left=None, right=None) -> np.ndarray:
    """(T, 6, 3), facing +X: hips at 1 m, shoulder 0.45 m above; wrists hang at the sides
    unless given a function t -> (T, 3) offset from the hips."""
    t = np.arange(int(duration_s * FPS) + 1) / FPS
    out = np.zeros((len(t), len(NAMES), 3))
    out[:, 0] = (0.0, 0.0, 1.0)
    out[:, 1] = (0.0, 0.2, 1.0 + SHOULDER_Z_M)
    out[:, 4] = (0.0, 0.1, 1.0 + SHOULDER_Z_M)
    out[:, 5] = (0.0, -0.1, 1.0 + SHOULDER_Z_M)
    rest_l, rest_r = np.array([0.0, 0.25, -0.1]), np.array([0.0, -0.25, -0.1])
    out[:, 2] = out[:, 0] + (rest_l if left is None else left(t))
    out[:, 3] = out[:, 0] + (rest_r if right is None else right(t))
    return out


def _beating(frequency_hz: float, side_m: float):
    def f(t: np.ndarray) -> np.ndarray:
        z = 0.3 + 0.1 * np.sin(2 * np.pi * frequency_hz * t)
        return np.stack([np.full_like(t, 0.35), np.full_like(t, side_m), z], axis=1)

    return f


def test_a_still_clip_is_all_rest() -> None:
    f = motion_features(_motion(10.0), NAMES, FPS)
    values = dict(zip(MOTION_FEATURES, f.values, strict=True))
    assert values["rest_share"] == 1.0
    assert values["excursions_per_min"] == 0.0 and values["peaks_per_min"] == 0.0
    assert f.gesture_count == 0


def test_a_left_hand_beating_at_one_hertz() -> None:
    f = motion_features(_motion(30.0, left=_beating(1.0, 0.2)), NAMES, FPS)
    values = dict(zip(MOTION_FEATURES, f.values, strict=True))
    assert values["rest_share"] == 0.0
    assert values["left_bias"] == 1.0 and values["both_share"] == 0.0
    # the speed of z = 0.1 sin(2π t) peaks twice a period: 120 per minute
    assert values["peaks_per_min"] == pytest.approx(120.0, rel=0.05)
    assert values["height"] == pytest.approx(0.3 / SHOULDER_Z_M, rel=0.05)
    assert values["forward_m"] == pytest.approx(0.35)


def test_both_hands_active_measure_the_width() -> None:
    f = motion_features(
        _motion(10.0, left=_beating(1.0, 0.3), right=_beating(1.0, -0.3)), NAMES, FPS
    )
    values = dict(zip(MOTION_FEATURES, f.values, strict=True))
    assert values["both_share"] == 1.0 and values["left_bias"] == 0.0
    assert values["width_m"] == pytest.approx(0.6)


def _features(rng: np.random.Generator, n: int, shift: float = 0.0) -> list[MotionFeatures]:
    base = np.linspace(0.2, 1.0, len(MOTION_FEATURES))
    out = []
    for _ in range(n):
        x = base + 0.1 * rng.standard_normal(len(MOTION_FEATURES))
        x[5] += shift  # both_share
        out.append(MotionFeatures(values=tuple(float(v) for v in x), duration_s=30.0))
    return out


def _pairs(a: list[MotionFeatures], b: list[MotionFeatures]):
    return [
        item
        for k, (x, y) in enumerate(zip(a, b, strict=True))
        for item in (LabelledScript("a", f"t{k}", x), LabelledScript("b", f"t{k}", y))
    ]


def test_identical_speakers_give_exactly_one_half() -> None:
    rng = np.random.default_rng(0)
    training = _features(rng, 10)
    observers = learn_observers({"a": training, "b": training})
    result = recognizability(_pairs(_features(rng, 40), _features(rng, 40)), observers)
    assert result.single_accuracy == 0.5 and result.pair_accuracy == 0.5


def test_a_speaker_against_a_shuffled_copy_of_itself_is_at_chance() -> None:
    rng = np.random.default_rng(1)
    pool = _features(rng, 20)
    order = rng.permutation(20)
    observers = learn_observers(
        {"a": [pool[k] for k in order[:10]], "b": [pool[k] for k in order[10:]]}
    )
    result = recognizability(_pairs(_features(rng, 200), _features(rng, 200)), observers)
    assert 0.4 <= result.single_accuracy <= 0.6
    assert 0.35 <= result.pair_accuracy <= 0.65


def test_a_planted_difference_in_one_feature_is_found() -> None:
    rng = np.random.default_rng(2)
    observers = learn_observers({"a": _features(rng, 10), "b": _features(rng, 10, shift=0.3)})
    result = recognizability(_pairs(_features(rng, 100), _features(rng, 100, 0.3)), observers)
    assert result.single_accuracy > 0.8 and result.pair_accuracy > 0.9


def _turned(positions_w: np.ndarray, yaw_rad: float) -> np.ndarray:
    """positions_w (T, J, 3) with the whole body turned by yaw_rad about the vertical through
    the first frame's hips, and moved 2 m along world +Y (somewhere else in the room)."""
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    turn = np.array(((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))
    pivot = positions_w[0, 0] * np.array((1.0, 1.0, 0.0))
    out: np.ndarray = (positions_w - pivot) @ turn.T + pivot + np.array((0.0, 2.0, 0.0))
    return out


def _low_two_handed(t: np.ndarray, side_m: float) -> np.ndarray:
    """A low 2H beat in front of the hips: below the height line, active only by its reach
    (0.35 m forward against ACTIVE_FORWARD_M's 0.3)."""
    z = 0.05 + 0.05 * np.sin(2 * np.pi * t)
    return np.stack([np.full_like(t, 0.35), np.full_like(t, side_m), z], axis=1)


def test_a_body_turned_by_30_degrees_gives_the_same_features_in_the_body_frame() -> None:
    """A whole body turned 30° about the vertical (the speaker facing elsewhere) makes the same
    gestures in its gesture space: the body frame gives the unturned features; world axes do
    not (the far wrist of a low 2H beat drops behind the world-axis reach line)."""
    motion = _motion(
        10.0, left=lambda t: _low_two_handed(t, 0.15), right=lambda t: _low_two_handed(t, -0.15)
    )
    turned = _turned(motion, np.radians(30.0))
    straight = motion_features(motion, NAMES, FPS, "body")
    assert motion_features(turned, NAMES, FPS, "body").values == pytest.approx(straight.values)
    assert straight.values == pytest.approx(motion_features(motion, NAMES, FPS, "world").values)
    both = MOTION_FEATURES.index("both_share")
    assert straight.values[both] == pytest.approx(1.0)
    # in world axes the turned left wrist reaches 0.35 cos 30° - 0.15 sin 30° = 0.23 m < 0.3 m
    assert motion_features(turned, NAMES, FPS, "world").values[both] == pytest.approx(0.0)


def test_the_body_frame_follows_a_torso_that_turns_during_the_clip() -> None:
    """A torso that turns from 0° to 30° over the clip, wrists carried with it: the body frame
    sees still gestures (the unturned features), world axes a moving one."""
    motion = _motion(
        10.0, left=lambda t: _low_two_handed(t, 0.15), right=lambda t: _low_two_handed(t, -0.15)
    )
    yaw = np.radians(np.linspace(0.0, 30.0, len(motion)))
    turning = np.stack([_turned(motion[k : k + 1], yaw[k])[0] for k in range(len(motion))])
    straight = motion_features(motion, NAMES, FPS, "body").values
    assert motion_features(turning, NAMES, FPS, "body").values == pytest.approx(straight)
    assert motion_features(turning, NAMES, FPS, "world").values != pytest.approx(straight)


def test_an_unknown_frame_is_refused() -> None:
    with pytest.raises(ValueError, match="frame must be one of"):
        motion_features(_motion(1.0), NAMES, FPS, "room")  # type: ignore[arg-type]


def test_the_features_of_a_real_kinematic_clip() -> None:
    script = dense_script(20.0, 3, 8)
    f = clip_features(script, FPS)
    values = dict(zip(MOTION_FEATURES, f.values, strict=True))
    assert all(np.isfinite(f.values))
    assert 0.0 <= values["rest_share"] < 1.0
    assert values["excursions_per_min"] > 0 and values["peaks_per_min"] > 0
    assert f.duration_s == pytest.approx(script.duration, abs=1.0 / FPS + 1.0)


def test_a_clip_without_body_rotations_measures_the_same_in_both_frames() -> None:
    """The re-creations carry no §5.3 body rotations: the animator's unturned torso faces +X
    with its shoulders along Y, so the body frame gives them their world-axis figures, and
    only clips whose torso turns are measured differently."""
    script = dense_script(20.0, 3, 8)
    assert script.body_rotations
    still = script.model_copy(update={"body_rotations": []})
    assert clip_features(still, FPS, "units", "body") == clip_features(still, FPS, "units", "world")
    turned = clip_features(script, FPS, "units", "body")
    assert turned != clip_features(script, FPS, "units", "world")


def test_the_rest_shares_tell_clasped_hands_from_hands_at_the_sides() -> None:
    clasped = motion_features(
        _motion(10.0, left=lambda t: np.tile((0.2, 0.04, 0.0), (len(t), 1)),
                right=lambda t: np.tile((0.2, -0.04, 0.0), (len(t), 1))),
        NAMES, FPS,
    )  # fmt: skip
    at_sides = motion_features(_motion(10.0), NAMES, FPS)  # wrists 0.5 m apart
    c = dict(zip(MOTION_FEATURES, clasped.values, strict=True))
    s = dict(zip(MOTION_FEATURES, at_sides.values, strict=True))
    assert c["rest_share"] == 1.0 and s["rest_share"] == 1.0
    assert (c["rest_together_share"], c["rest_apart_share"]) == (1.0, 0.0)
    assert (s["rest_together_share"], s["rest_apart_share"]) == (0.0, 1.0)


def test_two_hands_that_rise_one_frame_apart_have_no_hand_bias() -> None:
    """A 2H clip is not left-handed because its left wrist crosses the activity line a frame
    before the right one (the bias is over all active frames)."""
    late = 1.0 / FPS
    f = motion_features(
        _motion(10.0, left=_beating(1.0, 0.3),
                right=lambda t: np.where((t >= late)[:, None], _beating(1.0, -0.3)(t),
                                         np.array([0.0, -0.25, -0.1]))),
        NAMES, FPS,
    )  # fmt: skip
    values = dict(zip(MOTION_FEATURES, f.values, strict=True))
    assert abs(values["left_bias"]) < 0.02
