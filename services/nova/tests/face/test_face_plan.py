"""The face plan: speaker-specific eyebrow raises on stressed syllables, blinks, determinism."""

from __future__ import annotations

import json
from functools import cache
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from gesture_schemas.face import BlinkReason, FacePlan, FaceStyle
from gesture_schemas.phonemes import phoneme_inventory
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech
from nova.face import face_rules
from nova.face.blinks import large_head_turns_s, phrase_boundaries_s
from nova.pipeline import generate_script
from nova.planner.options import GenerationOptions
from nova.profile.shipped import shipped_profiles
from nova.speech import SpeechAnalyzer

SPEECH_DIR = Path(__file__).resolve().parents[4] / "tests/data/evaluation/speech"
# Novel texts (not the demo corpora the profiles were built from), one per language.
TEXTS = ("short-lecture.en.json", "weather-report.de.json", "product-announcement.en.json")
SEEDS = (1, 2, 3)


@cache
def _speech(name: str) -> TaggedSpeech:
    return TaggedSpeech.model_validate(json.loads((SPEECH_DIR / name).read_text("utf-8")))


@cache
def _script(speaker: str, name: str, seed: int) -> GestureScript:
    profile = shipped_profiles()[speaker]
    return generate_script(_speech(name), profile, SpeechAnalyzer.load(), seed=seed)


def _profile(speaker: str) -> GestureProfile:
    return shipped_profiles()[speaker]


def test_the_shipped_profiles_say_jl_raises_more_often_and_higher_than_mr() -> None:
    jl, mr = _style("jl"), _style("mr")
    assert jl.eyebrow_raise_rate_per_min > mr.eyebrow_raise_rate_per_min
    assert jl.eyebrow_amplitude_mean > mr.eyebrow_amplitude_mean
    assert jl.provenance.source == mr.provenance.source == "demo-constant"
    assert "less salient in MR" in jl.provenance.citation


@pytest.mark.parametrize("name", TEXTS)
def test_jl_raises_more_per_minute_and_higher_than_mr_on_the_same_text(name: str) -> None:
    minutes = _speech(name).duration / 60.0
    rates, amplitudes = {}, {}
    for speaker in ("jl", "mr"):
        raises = [r for seed in SEEDS for r in _face(_script(speaker, name, seed)).eyebrow_raises]
        rates[speaker] = len(raises) / (minutes * len(SEEDS))
        amplitudes[speaker] = float(np.mean([r.amplitude for r in raises]))
    assert rates["jl"] > rates["mr"] and amplitudes["jl"] > amplitudes["mr"], (rates, amplitudes)
    # Near the profiles' rates where the text has enough accented syllables.
    jl_rate = _style("jl").eyebrow_raise_rate_per_min
    assert rates["jl"] == pytest.approx(jl_rate, rel=0.35)


def _face(script: GestureScript) -> FacePlan:
    assert script.face is not None, "the script has no face"
    return script.face


def _style(speaker: str) -> FaceStyle:
    style = _profile(speaker).face
    assert style is not None
    return style


@pytest.mark.parametrize("name", TEXTS)
def test_each_apex_lies_in_the_stressed_vowel_of_an_accented_word(name: str) -> None:
    script = _script("jl", name, 1)
    assert script.face is not None and script.face.eyebrow_raises
    inventory = phoneme_inventory()
    speech = _speech(name)
    focus_words = {
        i
        for span in speech.information_structure
        if span.kind.value == "focus"
        for i in range(span.start_word, span.end_word)
    }
    rules = face_rules().eyebrows
    previous_end = -1.0
    for r in script.face.eyebrow_raises:
        word = script.words[r.word_index]
        assert r.phoneme_index is not None and word.phonemes is not None
        vowel = word.phonemes[r.phoneme_index]
        assert inventory.get(vowel.symbol).kind == "vowel"
        assert vowel.stress == 1
        assert vowel.start <= r.apex <= vowel.end, (word.text, vowel, r)
        assert r.start < r.apex <= r.release < r.end
        assert r.start >= previous_end + rules.refractory_s - 1e-9
        previous_end = r.end
        if focus_words:  # the speech states its focus: raises land on focus words only
            assert r.word_index in focus_words, word.text


def test_blinks_come_at_about_the_natural_rate_and_prefer_anchors() -> None:
    rules = face_rules().blinks
    at_anchor, total, minutes = 0, 0, 0.0
    for name in TEXTS:
        for seed in SEEDS:
            script = _script("mr", name, seed)
            assert script.face is not None
            blinks = script.face.blinks
            boundaries = set(phrase_boundaries_s(script.words, rules.phrase_boundary_min_pause_s))
            turns = set(large_head_turns_s(script.head_rotations, rules.large_head_turn_steps))
            for blink in blinks:
                if blink.reason is BlinkReason.PHRASE_BOUNDARY:
                    assert min(abs(blink.start - t) for t in boundaries) < 1e-6
                elif blink.reason is BlinkReason.HEAD_TURN:
                    assert min(abs(blink.start - t) for t in turns) < 1e-6
            for a, b in pairwise(blinks):
                assert b.start - a.start >= rules.min_interval_s - 1e-9
            at_anchor += sum(b.reason is not BlinkReason.SPONTANEOUS for b in blinks)
            total += len(blinks)
            minutes += script.duration / 60.0
    rate = _style("mr").blink_rate_per_min
    assert 0.6 * rate <= total / minutes <= 1.1 * rate
    # Anchors are a small part of the time line, yet most blinks sit on one.
    assert at_anchor / total > 0.5


def test_same_request_same_bytes_and_another_seed_another_face() -> None:
    name = TEXTS[0]
    profile = _profile("jl")
    first = generate_script(_speech(name), profile, SpeechAnalyzer.load(), seed=11)
    again = generate_script(_speech(name), profile, SpeechAnalyzer.load(), seed=11)
    other = generate_script(_speech(name), profile, SpeechAnalyzer.load(), seed=12)
    assert first.model_dump_json() == again.model_dump_json()
    assert first.face != other.face


def test_face_none_plans_no_face_and_adds_no_phonemes_and_leaves_the_gestures() -> None:
    name = TEXTS[0]
    profile = _profile("jl")
    without = generate_script(
        _speech(name),
        profile,
        SpeechAnalyzer.load(),
        seed=1,
        options=GenerationOptions(face="none"),
    )
    with_face = _script("jl", name, 1)
    assert without.face is None and all(w.phonemes is None for w in without.words)
    assert "face" not in json.loads(without.model_dump_json())
    # The face draws after everything else: gestures and rotations are the same.
    assert without.units == with_face.units and without.head_rotations == with_face.head_rotations


@pytest.mark.parametrize("speaker", ["jl", "mr"])
def test_the_face_plan_built_without_validation_is_what_validation_builds(speaker: str) -> None:
    # Raises and blinks are built unvalidated (valid by construction): every one must be the
    # object pydantic builds from its own JSON, given fields included, and so the whole plan.
    for name in TEXTS:
        for seed in SEEDS:
            face = _script(speaker, name, seed).face
            assert face is not None and face.eyebrow_raises and face.blinks
            validated = FacePlan.model_validate_json(face.model_dump_json())
            assert validated == face
            for got, want in zip(
                (*face.eyebrow_raises, *face.blinks),
                (*validated.eyebrow_raises, *validated.blinks),
                strict=True,
            ):
                assert got == want and type(got) is type(want)
                assert got.model_fields_set == want.model_fields_set
                assert got.model_dump_json() == want.model_dump_json()
