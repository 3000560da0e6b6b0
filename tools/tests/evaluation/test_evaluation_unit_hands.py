"""Why a hand switch inside a unit shows both hands up (`unit_hands`): the animator holds the hand
a unit has raised until the unit's retraction, so the same gestures alternating LH and RH have
both wrists active far more of the time than all with the right hand, and the diagnosis counts
the switches and the units that use both sides."""

from __future__ import annotations

from gesture_schemas.enums import Handedness
from gesture_tools.evaluation.unit_hands import unit_hands
from gesture_tools.synthetic.scripts import dense_script, with_hands


def test_switching_hands_inside_a_unit_keeps_both_wrists_up() -> None:
    base = dense_script(12.0, 2, 6)
    right = unit_hands([with_hands(base, (Handedness.RH,))])
    switching = unit_hands([with_hands(base, (Handedness.LH, Handedness.RH))])
    assert (right.kept, right.both_sides, right.two_handed) == (1.0, 0.0, 0.0)
    assert (switching.kept, switching.both_sides, switching.two_handed) == (0.0, 1.0, 0.0)
    assert right.both_share < 0.05
    assert switching.both_share > 0.4
    assert right.units == switching.units == 2
