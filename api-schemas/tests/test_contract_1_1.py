"""Contract 1.1: phonemes on words, the script's face and the profile's face style, additively."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from pydantic import ValidationError

from gesture_schemas import (
    KNOWN_VERSIONS,
    FaceStyle,
    GestureScript,
    PhonemeClass,
    TaggedSpeech,
    Word,
    check_schema_version,
    phoneme_inventory,
)
from gesture_schemas.profile import GestureProfile

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name: str) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((EXAMPLES / name).read_text("utf-8"))
    return data


def _errors(model: Any, data: dict[str, Any]) -> str:
    with pytest.raises(ValidationError) as info:
        model.model_validate(data)
    return str(info.value)


@pytest.mark.parametrize(
    ("model", "name"),
    [
        (TaggedSpeech, "tagged-speech.star-wars.json"),
        (GestureScript, "gesture-script.appendix.json"),
    ],
)
def test_a_1_0_document_is_valid_and_serializes_without_any_1_1_field(
    model: Any, name: str
) -> None:
    raw = _load(name)
    assert raw["schema_version"] == "1.0"
    dumped = json.loads(model.model_validate(raw).model_dump_json())
    assert "face" not in dumped
    assert all("phonemes" not in w and "phoneme_source" not in w for w in dumped["words"])


def test_1_1_is_a_known_version_that_readers_accept() -> None:
    assert "1.1" in KNOWN_VERSIONS
    check_schema_version({"schema_version": "1.1"})
    assert GestureScript.model_fields["schema_version"].default == "1.1"


def test_the_phoneme_example_round_trips_with_its_phonemes() -> None:
    speech = TaggedSpeech.model_validate(_load("tagged-speech.phonemes.en.json"))
    bob = speech.words[1]
    assert bob.phoneme_source == "espeak"
    assert [p.symbol for p in bob.phonemes or ()] == ["b", "ɒ", "b"]
    assert TaggedSpeech.model_validate_json(speech.model_dump_json()) == speech


def test_a_phoneme_outside_its_word_is_named_with_the_word_index_and_symbol() -> None:
    data = _load("tagged-speech.phonemes.en.json")
    data["words"][2]["phonemes"][2]["end"] = data["words"][2]["end"] + 0.01
    message = _errors(TaggedSpeech, data)
    assert "words.2" in message and "phonemes[2] 'l'" in message and "outside" in message


def test_the_span_tolerance_is_one_millisecond() -> None:
    data = _load("tagged-speech.phonemes.en.json")
    data["words"][2]["phonemes"][2]["end"] = data["words"][2]["end"] + 0.0009
    TaggedSpeech.model_validate(data)
    data["words"][2]["phonemes"][2]["end"] = data["words"][2]["end"] + 0.0011
    assert "outside" in _errors(TaggedSpeech, data)


def test_overlapping_phonemes_are_rejected() -> None:
    data = _load("tagged-speech.phonemes.en.json")
    data["words"][1]["phonemes"][1]["start"] = 0.62
    message = _errors(TaggedSpeech, data)
    assert "words.1" in message and "phonemes[1] 'ɒ'" in message and "not overlap" in message


def test_an_unknown_symbol_is_named_with_the_inventory() -> None:
    data = _load("tagged-speech.phonemes.en.json")
    data["words"][3]["phonemes"][0]["symbol"] = "Q"
    message = _errors(TaggedSpeech, data)
    assert "words.3.phonemes.0.symbol" in message and "'Q'" in message and "ɒ" in message


def test_aliases_are_stored_as_the_inventory_symbol() -> None:
    word = Word.model_validate(
        {
            "text": "go",
            "start": 0.0,
            "end": 0.3,
            "phonemes": [{"symbol": "g", "start": 0.0, "end": 0.1}],
            "phoneme_source": "g2p",
        }
    )
    assert word.phonemes is not None and word.phonemes[0].symbol == "ɡ"


def test_phoneme_source_goes_with_phonemes() -> None:
    data = _load("tagged-speech.phonemes.en.json")
    del data["words"][0]["phoneme_source"]
    assert "phoneme_source must be given exactly when phonemes are" in _errors(TaggedSpeech, data)
    data = _load("tagged-speech.star-wars.json")
    data["words"][0]["phoneme_source"] = "vendor"
    assert "phoneme_source must be given exactly when phonemes are" in _errors(TaggedSpeech, data)


def test_the_inventory_covers_both_languages_with_a_class_per_symbol() -> None:
    inventory = phoneme_inventory()
    classes = {p.phoneme_class for p in inventory.phonemes}
    assert {PhonemeClass.BILABIAL, PhonemeClass.ROUNDED_VOWEL, PhonemeClass.OPEN_VOWEL} <= classes
    for language in ("en", "de"):
        symbols = {p.symbol for p in inventory.phonemes if language in p.languages}
        assert {"p", "b", "m", "f", "a", "ə", "ʊ"} <= symbols
    for p in inventory.phonemes:
        if p.phoneme_class is PhonemeClass.DIPHTHONG:
            assert len(p.components) == 2 and p.kind == "vowel"


def _face_script() -> dict[str, Any]:
    return _load("gesture-script.face.json")


def test_the_face_example_validates() -> None:
    script = GestureScript.model_validate(_face_script())
    assert script.face is not None
    (raise_,) = script.face.eyebrow_raises
    assert script.words[raise_.word_index].text == "Bob"


def test_a_raise_must_name_an_echoed_word_and_one_of_its_phonemes() -> None:
    data = _face_script()
    data["face"]["eyebrow_raises"][0]["word_index"] = 4
    assert "word_index must be < 4" in _errors(GestureScript, data)
    data = _face_script()
    data["face"]["eyebrow_raises"][0]["phoneme_index"] = 3
    assert "word 1 ('Bob') has 3 phonemes" in _errors(GestureScript, data)


def test_raise_times_must_be_ordered_and_amplitude_a_fraction() -> None:
    data = _face_script()
    data["face"]["eyebrow_raises"][0]["apex"] = 0.9
    assert "non-decreasing" in _errors(GestureScript, data)
    data = _face_script()
    data["face"]["eyebrow_raises"][0]["amplitude"] = 1.5
    assert "amplitude" in _errors(GestureScript, data)


def test_blinks_must_not_overlap_and_reasons_are_closed() -> None:
    data = _face_script()
    data["face"]["blinks"][1]["start"] = 0.2
    assert "blinks[1]" in _errors(GestureScript, data)
    data = _face_script()
    data["face"]["blinks"][0]["reason"] = "boredom"
    assert "phrase-boundary" in _errors(GestureScript, data)


def _profile() -> dict[str, Any]:
    """The smallest valid 1.0 profile: no gestures, no tables."""
    return {
        "schema_version": "1.0",
        "speaker": "tiny",
        "language": "en",
        "provenance": {
            "corpus_sha256": "0" * 64,
            "corpus_format": "json",
            "builder": "test",
            "smoothing": {"method": "none", "alpha": 0.0},
        },
        "corpus_duration": 60.0,
        "gesture_count": 0,
        "unit_count": 0,
        "gesture_rate_per_min": 0.0,
        "tag_occurrences": {},
        "lexeme_given_tag": {},
        "lexeme_frequency": {},
        "lexeme_bigram": {},
        "handedness": {},
        "handedness_bigram": {},
        "handedness_given_lexeme": {},
        "strokes": {},
        "delta_t_end": {},
        "delta_t_start": {},
        "unit_sizes": {},
        "retractions": [],
        "retraction_thresholds": {"clasped_below": 1.0, "in_pockets_above": 5.0},
        "gesture_db": [],
    }


FACE = {
    "eyebrow_raise_rate_per_min": 12.0,
    "eyebrow_amplitude_mean": 0.6,
    "eyebrow_amplitude_sd": 0.1,
    "blink_rate_per_min": 17.0,
    "provenance": {"source": "demo-constant", "citation": "paper §6"},
}


def test_a_profile_may_carry_a_face_style_and_a_1_0_profile_stays_valid() -> None:
    data = _profile()
    assert "face" not in json.loads(GestureProfile.model_validate(data).model_dump_json())
    data = copy.deepcopy(data)
    data["schema_version"] = "1.1"
    data["face"] = FACE
    profile = GestureProfile.model_validate(data)
    assert profile.face == FaceStyle.model_validate(FACE)


def test_a_face_style_rejects_an_unknown_provenance_source() -> None:
    bad = copy.deepcopy(FACE)
    bad["provenance"] = {"source": "guess", "citation": "x"}
    with pytest.raises(ValidationError, match="corpus-face-track"):
        FaceStyle.model_validate(bad)


def test_a_word_given_as_a_word_is_taken_as_built_and_a_dict_is_checked() -> None:
    # Pydantic would run an "after" validator again on every instance passed in (a script
    # echoing its speech's words checked every phoneme twice); a Word is frozen and was checked
    # when built, so it is taken as it is, while the same word as data is still checked.
    data = _load("tagged-speech.phonemes.en.json")
    speech = TaggedSpeech.model_validate(data)
    again = TaggedSpeech(language=speech.language, words=speech.words)
    assert all(a is b for a, b in zip(again.words, speech.words, strict=True))
    data["words"][0]["phonemes"][-1]["end"] = data["words"][0]["end"] + 1.0
    assert "lies outside the word's span" in _errors(TaggedSpeech, data)
