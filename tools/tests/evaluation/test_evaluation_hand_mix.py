"""The stage figures of `hand_mix` on planted values: the lexeme-mix expectation splits by the
animated set as planted, annotated phrases count by their midpoint's window, and in the motion a
2H gesture's frames have both wrists active where an RH gesture's have one."""

from __future__ import annotations

from gesture_schemas.corpus import PhraseAnnotation
from gesture_schemas.enums import Handedness
from gesture_tools.evaluation.hand_mix import annotated, both_sides, frame_classes, lexeme_mix
from gesture_tools.synthetic.scripts import dense_script, with_hands


def test_lexeme_mix_weights_each_lexemes_hands_by_its_share() -> None:
    profile = (
        {"Cup": 0.25, "Beat": 0.75},
        {"Cup": {"2H": 1.0}, "Beat": {"RH": 0.8, "LH": 0.2}},
    )
    whole = lexeme_mix("all", *profile)
    assert abs(whole.two_handed - 0.25) < 1e-12
    assert abs(whole.shares["RH"] - 0.6) < 1e-12
    kept = lexeme_mix("kept", *profile, frozenset({"Cup"}))
    dropped = lexeme_mix("dropped", *profile, frozenset({"Cup"}), inside=False)
    assert (kept.two_handed, kept.count) == (1.0, 0.25)
    assert (dropped.two_handed, dropped.count) == (0.0, 0.75)


def test_annotated_phrases_count_by_their_midpoint() -> None:
    phrases = tuple(
        PhraseAnnotation(start=a, end=b, lexeme="Beat", handedness=h)
        for a, b, h in (
            (0.0, 2.0, Handedness.BOTH),
            (1.5, 2.9, Handedness.RH),
            (2.8, 4.0, Handedness.LH),
        )
    )
    first = annotated("first", phrases, ((0.0, 2.5),))
    assert first.count == 2 and first.two_handed == 0.5 and first.shares["RH"] == 0.5
    assert annotated("second", phrases, ((2.5, 5.0),)).shares["LH"] == 1.0


def test_two_handed_gestures_keep_both_wrists_active_in_the_motion() -> None:
    base = dense_script(12.0, 2, 4)
    both = with_hands(base, (Handedness.BOTH,))
    right = with_hands(base, (Handedness.RH,))
    two_h, _, _ = frame_classes([both], 15)
    _, one_h, _ = frame_classes([right], 15)
    assert two_h.share > 0.7 and two_h.both > 0.9
    assert one_h.share > 0.7 and one_h.both < 0.1
    assert both_sides([both]) == 1.0 and both_sides([right]) == 0.0
