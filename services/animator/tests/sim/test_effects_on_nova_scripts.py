"""Issue 14: what the dynamic mode adds, at the default tension, on scripts NOVA planned for novel
text (the committed fixtures of `tests/test_nova_scripts_for_animator.py`: one per speaker)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gesture_schemas import GestureScript
from gesture_tools.sim.effects_report import TENSION_LEVELS, EffectsTally, tally

FIXTURES = Path(__file__).parents[1] / "data" / "nova_scripts"
SCRIPTS = ("cooking-instructions.en.jl.json", "customer-support.en.mr.json")


@pytest.fixture(scope="module")
def measured() -> EffectsTally:
    """Both scripts realized kinematically and dynamically (lag compensation, the default)."""
    return tally([FIXTURES / name for name in SCRIPTS], compensations=("lag",))


def test_arms_dropped_to_the_side_swing_past_rest_where_the_kinematic_arm_stops_dead(
    measured: EffectsTally,
) -> None:
    """§6.6 / Table X: 'pendular arm sway when a character brings his arms to his side'."""
    drops, kinematic = measured.drops, measured.kinematic_drops
    assert len(drops) >= 5 and len(kinematic) == len(drops)
    assert np.median([d.overshoot_m for d in drops]) >= 0.015
    assert all(d.reversals >= 1 for d in drops)
    assert np.median([d.overshoot_m for d in kinematic]) < 0.002
    # ...and the swing dies down: where the rest lasts 2 s, by its end the wrist moves less
    # than half as far as it first swung past rest (a pendulum period is about a second) in
    # three quarters of them (at the low working tension the relaxed arm is softer and some
    # swings outlast 2 s: 5 of the 6 here, 52 of 62 drops settle over the evaluation texts)
    long_rests = [d for d in drops if d.rest_end_s - d.retraction_s >= 2.0]
    assert len(long_rests) >= 3
    assert sum(d.settled for d in long_rests) >= 0.75 * len(long_rests)


def test_stroke_ends_overshoot_at_the_elbow(
    measured: EffectsTally,
) -> None:
    """Table X: 'small oscillations/overshoot at the end of movements'; §6.6's tuning target
    is a two-degree elbow overshoot of the prototypical movement at the working tension, and
    the elbow's prototype is NOVA's median elbow stroke (22° in 0.33 s, target 1.5°). Over
    all 24 evaluation scripts the median is 1.42° (`effects_report`; issue 14 asks 1-3°), on
    these two scripts' 11 stroke ends 1.87°."""
    assert len(measured.elbow_dynamic_deg) >= 8
    assert 1.0 <= np.median(measured.elbow_dynamic_deg) <= 3.0
    assert np.median(measured.elbow_kinematic_deg) < 0.1


def test_chest_and_neck_respond_to_fast_arm_motion(measured: EffectsTally) -> None:
    """§6.6: 'the transfer of force from rapid arm movements into the torso'."""
    assert min(measured.torso_dynamic_deg) >= 0.5
    assert max(measured.torso_kinematic_deg) < 0.1


def test_relaxed_fingers_move_passively_with_the_swinging_hand(measured: EffectsTally) -> None:
    """§6.6: 'passive movements of the fingers'; the kinematic hand holds its relaxed shape."""
    assert np.median(measured.fingers_dynamic_deg) > np.median(measured.fingers_kinematic_deg) + 5
    assert np.median(measured.fingers_dynamic_deg) > 5.0


def test_the_wrists_leave_the_kinematic_path_during_gestures(measured: EffectsTally) -> None:
    """Issue 14: over all gesture phases the simulated wrists are on average at least 1.5 cm
    from the kinematic clip's (at the low working tension the arms smooth, lag and swing)."""
    assert np.mean(measured.wrist_distance_m) >= 0.015


def test_the_character_stands_with_planted_feet(measured: EffectsTally) -> None:
    assert max(measured.foot_drift_m) <= 0.01
    assert max(measured.hips_range_m) < 0.02


def test_stroke_ends_stay_in_time_with_the_script(measured: EffectsTally) -> None:
    """The median stroke end (NOVA's wrist-speed measure) within 60 ms of the script."""
    errors = measured.timing("lag")
    assert errors.size >= 15
    assert np.median(errors) <= 0.060


def test_the_tension_breakdown_pairs_each_scripted_stroke_end_of_both_clips(
    measured: EffectsTally,
) -> None:
    """The per-tension rows and the dynamic-minus-kinematic offset pair the same stroke end of
    the two clips: one row per scripted stroke end, its matched errors those of the timing."""
    scripted = 0
    for name in SCRIPTS:
        script = GestureScript.model_validate_json((FIXTURES / name).read_text("utf-8"))
        scripted += sum(1 + len(g.stroke.after_stroke_ends) for g in script.gestures() if g.stroke)
    kinematic, dynamic = measured.by_tension()
    assert kinematic.size == dynamic.size == scripted
    for errors, mode in ((kinematic, "kinematic"), (dynamic, "lag")):
        matched = np.sort(np.abs(errors[~np.isnan(errors)]))
        assert np.array_equal(matched, np.sort(measured.timing(mode)))
    assert sum(measured.by_tension(level)[1].size for level in TENSION_LEVELS.values()) == scripted
