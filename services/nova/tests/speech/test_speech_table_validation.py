"""The tag registry and phrase tables are validated at load; errors name the file and entry."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from nova.speech import SpeechAnalyzer, SpeechDataError

EditJson = Callable[[str, Callable[[dict[str, Any]], None]], None]


def test_the_unmodified_copy_loads(data_copy: Path) -> None:
    analyzer = SpeechAnalyzer.load(data_copy)
    assert analyzer.supported_languages == ("de", "en")


def test_unknown_tag(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["phrases"]["AGRESSION"] = ["skirmish"]

    edit_json("semantic_tags.en.json", change)
    with pytest.raises(
        SpeechDataError,
        match=r"semantic_tags\.en\.json: phrases\.AGRESSION: unknown tag 'AGRESSION'.*"
        r"did you mean AGGRESSION",
    ):
        SpeechAnalyzer.load(data_copy)


def test_empty_phrase(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["phrases"]["AGGRESSION"].insert(0, "   ")

    edit_json("semantic_tags.en.json", change)
    with pytest.raises(
        SpeechDataError, match=r"semantic_tags\.en\.json: phrases\.AGGRESSION\[0\]: empty phrase"
    ):
        SpeechAnalyzer.load(data_copy)


def test_empty_surface_only_element(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["phrases"]["THERE_IS"].append("es =")

    edit_json("semantic_tags.de.json", change)
    with pytest.raises(SpeechDataError, match=r"semantic_tags\.de\.json: phrases\.THERE_IS\[\d+\]"):
        SpeechAnalyzer.load(data_copy)


def test_element_with_punctuation(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["phrases"]["AGGRESSION"].append("civil, war")

    edit_json("semantic_tags.en.json", change)
    with pytest.raises(SpeechDataError, match=r"element 'civil,' of phrase 'civil, war'"):
        SpeechAnalyzer.load(data_copy)


def test_duplicate_phrase_under_two_tags(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["phrases"]["DESTRUCT"].append("Krieg")

    edit_json("semantic_tags.de.json", change)
    with pytest.raises(
        SpeechDataError,
        match=r"semantic_tags\.de\.json: phrases\.DESTRUCT\[\d+\]: phrase 'Krieg' duplicates "
        r"semantic_tags\.de\.json: phrases\.AGGRESSION\[\d+\] \('krieg'\)",
    ):
        SpeechAnalyzer.load(data_copy)


def test_duplicate_phrase_within_one_tag(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["phrases"]["TITLE"].append("=Death  Star")

    edit_json("semantic_tags.en.json", change)
    with pytest.raises(SpeechDataError, match=r"phrases\.TITLE\[\d+\]: phrase '=Death  Star' dup"):
        SpeechAnalyzer.load(data_copy)


def test_duplicate_json_key(data_copy: Path) -> None:
    path = data_copy / "semantic_tags.en.json"
    text = path.read_text(encoding="utf-8")
    path.write_text(text.replace('"phrases": {', '"phrases": {\n"NUMBER": ["umpteen"],', 1))
    with pytest.raises(SpeechDataError, match=r"semantic_tags\.en\.json: key 'NUMBER' appears"):
        SpeechAnalyzer.load(data_copy)


def test_invalid_json(data_copy: Path) -> None:
    (data_copy / "semantic_tags.de.json").write_text('{"language": "de",', encoding="utf-8")
    with pytest.raises(SpeechDataError, match=r"semantic_tags\.de\.json: invalid JSON at line 1"):
        SpeechAnalyzer.load(data_copy)


def test_missing_file(data_copy: Path) -> None:
    (data_copy / "semantic_tags.de.json").unlink()
    with pytest.raises(SpeechDataError, match=r"semantic_tags\.de\.json: file not found"):
        SpeechAnalyzer.load(data_copy)


def test_language_field_must_match_the_file_name(data_copy: Path, edit_json: EditJson) -> None:
    edit_json("semantic_tags.de.json", lambda document: document.update(language="en"))
    with pytest.raises(
        SpeechDataError, match=r"semantic_tags\.de\.json: field 'language' is 'en'.*says 'de'"
    ):
        SpeechAnalyzer.load(data_copy)


def test_registry_tag_defined_twice(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["tags"].append(dict(document["tags"][0]))

    edit_json("semantic_tags.json", change)
    with pytest.raises(
        SpeechDataError, match=r"semantic_tags\.json: tags\[\d+\] \(ADDRESSEE\): .*defined twice"
    ):
        SpeechAnalyzer.load(data_copy)


def test_registry_tag_without_description(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["tags"][3]["description"] = ""

    edit_json("semantic_tags.json", change)
    with pytest.raises(
        SpeechDataError, match=r"semantic_tags\.json: tags\[3\]\.description: String should"
    ):
        SpeechAnalyzer.load(data_copy)


def test_registry_tag_name_style(data_copy: Path, edit_json: EditJson) -> None:
    def change(document: dict[str, Any]) -> None:
        document["tags"][0]["name"] = "Addressee"

    edit_json("semantic_tags.json", change)
    with pytest.raises(SpeechDataError, match=r"tags\[0\] \(Addressee\): a tag name is upper case"):
        SpeechAnalyzer.load(data_copy)


def test_a_tag_removed_from_the_registry_breaks_the_tables(
    data_copy: Path, edit_json: EditJson
) -> None:
    def change(document: dict[str, Any]) -> None:
        document["tags"] = [tag for tag in document["tags"] if tag["name"] != "TOTALITY"]

    edit_json("semantic_tags.json", change)
    with pytest.raises(SpeechDataError, match=r"phrases\.TOTALITY: unknown tag 'TOTALITY'"):
        SpeechAnalyzer.load(data_copy)


@pytest.mark.parametrize(
    ("file_name", "edit", "field"),
    [
        # a string where a bool belongs is refused, not read as true
        (
            "semantic_tags.json",
            lambda d: d["tags"][0].update(table_vii="false"),
            r"tags\[0\]\.table_vii",
        ),
        (
            "semantic_tags.json",
            lambda d: d["tags"][0].update(tablevii=True),
            r"tags\[0\]\.tablevii",
        ),
        ("semantic_tags.json", lambda d: d.pop("tags"), r"tags: Field required"),
        (
            "semantic_tags.en.json",
            lambda d: d["phrases"].update(NUMBER=[7]),
            r"phrases\.NUMBER\[0\]",
        ),
        ("semantic_tags.en.json", lambda d: d.update(lang="en"), r"lang: Extra inputs"),
        ("semantic_tags.de.json", lambda d: d.pop("language"), r"language: Field required"),
        (
            "lemma_overrides.en.json",
            lambda d: d["overrides"].update(won=["win"]),
            r"overrides\.won",
        ),
        ("lemma_overrides.en.json", lambda d: d.update(notes="x"), r"notes: Extra inputs"),
        ("lemma_overrides.de.json", lambda d: d.pop("overrides"), r"overrides: Field required"),
    ],
)
def test_wrong_type_unknown_key_or_missing_field_names_file_and_field(
    data_copy: Path,
    edit_json: EditJson,
    file_name: str,
    edit: Callable[[dict[str, Any]], object],
    field: str,
) -> None:
    def change(document: dict[str, Any]) -> None:
        edit(document)

    edit_json(file_name, change)
    with pytest.raises(SpeechDataError, match=re.escape(file_name) + ": " + field):
        SpeechAnalyzer.load(data_copy)
