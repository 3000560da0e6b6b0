"""The profile's face style: learned from a corpus face track (exact known answers), else the
demo values, with the provenance saying which."""

from __future__ import annotations

import statistics

import pytest

from gesture_schemas.corpus_face import BlinkAnnotation, CorpusFaceTrack, EyebrowAnnotation
from gesture_schemas.face import FaceStyle
from nova.face.rules import face_rules
from nova.profile.errors import ProfileBuildError
from nova.profile.face_style import demo_face_style, learned_face_style
from nova.profile.shipped import shipped_profiles

FALLBACK = FaceStyle.model_validate(
    {"eyebrow_raise_rate_per_min": 9.0, "eyebrow_amplitude_mean": 0.4,
     "eyebrow_amplitude_sd": 0.05, "blink_rate_per_min": 26.0,
     "provenance": {"source": "demo-constant", "citation": "test fallback"}}
)  # fmt: skip


def _raise(start: float, amplitude: float | None = None, timed: bool = False) -> EyebrowAnnotation:
    return EyebrowAnnotation(
        start=start,
        end=start + 1.0,
        amplitude=amplitude,
        apex=start + 0.25 if timed else None,
        release=start + 0.5 if timed else None,
    )


def test_rate_amplitude_timing_and_blinks_are_learned_exactly() -> None:
    eyebrows = (
        _raise(1.0, 0.5, timed=True),
        _raise(4.0, 0.7),
        EyebrowAnnotation(start=6.0, end=6.5, kind="lower"),  # not a raise
        _raise(8.0, 0.9, timed=True),
        _raise(12.0),  # a raise without amplitude counts for the rate only
    )
    blinks = tuple(BlinkAnnotation(start=t, end=t + 0.2) for t in (0.5, 3.0, 5.0, 7.0, 9.0))
    track = CorpusFaceTrack(
        eyebrows=eyebrows, blinks=blinks, eyebrow_track="Face.eyebrows", blink_track="blinks"
    )
    style = learned_face_style(track, 30.0, FALLBACK)
    assert style.eyebrow_raise_rate_per_min == 8.0  # 4 raises in half a minute
    assert style.eyebrow_amplitude_mean == pytest.approx(0.7, abs=1e-9)
    assert style.eyebrow_amplitude_sd == round(statistics.stdev([0.5, 0.7, 0.9]), 6)
    assert (style.eyebrow_rise_s, style.eyebrow_hold_s, style.eyebrow_decay_s) == (0.25, 0.25, 0.5)
    assert style.blink_rate_per_min == 10.0
    assert style.provenance.source == "corpus-face-track"
    assert (style.provenance.raise_count, style.provenance.blink_count) == (4, 5)
    assert "'Face.eyebrows'" in style.provenance.citation
    assert "Demo values kept" not in style.provenance.citation


def test_what_the_track_lacks_comes_from_the_fallback_and_the_citation_says_so() -> None:
    track = CorpusFaceTrack(eyebrows=(_raise(1.0), _raise(5.0)), eyebrow_track="brows")
    style = learned_face_style(track, 60.0, FALLBACK)
    assert style.eyebrow_raise_rate_per_min == 2.0
    assert (style.eyebrow_amplitude_mean, style.eyebrow_amplitude_sd) == (0.4, 0.05)
    assert style.eyebrow_rise_s is None  # no apex/release: the planner's rules
    assert style.blink_rate_per_min == FALLBACK.blink_rate_per_min
    assert style.provenance.blink_count is None
    citation = style.provenance.citation
    assert "amplitude (none annotated)" in citation and "blink rate (no blink track)" in citation


def test_without_a_face_track_the_demo_values_are_the_style() -> None:
    assert learned_face_style(None, 60.0, FALLBACK) == FALLBACK
    assert learned_face_style(CorpusFaceTrack(), 60.0, FALLBACK) == FALLBACK
    shipped = shipped_profiles()
    for speaker in ("jl", "mr"):
        style = demo_face_style(speaker)
        assert style == shipped[speaker].face
        assert style.provenance.source == "demo-constant"
    assert demo_face_style("someone-else") == face_rules().neutral_style
    assert (
        demo_face_style("jl").eyebrow_raise_rate_per_min
        > demo_face_style("mr").eyebrow_raise_rate_per_min
    )


def test_an_impossible_learned_rate_is_a_build_error_naming_the_field_and_track() -> None:
    many = tuple(_raise(float(t)) for t in range(0, 300, 2))  # 150 raises in 10 s
    track = CorpusFaceTrack(eyebrows=many, eyebrow_track="Face.eyebrows")
    with pytest.raises(
        ProfileBuildError,
        match=r"face\.eyebrow_raise_rate_per_min.*'Face\.eyebrows'|'Face\.eyebrows'.*face\.eyebrow_raise_rate_per_min",
    ):
        learned_face_style(track, 10.0, FALLBACK)


def test_the_apex_is_timed_against_the_nearest_stressed_vowel_onset() -> None:
    from gesture_schemas.speech import Word

    words = (
        Word.model_validate(
            {
                "text": "maybe",
                "start": 1.0,
                "end": 1.5,
                "phoneme_source": "vendor",
                "phonemes": [
                    {"symbol": "m", "start": 1.0, "end": 1.1},
                    {"symbol": "eɪ", "start": 1.1, "end": 1.3, "stress": 1},
                    {"symbol": "b", "start": 1.3, "end": 1.4},
                    {"symbol": "iː", "start": 1.4, "end": 1.5},
                ],
            }
        ),
        Word(text="Bob", start=4.0, end=4.4),  # G2P: its stressed vowel starts inside the word
    )
    eyebrows = (
        EyebrowAnnotation(start=0.9, end=2.0, apex=1.15, release=1.4),  # 50 ms after 1.1
        EyebrowAnnotation(start=3.8, end=5.0, amplitude=0.5),  # no apex: not timed
        EyebrowAnnotation(start=8.0, end=9.0, apex=8.5, release=8.6),  # no word: not timed
    )
    style = learned_face_style(
        CorpusFaceTrack(eyebrows=eyebrows, eyebrow_track="brows"), 60.0, FALLBACK,
        words=words, language="en",
    )  # fmt: skip
    assert style.eyebrow_apex_offset_s == pytest.approx(0.05, abs=1e-9)
    assert "apex vs stressed-vowel onset (1 raises)" in style.provenance.citation
    on_bob = (EyebrowAnnotation(start=3.8, end=5.0, apex=4.1, release=4.3),)
    track = CorpusFaceTrack(eyebrows=on_bob, eyebrow_track="brows")
    english = learned_face_style(track, 60.0, FALLBACK, words=words, language="en")
    assert english.eyebrow_apex_offset_s is not None  # G2P found Bob's stressed vowel
    # No G2P for French: the raise is not timed (no error; the planner's rule applies).
    assert learned_face_style(track, 60.0, FALLBACK, words=words, language="fr") == (
        learned_face_style(track, 60.0, FALLBACK, words=(), language="en")
    )
