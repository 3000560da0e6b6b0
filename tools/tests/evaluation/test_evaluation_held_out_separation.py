"""The held-out separation table: distances with a known answer."""

from __future__ import annotations

import pytest

from gesture_tools.evaluation.held_out_separation import separation
from gesture_tools.evaluation.style_model import ScriptFeatures
from gesture_tools.synthetic.profile import synthetic_profile


def _script(lexemes: str, hands: str) -> ScriptFeatures:
    return ScriptFeatures(tuple(lexemes.split()), tuple(hands.split()), (1,))


def test_a_carried_difference_is_nearer_its_own_speaker() -> None:
    profile = synthetic_profile()
    held = {"a": [_script("Cup Cup Cup Beat", "RH RH RH RH")], "b": [_script("Beat Beat", "LH LH")]}
    made = {"a": [_script("Cup Beat", "RH LH")], "b": [_script("Beat Beat", "LH LH")]}
    rows = {r.name: r for r in separation(held, {"a": profile, "b": profile}, made)}
    # no gesture space and no rest poses in these features: those rows are left out
    assert set(rows) == {"lexemes", "handedness", "hand kept"}
    lexemes = rows["lexemes"]
    assert lexemes.between_held_out == pytest.approx(0.75)
    assert lexemes.generated_to_own == pytest.approx({"a": 0.25, "b": 0.0})
    assert lexemes.generated_to_other == pytest.approx({"a": 0.5, "b": 0.75})
    hands = rows["handedness"]
    assert hands.between_held_out == pytest.approx(1.0)
    assert hands.generated_to_own["a"] == pytest.approx(0.5)
    assert hands.generated_to_other["a"] == pytest.approx(0.5)
    assert set(lexemes.profile_to_own) == {"a", "b"}
    # a: RH RH RH RH keeps the hand 3 of 3 times; generated RH LH changes it once of once
    kept = rows["hand kept"]
    assert kept.generated_to_own["a"] == pytest.approx(1.0)


def test_one_speaker_is_refused() -> None:
    with pytest.raises(ValueError, match="two speakers"):
        separation({"a": []}, {"a": synthetic_profile()}, {"a": []})
