"""Vendor visemes become phonemes inside their words; a stream that does not fit is a 422."""

from __future__ import annotations

import json
from typing import Any

import pytest

from nova.speech_input.errors import VisemeMismatchError

from .conftest import fixture_json, fixture_text, run

POLLY: dict[str, Any] = {
    "format": "polly",
    "language": "de",
    "text": fixture_text("polly_gruesse.txt"),
    "document": fixture_text("polly_gruesse.jsonl"),
}


def _azure(visemes: list[dict[str, int]]) -> dict[str, Any]:
    return {
        "format": "azure",
        "language": "en",
        "document": fixture_json("azure_events.json"),
        "visemes": visemes,
    }


def test_polly_visemes_become_vendor_phonemes_inside_each_word() -> None:
    speech, _ = run(POLLY)
    for word in speech.words:
        assert word.phoneme_source == "vendor" and word.phonemes
        assert word.start - 1e-6 <= word.phonemes[0].start
        assert word.phonemes[-1].end <= word.end + 1e-6
    gruesse = speech.words[0]
    # k u s @ -> the inventory's k u s ə, the stressed vowel from the lexicon (Grüße).
    assert [p.symbol for p in gruesse.phonemes or ()] == ["k", "u", "s", "ə"]
    assert [p.stress for p in gruesse.phonemes or ()] == [0, 1, 0, 0]


def test_a_polly_viseme_outside_every_word_names_the_mark_and_the_nearest_word() -> None:
    lines = fixture_text("polly_gruesse.jsonl").splitlines()
    # A mouth shape in the pause between the sentences (München ends at the 'sil', 930 ms).
    lines.insert(17, json.dumps({"time": 1100, "type": "viseme", "value": "p"}))
    with pytest.raises(VisemeMismatchError) as info:
        run({**POLLY, "document": "\n".join(lines)})
    assert "line 18" in info.value.detail and "'München'" in info.value.detail
    assert "lies in no word" in info.value.detail


def test_a_word_without_a_viseme_is_named() -> None:
    lines = [
        line
        for line in fixture_text("polly_gruesse.jsonl").splitlines()
        if not (json.loads(line)["type"] == "viseme" and 330 <= json.loads(line)["time"] < 480)
    ]
    with pytest.raises(VisemeMismatchError, match=r"'aus'.*has no viseme"):
        run({**POLLY, "document": "\n".join(lines)})


def _azure_visemes_for(speech_words: list[tuple[float, float]]) -> list[dict[str, int]]:
    visemes = []
    for start_s, end_s in speech_words:
        visemes.append({"audioOffset": round(start_s * 1e7), "visemeId": 21})  # p b m
        visemes.append({"audioOffset": round((start_s + end_s) / 2 * 1e7), "visemeId": 2})
    return visemes


def test_azure_viseme_ids_map_to_the_inventory() -> None:
    plain, _ = run(_azure([]) | {"visemes": None})
    spans = [(w.start, w.end) for w in plain.words]
    speech, _ = run(_azure(_azure_visemes_for(spans)))
    for word in speech.words:
        assert [p.symbol for p in word.phonemes or ()] == ["p", "ɑ"]
        assert word.phoneme_source == "vendor"


def test_an_azure_viseme_after_the_last_word_is_a_mismatch() -> None:
    plain, _ = run(_azure([]) | {"visemes": None})
    visemes = _azure_visemes_for([(w.start, w.end) for w in plain.words])
    visemes.append({"audioOffset": round((plain.words[-1].end + 1.0) * 1e7), "visemeId": 6})
    with pytest.raises(VisemeMismatchError) as info:
        run(_azure(visemes))
    assert f"viseme event {len(visemes) - 1}" in info.value.detail
    assert info.value.pointer == f"/visemes/{len(visemes) - 1}"


def test_a_viseme_stream_without_words_is_a_mismatch_naming_the_mark() -> None:
    # Found by the schemathesis run: a viseme with an empty Azure document was a 500.
    request = {**_azure([{"audioOffset": 70336, "visemeId": 5}]), "document": []}
    with pytest.raises(VisemeMismatchError) as info:
        run(request)
    assert "viseme event 0" in info.value.detail and "has no words" in info.value.detail
    assert info.value.pointer == "/visemes/0"  # the API prefixes /speech
