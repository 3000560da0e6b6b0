"""Timing completion (§6.2.1, eq. 7), after-strokes (§6.5, Fig. 13), §6.6 and Table VIII."""

from __future__ import annotations

import numpy as np
import pytest

from animator.lexicon.animation_lexicon import AfterStrokePose, AfterStrokeTiming
from animator.planning.after_strokes import (
    ZERO_OFFSET,
    after_stroke_times,
    limit_after_stroke,
)
from animator.planning.collar_offsets import (
    TABLE_VIII_BASE_OFFSET_DEG,
    collar_elevation_offset_rad,
)
from animator.planning.timing import complete_unit_timing, rotation_timing
from animator.planning.timing_adjust import DYNAMIC_TIMING, KINEMATIC_TIMING, TimingAdjust
from gesture_schemas.enums import Height, RestPose, RotationDirection
from gesture_schemas.script import RotationEvent
from gesture_tools.synthetic.scripts import gesture, script_of


def test_eq7_prep_starts_within_a_unit_and_after_rest() -> None:
    # unit 0: first gesture from rest (0.8 s), second with room (0.4 s), third squeezed
    g1 = gesture("Beat", 2.0, stroke_s=0.4)  # stroke starts 1.6
    g2 = gesture("Cup", 3.5, stroke_s=0.4)  # stroke starts 3.1, previous ends 2.0
    g3 = gesture("Calm", 3.9, stroke_s=0.2, start_s=3.5)  # stroke starts 3.7, previous ends 3.5
    g4 = gesture("Wipe", 8.0, stroke_s=0.4)  # next unit, starts 7.6
    units = complete_unit_timing(
        script_of([([g1, g2, g3], RestPose.AT_SIDE, 4.0), ([g4], RestPose.AT_SIDE, 8.5)])
    )
    t = [gt.prep_start_s for ut in units for gt in ut.gestures]
    assert t[0] == pytest.approx(max(1.6 - 0.8, 0.0))
    assert t[1] == pytest.approx(max(3.1 - 0.4, 2.0))
    assert t[2] == pytest.approx(max(3.7 - 0.4, 3.5))  # = lastStrokeEnd
    # retraction at 4.0; 3.6 s until the next stroke: 0.8 s each
    assert units[0].retraction_end_s == pytest.approx(4.8)
    assert t[3] == pytest.approx(7.6 - 0.8)


def test_transition_to_rest_and_the_next_prep_split_short_gaps() -> None:
    g1 = gesture("Beat", 2.0)
    g2 = gesture("Beat", 3.4, stroke_s=0.4)  # stroke starts 3.0, retraction at 2.0
    units = complete_unit_timing(
        script_of([([g1], RestPose.AT_SIDE, 2.0), ([g2], RestPose.CLASPED, 4.0)])
    )
    assert units[0].retraction_end_s == pytest.approx(2.5)  # 1.0 s split in two
    assert units[1].gestures[0].prep_start_s == pytest.approx(2.5)
    assert units[1].retraction_end_s == pytest.approx(4.8)  # the last one gets 0.8 s


def test_head_and_body_move_durations() -> None:
    rng = np.random.default_rng(2)
    starts = np.cumsum(rng.uniform(0.1, 1.5, 60))
    events = tuple(RotationEvent(direction=RotationDirection.LEFT, start=float(s)) for s in starts)
    head = rotation_timing(events, (0.2, 0.3), rng)
    body = rotation_timing(events, (0.5, 0.6), rng)
    for moves, (lo, hi) in ((head, (0.2, 0.3)), (body, (0.5, 0.6))):
        for i, m in enumerate(moves):
            gap = starts[i + 1] - starts[i] if i + 1 < len(starts) else np.inf
            assert m.duration_s <= min(hi, gap) + 1e-12
            assert m.duration_s >= min(lo, gap) - 1e-12
        clipped = [m.duration_s < lo for m in moves]
        assert any(clipped) and not all(clipped)


def test_after_stroke_times_fill_each_interval() -> None:
    timing = AfterStrokeTiming(prep_share=0.3, stroke_share=0.3, hold_share=0.4)
    ends = (2.0, 2.6, 2.75, 3.6)
    times = after_stroke_times(1.5, ends, timing)
    assert len(times) == 3
    for i, at in enumerate(times):
        e_prev, e_i = ends[i], ends[i + 1]
        d = e_i - e_prev
        hold = at.hold_end_s - e_prev
        prep = at.prep_end_s - at.hold_end_s
        stroke = at.stroke_end_s - at.prep_end_s
        assert at.stroke_end_s == e_i and min(hold, prep, stroke) > 0
        previous = e_prev - (ends[i - 1] if i > 0 else 1.5)
        wanted_hold = 0.4 * previous
        if d - 0.6 * d >= wanted_hold:  # enough time: the hold expands to fill it
            assert prep == pytest.approx(0.3 * d) and stroke == pytest.approx(0.3 * d)
        else:  # not enough: the average of wanted and available, prep and stroke shrink
            assert hold == pytest.approx(min(0.5 * (wanted_hold + 0.4 * d), d - 0.5 * 0.6 * d))
            assert prep == pytest.approx(stroke) and prep < 0.3 * d


def test_after_stroke_ranges_shrink_to_respect_the_velocity_limits() -> None:
    pose = AfterStrokePose(0.1, 0.0, 0.0, 1.0, 0.0, 0.0)
    fast = limit_after_stroke(pose, ZERO_OFFSET, 0.05)
    # §6.5 limits the average speeds but names no values; ours: 0.6 m/s and 5 rad/s
    assert fast.vertical_m / 0.05 == pytest.approx(0.6)
    assert fast.wrist_flexion_rad / 0.05 == pytest.approx(5.0)
    assert limit_after_stroke(pose, ZERO_OFFSET, 2.0) == pose


def test_dynamic_timing_rules_of_section_6_6() -> None:
    assert TimingAdjust() == KINEMATIC_TIMING
    assert KINEMATIC_TIMING.stroke_duration(0.8) == 0.8
    assert DYNAMIC_TIMING.pose_lead_s == 0.12 and DYNAMIC_TIMING.progressive_span_gain == 1.6
    for d_s in (0.1, 0.2, 0.4, 0.8, 1.5):
        assert DYNAMIC_TIMING.stroke_duration(d_s) == pytest.approx(min(d_s, max(0.15, d_s - 0.3)))
    for d_p in (0.05, 0.2, 0.4, 0.8):
        assert DYNAMIC_TIMING.prep_duration(d_p, 0.5) == pytest.approx(
            min(d_p, max(0.1, d_p - 0.15))
        )
    literal = TimingAdjust(shorten_phases=True, prep_rule_uses_stroke_duration=True)
    assert literal.prep_duration(0.8, 0.3) == pytest.approx(min(0.8, max(0.1, 0.3 - 0.15)))


def test_table_viii_collar_offsets() -> None:
    expected = {Height.ABOVE_HEAD: -5, Height.HEAD: -3, Height.SHOULDER: -1, Height.CHEST: 2,
                Height.ABDOMEN: 3, Height.BELT: 5, Height.BELOW_BELT: 7}  # fmt: skip
    assert dict(TABLE_VIII_BASE_OFFSET_DEG) == expected
    for h, deg in expected.items():
        # negative offsets raise the shoulder (+ elevation); scaled by the character's gain
        assert collar_elevation_offset_rad(h, 0.5) == pytest.approx(-np.radians(deg) * 0.5)
