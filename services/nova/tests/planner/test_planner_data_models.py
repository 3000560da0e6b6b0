"""The planner's data files load through strict models: a wrong type, an unknown key or a
missing field is refused with the file and the field named."""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from typing import Any

import pytest

from nova.planner.content_words import parse_stop_words
from nova.planner.errors import PlannerDataError
from nova.planner.lexicon import parse_gesture_lexicon
from nova.planner.rotation_rules import parse_rule_set


def shipped(relative: str) -> dict[str, Any]:
    text = resources.files("nova").joinpath("data", *relative.split("/")).read_text("utf-8")
    document: dict[str, Any] = json.loads(text)
    return document


def refused(parse: Callable[[str, str], object], document: dict[str, Any]) -> PlannerDataError:
    with pytest.raises(PlannerDataError) as caught:
        parse(json.dumps(document), "the-file.json")
    assert caught.value.file == "the-file.json"
    return caught.value


def test_the_shipped_files_load() -> None:
    assert "Cup" in parse_gesture_lexicon(json.dumps(shipped("gesture_lexicon.json")), "x")
    assert "the" in parse_stop_words(json.dumps(shipped("stop_words.json")), "x")["en"]
    assert parse_rule_set(json.dumps(shipped("rotation_rules/jl.json")), "x").name == "jl"


def test_gesture_lexicon_refuses_wrong_type_unknown_key_missing_field() -> None:
    document = shipped("gesture_lexicon.json")
    assert refused(parse_gesture_lexicon, {**document, "lexemes": {"Cup": "cupped"}}).entry == (
        "lexemes.Cup"
    )
    assert refused(parse_gesture_lexicon, {**document, "lexems": {}}).entry == "lexems"
    assert refused(parse_gesture_lexicon, {"_comment": "x"}).entry == "lexemes"
    bad_shape = {**document, "lexemes": {**document["lexemes"], "Cup": ["open-rlx", "claw"]}}
    assert refused(parse_gesture_lexicon, bad_shape).entry == "lexemes.Cup[1]"


def test_stop_words_refuse_wrong_type_unknown_key_missing_field() -> None:
    document = shipped("stop_words.json")
    assert refused(parse_stop_words, {**document, "languages": {"en": ["a", 1]}}).entry == (
        "languages.en[1]"
    )
    assert refused(parse_stop_words, {**document, "extra": True}).entry == "extra"
    assert refused(parse_stop_words, {}).entry == "languages"


def test_rotation_rules_refuse_a_string_for_a_bool_unknown_key_missing_field() -> None:
    document = shipped("rotation_rules/jl.json")
    error = refused(parse_rule_set, {**document, "requires_labels": "false"})
    assert error.entry == "requires_labels" and "boolean" in str(error)
    rule = {**document["body_rules"][0], "lead": 0.5}
    assert refused(parse_rule_set, {**document, "body_rules": [rule]}).entry == (
        "body_rules[0].lead"
    )
    head = {key: value for key, value in document.items() if key != "head"}
    assert refused(parse_rule_set, head).entry == "head"
