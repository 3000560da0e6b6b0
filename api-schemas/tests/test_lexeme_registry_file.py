"""`data/lexemes.json` loads through a strict model: wrong types, unknown keys and missing
fields are refused naming the file and the field."""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from typing import Any

import pytest

from gesture_schemas.lexemes import parse_lexeme_registry


def shipped() -> dict[str, Any]:
    text = resources.files("gesture_schemas").joinpath("data/lexemes.json").read_text("utf-8")
    document: dict[str, Any] = json.loads(text)
    return document


def test_the_shipped_registry_loads() -> None:
    assert "Cup" in parse_lexeme_registry(json.dumps(shipped())).names()


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["lexemes"][0].update(animated="false"), r"lexemes\[0\]\.animated"),
        (lambda d: d["lexemes"][1].update(form="x"), r"lexemes\[1\]\.form"),
        (lambda d: d["lexemes"][2].pop("category"), r"lexemes\[2\]\.category"),
        (lambda d: d.update(version=1), r"version"),
        (lambda d: d["lexemes"].append(d["lexemes"][0]), r"lexemes: \['Cup'\]"),
    ],
)
def test_bad_registries_name_file_and_field(
    edit: Callable[[dict[str, Any]], object], field: str
) -> None:
    document = shipped()
    edit(document)
    with pytest.raises(ValueError, match=rf"^lexemes\.json: {field}"):
        parse_lexeme_registry(json.dumps(document), "lexemes.json")
