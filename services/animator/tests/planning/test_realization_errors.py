"""Scripts the contract accepts but the animator cannot animate raise named errors."""

from __future__ import annotations

from types import MappingProxyType

import pytest

from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.character.character import load_character
from animator.character.hands import HandTable, load_hand_table
from animator.lexicon.animation_lexicon import load_animation_lexicon
from animator.planning.errors import (
    ContradictoryTimingError,
    HandshapeUnavailableError,
    LexemeNotAnimatedError,
    ScriptRealizationError,
)
from animator.planning.planner import plan_tracks, validate_for_animation
from gesture_schemas.enums import Handshape, RestPose
from gesture_tools.synthetic.scripts import gesture, script_of
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, ANIMATOR_PROBLEMS).status


def test_an_unanimated_lexeme_names_the_gesture_and_the_animated_ones() -> None:
    script = script_of([([gesture("Beat", 1.5), gesture("Grasp", 3.0)], RestPose.AT_SIDE, 3.2)])
    with pytest.raises(LexemeNotAnimatedError) as info:
        plan_tracks(script, load_character("default"), seed=0)
    message = str(info.value)
    assert "units[0].gestures[1].lexeme" in message and "Grasp" in message and "Cup" in message
    assert http_status(info.value) == 422
    assert isinstance(info.value, ScriptRealizationError)


def test_a_handshape_missing_from_the_hand_table_is_named() -> None:
    table = load_hand_table()
    shapes = {k: v for k, v in table.shapes_rad.items() if k != Handshape.PINCH.value}
    smaller = HandTable(table.dof_names, table.relaxed_rad, MappingProxyType(shapes),
                        table.left_indices, table.right_indices)  # fmt: skip
    script = script_of([([gesture("Beat", 1.5, handshape=Handshape.PINCH)], RestPose.AT_SIDE, 2.0)])
    with pytest.raises(HandshapeUnavailableError, match=r"units\[0\]\.gestures\[0\]\.handshape"):
        validate_for_animation(script, load_animation_lexicon(("base",)), smaller)
    validate_for_animation(script, load_animation_lexicon(("base",)), table)  # the full one is fine


def test_a_stroke_too_short_to_move_is_a_contradiction() -> None:
    script = script_of([([gesture("Beat", 1.5, stroke_s=0.005)], RestPose.AT_SIDE, 2.0)])
    with pytest.raises(ContradictoryTimingError, match=r"gestures\[0\]\.stroke\.duration"):
        plan_tracks(script, load_character("default"), seed=0)


def test_after_strokes_crammed_together_are_a_contradiction() -> None:
    g = gesture("Beat", 1.5, count=3, after_stroke_s=0.01)
    script = script_of([([g], RestPose.AT_SIDE, g.end)])
    with pytest.raises(ContradictoryTimingError, match=r"after_stroke_ends\[0\]"):
        plan_tracks(script, load_character("default"), seed=0)
