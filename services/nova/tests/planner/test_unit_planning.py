"""Unit planning (§5.2.4): timing rules, preparations, samples, multi-strokes, holds, rests."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_schemas.enums import Handedness, Handshape, PhaseStructure, RestPose
from gesture_schemas.profile import MeanStd, RetractionThresholds
from nova.planner.frames import CandidateFrame, HandednessChoice, SelectedFrame, SpecifiedFrame
from nova.planner.graph import Arc, ArcKind, build_graph
from nova.planner.positions import position_distance
from nova.planner.unit_planning import (
    MIN_AFTER_STROKE_S,
    MIN_PREPARATION_S,
    PlanningContext,
    plan_units,
    retraction_pose,
)

WORDS = " ".join(f"w{i}" for i in range(40))


def frame(lexeme: str, start: int, end: int, hand: str = "RH") -> SpecifiedFrame:
    tag = Arc(start, end, ArcKind.TAG, "TOTALITY")
    candidate = CandidateFrame(
        lexeme, tag, Arc(start, end, ArcKind.GESTURE, lexeme), "lexical-affiliate", 0.5
    )
    return SpecifiedFrame(
        SelectedFrame(candidate, "^", 0.3, 0.42),
        HandednessChoice(Handedness(hand), 0.4, 0.45, 0.5, 0.5),
        Handshape.OPEN_RELAXED,
    )


def run(profile, speech_maker, analyzer, units, seed=0, words=WORDS):
    speech = speech_maker([words])
    graph = build_graph(speech, analyzer.analyze([w.text for w in speech.words], "en"))
    ctx = PlanningContext(graph=graph, profile=profile, rng=np.random.default_rng(seed))
    return graph, ctx, plan_units(ctx, [tuple(u) for u in units])


def with_stats(profile, table: str, lexeme: str, mean: float, std: float):
    stats = dict(getattr(profile, table))
    stats[lexeme] = MeanStd(mean=mean, std=std, n=10)
    return profile.model_copy(update={table: stats})


def test_main_stroke_ends_at_the_trigger_end_minus_delta_t_end_minus_0_3(
    profile, speech_maker, analyzer
) -> None:
    graph, _, units = run(profile, speech_maker, analyzer, [[frame("Cup", 3, 5)]])
    (gesture,) = units[0].gestures
    delta = profile.delta_t_end["Cup"].mean
    assert gesture.stroke is not None
    assert gesture.stroke.end == pytest.approx(graph.end_s(Arc(3, 5, ArcKind.WORD)) - delta - 0.3)
    assert gesture.stroke_end_offset_s == pytest.approx(-delta - 0.3)
    # the unit's first gesture is prepared with a random sample of its lexeme and handedness
    assert gesture.phase_structure is PhaseStructure.PREP_STROKE
    assert gesture.sample_choice == "random"
    assert (gesture.sample.lexeme, gesture.sample.handedness) == ("Cup", Handedness.RH)
    assert gesture.stroke.duration == gesture.sample.stroke_duration
    # a full preparation lasts 0.5 s, as both preparations of the paper's appendix
    assert gesture.start_s == pytest.approx(gesture.stroke.start - 0.5)
    assert gesture.end_s == gesture.stroke.end and gesture.notes == ()
    assert units[0].retraction_start_s == gesture.end_s
    assert units[0].retraction_pose is RestPose.IN_POCKETS  # the last unit


def test_a_gesture_with_room_is_prepared_and_the_previous_one_holds(
    profile, speech_maker, analyzer
) -> None:
    _, _, units = run(profile, speech_maker, analyzer, [[frame("Cup", 1, 2), frame("Cup", 8, 9)]])
    first, second = units[0].gestures
    assert first.phase_structure is PhaseStructure.PREP_STROKE_HOLD
    assert second.phase_structure is PhaseStructure.PREP_STROKE
    assert second.sample_choice == "random"
    assert first.hold is not None and first.stroke is not None and second.stroke is not None
    assert first.hold.start == first.stroke.last_end
    assert first.end_s == second.start_s == pytest.approx(second.stroke.start - 0.5)
    assert second.stroke.start - first.stroke.last_end > 0.5


def test_without_room_the_sample_best_matching_the_previous_end_is_taken(
    profile, speech_maker, analyzer
) -> None:
    # All Cup samples right-handed, so the pool has three candidates to match.
    db = tuple(
        s.model_copy(update={"handedness": Handedness.RH}) if s.lexeme == "Cup" else s
        for s in profile.gesture_db
    )
    case = profile.model_copy(update={"gesture_db": db})
    for seed in range(20):
        _, _, units = run(
            case,
            speech_maker,
            analyzer,
            [[frame("PointingPerson", 2, 3), frame("Cup", 3, 4)]],
            seed,
        )
        first, second = units[0].gestures
        assert second.phase_structure in (PhaseStructure.STROKE, PhaseStructure.STROKE_HOLD)
        assert second.sample_choice == "best-match"
        pool = [s for s in db if s.lexeme == "Cup"]
        distances = [position_distance(first.end_position, s.start_position) for s in pool]
        assert position_distance(first.end_position, second.sample.start_position) == min(distances)
        assert second.start_s == second.stroke.start >= first.stroke.last_end
        if second.notes:
            assert "shortened" in second.notes[0] or "moved" in second.notes[0]


def test_independent_holds_start_at_the_word_start_minus_delta_t_start_minus_0_3(
    profile, speech_maker, analyzer
) -> None:
    db = tuple(
        s for s in profile.gesture_db if not (s.lexeme == "RaisedIndexfinger" and s.kind == "s")
    )
    case = profile.model_copy(update={"gesture_db": db})
    graph, _, units = run(case, speech_maker, analyzer, [[frame("RaisedIndexfinger", 4, 5)]])
    (gesture,) = units[0].gestures
    assert gesture.phase_structure is PhaseStructure.PREP_HOLD and gesture.stroke is None
    assert gesture.hold is not None and gesture.hold.position == gesture.sample.start_position
    delta = case.delta_t_start["RaisedIndexfinger"].mean
    assert gesture.hold.start == pytest.approx(graph.start_s(Arc(4, 5, ArcKind.WORD)) - delta - 0.3)
    assert gesture.hold.duration == gesture.sample.hold_duration
    assert gesture.start_s == pytest.approx(gesture.hold.start - 0.5)


@pytest.mark.parametrize("seed", range(30))
def test_after_strokes_end_at_word_ends_minus_0_12(seed, profile, speech_maker, analyzer) -> None:
    graph, _, units = run(profile, speech_maker, analyzer, [[frame("Fist", 2, 3, "2H")]], seed)
    (gesture,) = units[0].gestures
    stroke = gesture.stroke
    assert stroke is not None and stroke.count == 1 + len(stroke.after_stroke_ends)
    targets = graph.word_ends_s - 0.12  # §5.2.4
    previous = stroke.end
    for end in stroke.after_stroke_ends:
        assert np.isclose(targets, end, atol=1e-12).any()
        assert end - previous >= MIN_AFTER_STROKE_S - 1e-12
        # the earliest word end that leaves the minimum after-stroke duration
        assert not ((targets >= previous + MIN_AFTER_STROKE_S) & (targets < end - 1e-12)).any()
        previous = end
    assert gesture.end_s == stroke.last_end


def test_some_multi_strokes_are_drawn_for_a_lexeme_with_many_strokes(
    profile, speech_maker, analyzer
) -> None:
    counts = set()
    for seed in range(30):
        _, _, units = run(profile, speech_maker, analyzer, [[frame("Fist", 2, 3, "2H")]], seed)
        stroke = units[0].gestures[0].stroke
        assert stroke is not None
        counts.add(stroke.count)
    assert counts > {1} and max(counts) >= 3
    _, _, units = run(profile, speech_maker, analyzer, [[frame("Cup", 2, 3)]], 0)
    assert units[0].gestures[0].stroke.count == 1  # μ = 1.1 is below the 1.2 threshold


def test_multi_strokes_above_1_8_move_the_next_gesture_back_within_its_std(
    profile, speech_maker, analyzer
) -> None:
    case = with_stats(profile, "strokes", "Beat", 2.6, 0.0)  # always round(2.6) = 3 strokes
    case = with_stats(case, "delta_t_end", "Cup", 0.2, 10.0)
    _, ctx, units = run(case, speech_maker, analyzer, [[frame("Beat", 2, 3), frame("Cup", 4, 5)]])
    beat, cup = units[0].gestures
    assert beat.stroke is not None and cup.stroke is not None
    assert beat.stroke.count == 3 and not ctx.dropped
    shift = cup.stroke_end_offset_s - (-0.2 - 0.3)
    assert 0 < shift <= 10.0 and any("later" in note for note in cup.notes)
    assert cup.stroke.start == pytest.approx(beat.stroke.last_end)


def test_or_eliminate_it_in_favour_of_the_multi_strokes(profile, speech_maker, analyzer) -> None:
    case = with_stats(profile, "strokes", "Beat", 2.6, 0.0)
    case = with_stats(case, "delta_t_end", "Cup", 0.2, 0.0)
    _, ctx, units = run(
        case,
        speech_maker,
        analyzer,
        [[frame("Beat", 2, 3), frame("Cup", 4, 5), frame("Cup", 12, 13)]],
    )
    beat, later = units[0].gestures
    assert beat.stroke is not None and beat.stroke.count == 3
    assert [d.reason for d in ctx.dropped] == ["eliminated in favour of the previous multi-strokes"]
    assert ctx.dropped[0].frame.arc.start_word == 4 and later.frame.arc.start_word == 12


def test_multi_strokes_below_1_8_keep_only_what_fits(profile, speech_maker, analyzer) -> None:
    case = with_stats(profile, "strokes", "Beat", 1.5, 0.0)  # round(1.5) = 2 strokes
    _, ctx, units = run(case, speech_maker, analyzer, [[frame("Beat", 2, 3), frame("Cup", 3, 4)]])
    beat, cup = units[0].gestures
    assert not ctx.dropped
    assert all("later" not in note for note in cup.notes)
    assert beat.stroke is not None and beat.stroke.count == 1
    assert beat.notes == ("2 strokes drawn, 1 fit",)


def test_a_stroke_that_cannot_follow_in_time_is_moved_within_its_std_or_dropped(
    profile, speech_maker, analyzer
) -> None:
    # Wipe (ΔT_end -0.1) on word 2 ends its stroke 0.25 s after Fist (ΔT_end 0.5) on word 3 would.
    tight = with_stats(profile, "delta_t_end", "Fist", 0.5, 0.25)
    _, ctx, units = run(tight, speech_maker, analyzer, [[frame("Wipe", 2, 3), frame("Fist", 3, 4)]])
    assert [g.frame.lexeme for g in units[0].gestures] == ["Wipe"]
    assert [d.reason for d in ctx.dropped] == ["collides with the previous gesture"]
    loose = with_stats(profile, "delta_t_end", "Fist", 0.5, 1.0)
    _, ctx, units = run(loose, speech_maker, analyzer, [[frame("Wipe", 2, 3), frame("Fist", 3, 4)]])
    wipe, fist = units[0].gestures
    assert not ctx.dropped and fist.stroke is not None and wipe.stroke is not None
    assert fist.stroke.start == pytest.approx(wipe.stroke.last_end)
    assert fist.stroke.duration == pytest.approx(0.1) and "later" in fist.notes[-1]


def test_retraction_pose_goes_by_the_gap_to_the_next_unit() -> None:
    thresholds = RetractionThresholds(clasped_below=2.0, in_pockets_above=5.0)
    assert retraction_pose(1.9, thresholds) is RestPose.CLASPED
    assert retraction_pose(2.0, thresholds) is RestPose.AT_SIDE
    assert retraction_pose(5.0, thresholds) is RestPose.AT_SIDE
    assert retraction_pose(5.1, thresholds) is RestPose.IN_POCKETS
    assert retraction_pose(None, thresholds) is RestPose.IN_POCKETS


def test_units_are_planned_in_order_without_overlap_and_retract_by_gap(
    profile, speech_maker, analyzer
) -> None:
    plan = [
        [frame("Cup", 1, 2)],
        [frame("Wipe", 6, 7, "2H")],
        [frame("Cup", 24, 25)],
        [frame("Cup", 39, 40)],
    ]
    _, _, units = run(profile, speech_maker, analyzer, plan)
    thresholds = profile.retraction_thresholds
    for index, unit in enumerate(units):
        assert unit.retraction_start_s == unit.end_s
        if index + 1 < len(units):
            gap = units[index + 1].start_s - unit.end_s
            assert gap >= 0
            assert unit.retraction_pose is retraction_pose(gap, thresholds)
    poses = [u.retraction_pose for u in units]
    assert poses[0] is RestPose.CLASPED and RestPose.IN_POCKETS in poses[1:]


def _all_cup_right_handed(profile):
    db = tuple(
        s.model_copy(update={"handedness": Handedness.RH}) if s.lexeme == "Cup" else s
        for s in profile.gesture_db
    )
    return profile.model_copy(update={"gesture_db": db}), [s for s in db if s.lexeme == "Cup"]


def test_a_prepared_gesture_takes_a_random_sample_of_its_pool(
    profile, speech_maker, analyzer
) -> None:
    case, pool = _all_cup_right_handed(profile)
    drawn = set()
    for seed in range(40):
        _, _, units = run(case, speech_maker, analyzer, [[frame("Cup", 3, 5)]], seed)
        (gesture,) = units[0].gestures
        assert gesture.phase_structure.has_preparation and gesture.sample_choice == "random"
        drawn.add(gesture.sample.index)
    # every sample of the lexeme and handedness is drawn, and nothing else
    assert drawn == {s.index for s in pool}


def test_a_units_first_gesture_is_always_prepared_even_without_half_a_second(
    profile, speech_maker, analyzer
) -> None:
    # The same two gestures, 0.35 s of words apart: in one unit the second follows directly
    # (no room for a preparation); as the first gesture of its own unit it is prepared anyway,
    # in the room there is.
    together = run(profile, speech_maker, analyzer, [[frame("Cup", 1, 2), frame("Cup", 2, 3)]])[2]
    first, second = together[0].gestures
    assert first.stroke is not None and second.stroke is not None
    room_s = second.stroke.start - first.stroke.last_end
    assert room_s <= 0.5 and not second.phase_structure.has_preparation
    apart = run(profile, speech_maker, analyzer, [[frame("Cup", 1, 2)], [frame("Cup", 2, 3)]])[2]
    assert len(apart) == 2
    (lead,) = apart[0].gestures
    (follower,) = apart[1].gestures
    assert follower.phase_structure is PhaseStructure.PREP_STROKE
    assert follower.sample_choice == "random" and follower.stroke is not None
    preparation_s = follower.stroke.start - follower.start_s
    assert MIN_PREPARATION_S - 1e-9 <= preparation_s < 0.5
    assert follower.start_s >= lead.end_s - 1e-9
