"""The stroke-end measure on motions whose stroke ends are known."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.stroke_timing import (
    movement_ends_s,
    nearest_within,
    scripted_stroke_ends,
    stroke_end_errors,
)
from gesture_tools.synthetic.profile import synthetic_profile
from gesture_tools.synthetic.speech import bench_speech
from nova.pipeline import generate_script
from nova.speech import SpeechAnalyzer

JOINTS = ("hips", "leftHand", "rightHand")
FPS = 60


def _wrist_path(times_s: np.ndarray, ends_s: list[float], lag_s: float = 0.0) -> np.ndarray:
    """(T, 3) positions: a smooth 0.4 s movement ending (speed 0) at each end + lag, at rest
    in between; each movement goes the other way along x."""
    x = np.zeros_like(times_s)
    position = 0.0
    for k, end in enumerate(ends_s):
        end = end + lag_s
        start = end - 0.4
        u = np.clip((times_s - start) / 0.4, 0.0, 1.0)
        step = (0.3 if k % 2 == 0 else -0.3) * (3 * u**2 - 2 * u**3)  # zero speed at both ends
        x = np.where(times_s >= start, position + step, x)
        position += 0.3 if k % 2 == 0 else -0.3
    return np.stack((x, np.zeros_like(x), np.full_like(x, 1.2)), axis=-1)


def test_movement_ends_are_found_well_within_a_frame() -> None:
    times = np.arange(0, 8.0, 1 / FPS)
    ends = [1.013, 2.5, 3.71, 5.25]
    path = _wrist_path(times, ends)
    speed = np.linalg.norm(np.diff(path, axis=0), axis=-1) * FPS
    found = movement_ends_s(speed, FPS)
    assert len(found) == len(ends)
    # a third of a frame (16.7 ms); the few ms left come from the curvature of the speed
    assert np.max(np.abs(found - ends)) < 0.0055


def test_a_hand_reversing_ends_its_movement_at_the_reversal() -> None:
    times = np.arange(0, 4.0, 1 / FPS)
    zero = np.zeros_like(times)
    path = np.stack((np.sin(2 * np.pi * 0.5 * (times - 1.234)), zero, zero), axis=-1)
    speed = np.linalg.norm(np.diff(path, axis=0), axis=-1) * FPS
    found = movement_ends_s(speed, FPS)
    # sin reverses (speed 0) at t = 1.234 ± 0.5 + k: every reversal inside the 4 s is found
    assert found == pytest.approx([0.734, 1.734, 2.734, 3.734], abs=0.002)


def test_jitter_while_at_rest_is_no_movement_end() -> None:
    rng = np.random.default_rng(0)
    speed = np.abs(rng.normal(0.0, 0.01, 600))  # a resting hand, 1 cm/s noise
    assert len(movement_ends_s(speed, FPS)) == 0


def test_nearest_within_matches_brute_force() -> None:
    rng = np.random.default_rng(1)
    candidates = np.sort(rng.uniform(0, 10, 25))
    targets = rng.uniform(-1, 11, 200)
    got = nearest_within(candidates, targets, 0.4)
    for target, value in zip(targets, got, strict=True):
        best = candidates[np.argmin(np.abs(candidates - target))] - target
        expected = best if abs(best) <= 0.4 else np.nan
        assert value == pytest.approx(expected, nan_ok=True)


@pytest.fixture(scope="module")
def script() -> GestureScript:
    return generate_script(bench_speech(), synthetic_profile(), SpeechAnalyzer.load(), seed=4)


def _clip_of(script: GestureScript, lag_s: float) -> np.ndarray:
    """(T, 3, 3) positions whose wrists end a movement at each scripted stroke end + lag."""
    times = np.arange(0, script.duration + 2.0, 1 / FPS)
    ends = scripted_stroke_ends(script)
    left = [t for h, t in ends if h in ("LH", "2H")]
    right = [t for h, t in ends if h in ("RH", "2H")]
    hips = np.zeros((len(times), 3))
    return np.stack(
        (hips, _wrist_path(times, left, lag_s), _wrist_path(times, right, lag_s)), axis=1
    )


@pytest.mark.parametrize("lag_s", [0.0, 0.08, -0.05])
def test_a_lagging_motion_shows_its_lag(script: GestureScript, lag_s: float) -> None:
    ends = scripted_stroke_ends(script)
    assert len(ends) >= 5
    # Keep stroke ends at least 0.45 s apart per hand so the synthetic movements do not overlap.
    result = stroke_end_errors(script, _clip_of(script, lag_s), JOINTS, FPS)
    assert result.scripted == len(ends)
    assert result.unmatched <= len(ends) // 4
    assert np.median(result.errors_s) == pytest.approx(lag_s, abs=0.005)


def test_a_clip_without_wrists_is_refused(script: GestureScript) -> None:
    with pytest.raises(ValueError, match="no joint"):
        stroke_end_errors(script, np.zeros((10, 2, 3)), ("hips", "head"), FPS)
