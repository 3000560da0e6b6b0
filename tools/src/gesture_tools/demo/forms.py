"""Where the hands are: Table III positions, trajectory and 2H hand separation per gesture.

Each lexeme has position tendencies for the start and the end of its stroke (or the start of
its independent hold) in ``lexeme_forms.json``. A gesture draws each of the four Table III
dimensions from its lexeme's weights, multiplied by a proximity kernel
``exp(-κ · |rank - rank_near|)`` on the ordered intervals when it must stay near a reference:

* a gesture *without* preparation starts where the previous gesture ended (the hands are
  already there; §5.2.4 picks "a sample whose start location best matches the end location of
  G_{i-1}"): κ = :data:`CHAIN_KAPPA` around the previous end position;
* a stroke whose lexeme gives no separate end tendency ends near its start:
  κ = :data:`SAME_TENDENCY_KAPPA`.

For 2H gestures the palm distance is drawn as a multiple of the shoulder width (§4.1.2: the
shoulder width normalizes hand separation) and written, like ANVIL's 2D points, in screen
pixels; the positions carry the normalized value.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import TypeVar

import numpy as np

from gesture_schemas.enums import Distance, Handedness, Height, Inclination, Radial, Trajectory
from gesture_schemas.position import Position
from gesture_tools.demo.sampling import draw_categorical, draw_positive_normal
from gesture_tools.demo.spec import LexemeForm, Normal, PositionTendency

CHAIN_KAPPA = 1.5
SAME_TENDENCY_KAPPA = 1.0
SCREEN_DECIMALS = 1
"""Screen distances are written in tenths of a pixel."""
SEPARATION_DECIMALS = 3

_Interval = TypeVar("_Interval", bound=StrEnum)


@dataclass(frozen=True)
class GestureForm:
    """The form attributes of Table IV for one gesture.

    Attributes:
        location_1: position at the stroke's (or independent hold's) start.
        location_2: position at the stroke's end; ``None`` for h-gestures.
        shoulder_width: screen pixels; 2H only.
        hand_separation_1, hand_separation_2: palm distance in screen pixels; 2H only
            (``hand_separation_2`` only for s-gestures).
    """

    trajectory: Trajectory
    location_1: Position
    location_2: Position | None
    shoulder_width: float | None
    hand_separation_1: float | None
    hand_separation_2: float | None


def _draw_interval(
    rng: np.random.Generator,
    weights: Mapping[_Interval, float],
    order: type[_Interval],
    near: _Interval | None,
    kappa: float,
) -> _Interval:
    ranks = list(order)
    adjusted = dict(weights)
    if near is not None:
        anchor = ranks.index(near)
        adjusted = {
            k: w * float(np.exp(-kappa * abs(ranks.index(k) - anchor))) for k, w in weights.items()
        }
    return draw_categorical(rng, adjusted)


def _draw_position(
    rng: np.random.Generator,
    tendency: PositionTendency,
    near: Position | None,
    kappa: float,
    separation: float | None,
) -> Position:
    return Position(
        height=_draw_interval(rng, tendency.height, Height, near.height if near else None, kappa),
        distance=_draw_interval(
            rng, tendency.distance, Distance, near.distance if near else None, kappa
        ),
        radial=_draw_interval(rng, tendency.radial, Radial, near.radial if near else None, kappa),
        inclination=_draw_interval(
            rng, tendency.inclination, Inclination, near.inclination if near else None, kappa
        ),
        hand_separation=separation,
    )


def _screen(rng: np.random.Generator, law: Normal, shoulder_width: float) -> tuple[float, float]:
    """A palm distance as (screen pixels, normalized by the shoulder width)."""
    screen = round(draw_positive_normal(rng, law) * shoulder_width, SCREEN_DECIMALS)
    return screen, round(screen / shoulder_width, SEPARATION_DECIMALS)


def draw_form(
    form: LexemeForm,
    hand: Handedness,
    hold_gesture: bool,
    previous_end: Position | None,
    shoulder_width: Normal,
    rng: np.random.Generator,
) -> GestureForm:
    """Positions, trajectory and separations of one gesture.

    Args:
        previous_end: where the previous gesture of the unit ended, when this gesture has no
            preparation; ``None`` otherwise.
        shoulder_width: the speaker's shoulder width on screen (pixels).
    """
    trajectory = Trajectory.CURVED if rng.random() < form.curved else Trajectory.STRAIGHT
    width: float | None = None
    screen_1 = screen_2 = normalized_1 = normalized_2 = None
    if hand is Handedness.BOTH:
        width = round(draw_positive_normal(rng, shoulder_width), SCREEN_DECIMALS)
        screen_1, normalized_1 = _screen(rng, form.separation_start, width)
        if not hold_gesture:
            screen_2, normalized_2 = _screen(
                rng, form.separation_end or form.separation_start, width
            )
    location_1 = _draw_position(rng, form.start, previous_end, CHAIN_KAPPA, normalized_1)
    location_2: Position | None = None
    if not hold_gesture:
        if form.end is None:
            location_2 = _draw_position(
                rng, form.start, location_1, SAME_TENDENCY_KAPPA, normalized_2
            )
        else:
            location_2 = _draw_position(rng, form.end, None, 0.0, normalized_2)
    return GestureForm(trajectory, location_1, location_2, width, screen_1, screen_2)
