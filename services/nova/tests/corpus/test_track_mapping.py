"""Track mappings: the default follows the paper; other labs' names work through their own."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from nova.corpus.errors import MappingError, MissingTrackError
from nova.corpus.load import import_corpus
from nova.corpus.mapping import default_mapping, load_mapping

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.mark.parametrize(
    ("vocabulary", "alias", "value"),
    [
        ("height", "Belly", "abdomen"),
        ("height", "above_head", "above-head"),
        ("handedness", "both", "2H"),
        ("handedness", "BH", "2H"),
        ("radial", "Far Out", "far-out"),
        ("retraction", "pockets", "in-pockets"),
        ("phase_kind", "prep", "preparation"),
        ("lexeme", "raised index-finger", "RaisedIndexfinger"),
        ("lexeme", "Erruptive", "Eruptive"),
        ("height", "knee", None),
    ],
)
def test_default_aliases(vocabulary: str, alias: str, value: str | None) -> None:
    assert default_mapping().resolve(vocabulary, alias) == value


def _renamed_file() -> bytes:
    """The ANVIL fixture as another lab might name it."""
    text = (FIXTURES / "tiny.anvil").read_text("utf-8")
    for old, new in {
        "Words.words": "Transkript.wort",
        "Gesture.phase": "G.Phasen",
        "Gesture.phrase": "G.Phrasen",
        "Gesture.unit": "G.Einheit",
        'name="lexeme"': 'name="Lexem"',
        'name="type"': 'name="Typ"',
        ">Cup<": ">Schale<",
    }.items():
        text = text.replace(old, new)
    return text.encode("utf-8")


def _user_mapping() -> Any:
    base: Any = json.loads(
        (Path(__file__).parents[2] / "src/nova/data/mappings/default.json").read_text("utf-8")
    )
    names = {"words": "Transkript.wort", "phases": "G.Phasen", "phrases": "G.Phrasen",
             "units": "G.Einheit"}  # fmt: skip
    for spec in base["tracks"]:
        if spec["role"] in names:
            spec["names"] = [names[spec["role"]]]
        if spec["role"] == "phrases":
            spec["fields"]["lexeme"] = ["Lexem"]
        if spec["role"] == "phases":
            spec["fields"]["kind"] = ["Typ"]
    base["name"] = "lab-b"
    base["values"]["lexeme"] = {"Schale": "Cup"}
    return base


def test_other_names_fail_with_the_default_and_work_with_a_user_mapping() -> None:
    data = _renamed_file()
    with pytest.raises(MissingTrackError) as caught:
        import_corpus(data, file_name="b.anvil")
    assert set(caught.value.required) == {"words", "phases", "phrases", "units"}
    assert "G.Phrasen" in caught.value.found
    mapping = load_mapping(json.dumps(_user_mapping()))
    corpus = import_corpus(data, file_name="b.anvil", mapping=mapping)
    reference = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
    assert corpus.source.mapping == "lab-b"
    assert corpus.model_dump(exclude={"source"}) == reference.model_dump(exclude={"source"})


def _broken(edit: str) -> Any:
    mapping = _user_mapping()
    tracks = mapping["tracks"]
    assert isinstance(tracks, list)
    phrases = next(t for t in tracks if t["role"] == "phrases")
    if edit == "unknown-field":
        phrases["fields"]["lexme"] = ["lexeme"]
    elif edit == "bad-alias":
        mapping["values"] = {"height": {"belly": "abdomn"}}
    elif edit == "duplicate-role":
        tracks.append(dict(phrases))
    elif edit == "missing-required":
        del phrases["fields"]["lexeme"]
    elif edit == "unknown-key":
        mapping["trackz"] = []
    elif edit == "bad-fixed":
        next(t for t in tracks if t.get("fixed"))["fixed"] = {"kind": "rhyme"}
    return mapping


@pytest.mark.parametrize(
    ("edit", "names"),
    [
        ("unknown-field", "lexme"),
        ("bad-alias", "values.height.belly"),
        ("duplicate-role", "role 'phrases' appears 2 times"),
        ("missing-required", "lexeme"),
        ("unknown-key", "trackz"),
        ("bad-fixed", "rhyme"),
    ],
)
def test_invalid_mappings_name_the_bad_key(edit: str, names: str) -> None:
    with pytest.raises(MappingError) as caught:
        load_mapping(json.dumps(_broken(edit)), "my-mapping.json")
    assert names in caught.value.detail
    assert "my-mapping.json" in caught.value.detail


def test_mapping_that_is_not_json() -> None:
    with pytest.raises(MappingError, match="not valid JSON"):
        load_mapping(b"{nope")


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda d: d["tracks"][0].update(required="false"), "tracks.0.required"),  # not a bool
        (lambda d: d.update(link_window_s="10"), "link_window_s"),  # not a number
        (lambda d: d["tracks"][0].update(optional=True), "tracks.0.optional"),  # unknown key
        (lambda d: d.pop("name"), "name"),  # missing
    ],
)
def test_the_packaged_mapping_edited_is_refused_naming_source_and_key(edit: Any, key: str) -> None:
    from importlib import resources

    text = resources.files("nova").joinpath("data/mappings/default.json").read_text("utf-8")
    document = json.loads(text)
    edit(document)
    with pytest.raises(MappingError) as caught:
        load_mapping(json.dumps(document), source="default.json")
    assert "default.json" in caught.value.detail and key in caught.value.detail
    assert key in caught.value.extensions["keys"]
