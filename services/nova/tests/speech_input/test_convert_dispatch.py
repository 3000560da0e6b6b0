"""Dispatch: every format has an adapter; bare TaggedSpeech passes through; pointers lack tags."""

from __future__ import annotations

import typing

import pytest
from pydantic import ValidationError

from gesture_schemas.speech import TaggedSpeech, Word
from nova.speech_input import FORMATS, SpeechInputRequest, convert, parse_speech
from nova.speech_input.convert import _ADAPTERS
from nova.speech_input.request import TaggedInput

from .conftest import spans


def _union_members() -> tuple[type, ...]:
    union = typing.get_args(SpeechInputRequest)[0]
    return typing.get_args(union)


def test_every_format_of_the_union_is_dispatched() -> None:
    members = _union_members()
    formats = [typing.get_args(m.model_fields["format"].annotation)[0] for m in members]
    assert tuple(formats) == FORMATS
    assert set(_ADAPTERS) | {TaggedInput} == set(members)


def _speech() -> TaggedSpeech:
    texts = ["They", "reached", "the", "Death", "Star."]
    return TaggedSpeech(
        language="en",
        words=tuple(Word(text=t, start=0.3 * i, end=0.3 * i + 0.25) for i, t in enumerate(texts)),
    )


def test_bare_tagged_speech_passes_through_unchanged() -> None:
    speech = _speech()
    converted, report = convert(parse_speech(speech.model_dump(mode="json")))
    assert converted == speech
    assert report.format == "tagged-speech" and report.structure == "none"


def test_tagged_format_can_fill_in_structure() -> None:
    document = _speech().model_dump(mode="json")
    unchanged, _ = convert(parse_speech({"format": "tagged", "document": document}))
    assert unchanged == _speech()
    filled, report = convert(
        parse_speech({"format": "tagged", "document": document, "options": {"structure": "auto"}})
    )
    assert filled.words == _speech().words  # word texts (with "Star.") are kept as given
    assert spans(filled) == [
        ("theme", "They"),
        ("rheme", "reached the Death Star."),
        ("focus", "Death Star."),
    ]
    assert report.structure == "automatic"


def test_validation_errors_point_into_the_document_as_sent() -> None:
    with pytest.raises(ValidationError) as caught:
        parse_speech(
            {
                "format": "polly",
                "language": "en",
                "text": "Hi",
                "document": [{"time": "soon", "type": "word", "value": "Hi"}],
            }
        )
    assert [e["loc"] for e in caught.value.errors()] == [("document", 0, "time")]
    with pytest.raises(ValidationError) as caught:
        parse_speech({"format": "lyrebird", "language": "en"})
    assert "polly" in str(caught.value)


def test_a_bad_data_entry_names_the_file_and_the_entry() -> None:
    import json
    from importlib import resources

    from nova.speech_input.data_files import StructureData, parse_data
    from nova.speech_input.errors import SpeechInputDataError

    path = resources.files("nova").joinpath("data", "speech_input", "structure.json")
    raw = json.loads(path.read_text(encoding="utf-8"))
    raw["languages"]["en"]["finite_verbs"].append("Is")
    with pytest.raises(SpeechInputDataError, match=r"structure\.json: languages\.en\.finite_verbs"):
        parse_data("structure.json", json.dumps(raw), StructureData)


@pytest.mark.parametrize(
    ("file_name", "model_name", "edit", "field"),
    [
        ("duration_model.json", "DurationModelData", ("digit_syllables", "2"), "digit_syllables"),
        ("duration_model.json", "DurationModelData", ("emphasis", 1.2), "emphasis"),
        ("structure.json", "StructureData", ("max_frame_words", None), "max_frame_words"),
        ("timing.json", "TimingData", ("utterance_pause_s", "0.3"), "utterance_pause_s"),
        ("tiers.json", "TierData", ("word_tiers", ["words"]), "word_tiers"),
        ("tiers.json", "TierData", ("pause_labels", None), "pause_labels"),
    ],
)
def test_wrong_type_unknown_key_or_missing_field_is_refused_naming_file_and_field(
    file_name: str, model_name: str, edit: tuple[str, object], field: str
) -> None:
    import json
    from importlib import resources

    from nova.speech_input import data_files
    from nova.speech_input.errors import SpeechInputDataError

    path = resources.files("nova").joinpath("data", "speech_input", file_name)
    raw = json.loads(path.read_text(encoding="utf-8"))
    key, value = edit
    if value is None:
        del raw[key]  # a missing field
    else:
        raw[key] = value  # a wrong type ("2" for an int) or an unknown key
    with pytest.raises(SpeechInputDataError, match=rf"{file_name}: {field}: ") as caught:
        data_files.parse_data(file_name, json.dumps(raw), getattr(data_files, model_name))
    assert caught.value.entry == field
