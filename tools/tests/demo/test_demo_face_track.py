"""Known answer: a demo corpus with a planted face track gives a profile whose face style
recovers the planted frequency, amplitude, timing and blink rate; without the track the demo
values are used and the provenance says so.

Tolerances (stated, from how the track is planted; `gesture_tools.demo.face_track`): the
generator plants exactly round(rate × minutes) raises and blinks, so the learned rates are
within half an event per media duration of the plan (0.5 / 9.07 min ≈ 0.055 per minute for
JL's 544 s); amplitudes are drawn N(mean, sd) for ~100 raises, so the mean is within
3·sd/√n ≈ 0.03 and the sd within 0.03; rise, hold and decay are jittered by 15 % (sd) around
the plan, so their means are within 0.03 s; each apex is planted 40 ms after its stressed
vowel's onset and stored to the millisecond, so the learned offset is within 15 ms (the
builder takes the stressed onset nearest the apex, which may be another word's now and then).
"""

from __future__ import annotations

import pytest

from gesture_schemas.face import FaceStyle
from gesture_tools.demo.build import DemoBuild
from gesture_tools.demo.corpus import build_demo_corpus
from gesture_tools.demo.face_track import FaceTrackPlan
from nova.profile.builder import BuilderOptions, build_profile
from nova.profile.shipped import shipped_profiles
from nova.speech import SpeechAnalyzer

PLAN = FaceTrackPlan(
    eyebrow_raise_rate_per_min=11.0,  # neither JL's 15 nor MR's 5 demo constant
    eyebrow_amplitude_mean=0.6,
    eyebrow_amplitude_sd=0.1,
    rise_s=0.25,
    hold_s=0.4,
    decay_s=0.3,
    apex_offset_s=0.04,
    blink_rate_per_min=20.0,
)
AMPLITUDE_TOLERANCE = 0.03
TIMING_TOLERANCE_S = 0.03
APEX_OFFSET_TOLERANCE_S = 0.015


@pytest.fixture(scope="module")
def learned(demo_builds: dict[str, DemoBuild]) -> tuple[FaceStyle, float]:
    spec = demo_builds["jl-demo"].spec
    corpus = build_demo_corpus(spec, SpeechAnalyzer.load(), face_track=PLAN).corpus
    assert corpus.schema_version == "1.1"
    # Everything but the face is the corpus without the track.
    plain = demo_builds["jl-demo"].demo.corpus
    assert corpus.model_copy(update={"face": None, "schema_version": "1.0"}) == plain
    profile = build_profile(
        corpus, analyzer=SpeechAnalyzer.load(), builder_options=BuilderOptions(speaker="jl")
    )
    assert profile.face is not None
    return profile.face, corpus.media_duration / 60.0


def test_the_planted_frequency_and_amplitude_are_recovered(
    learned: tuple[FaceStyle, float],
) -> None:
    face, minutes = learned
    assert face.provenance.source == "corpus-face-track"
    assert face.provenance.raise_count == round(PLAN.eyebrow_raise_rate_per_min * minutes)
    half_event = 0.5 / minutes
    assert abs(face.eyebrow_raise_rate_per_min - PLAN.eyebrow_raise_rate_per_min) <= half_event
    assert abs(face.eyebrow_amplitude_mean - PLAN.eyebrow_amplitude_mean) <= AMPLITUDE_TOLERANCE
    assert abs(face.eyebrow_amplitude_sd - PLAN.eyebrow_amplitude_sd) <= AMPLITUDE_TOLERANCE
    assert PLAN.blink_rate_per_min is not None
    assert abs(face.blink_rate_per_min - PLAN.blink_rate_per_min) <= half_event
    learned_timing = (face.eyebrow_rise_s, face.eyebrow_hold_s, face.eyebrow_decay_s)
    for got, planted in zip(learned_timing, (PLAN.rise_s, PLAN.hold_s, PLAN.decay_s), strict=True):
        assert got is not None and abs(got - planted) <= TIMING_TOLERANCE_S
    assert PLAN.apex_offset_s is not None and face.eyebrow_apex_offset_s is not None
    assert abs(face.eyebrow_apex_offset_s - PLAN.apex_offset_s) <= APEX_OFFSET_TOLERANCE_S
    # Learned, not the demo constant JL would otherwise get.
    assert face != shipped_profiles()["jl"].face


def test_without_the_track_the_demo_values_are_used(demo_builds: dict[str, DemoBuild]) -> None:
    plain = demo_builds["jl-demo"].demo.corpus
    assert plain.face is None
    profile = build_profile(
        plain, analyzer=SpeechAnalyzer.load(), builder_options=BuilderOptions(speaker="jl")
    )
    assert profile.face == shipped_profiles()["jl"].face
    assert profile.face is not None and profile.face.provenance.source == "demo-constant"
    assert "demo constants" in profile.face.provenance.citation
