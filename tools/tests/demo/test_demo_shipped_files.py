"""The committed demo corpora and profiles are exactly what the shipped seeds regenerate."""

from __future__ import annotations

import pytest

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.profile import GestureProfile
from gesture_tools.demo.build import DemoBuild, build_speaker_profile, corpus_path, profile_path
from gesture_tools.demo.corpus import build_demo_corpus, corpus_json
from gesture_tools.demo.data_files import load_demo_spec
from nova.profile.shipped import shipped_profiles
from nova.profile.store import profile_bytes
from nova.speech import SpeechAnalyzer

REGENERATE = (
    "regenerate with `uv run python -m gesture_tools.demo.build` (tag tables or generator changed?)"
)
SPEAKERS = ("jl-demo", "mr-demo")


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_regenerated_corpus_equals_committed_file(
    demo_builds: dict[str, DemoBuild], corpus_id: str
) -> None:
    build = demo_builds[corpus_id]
    committed = corpus_path(build.spec).read_bytes()
    assert build.corpus_bytes == committed, f"{corpus_path(build.spec)} is stale: {REGENERATE}"


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_rebuilt_profile_equals_committed_file(
    demo_builds: dict[str, DemoBuild], corpus_id: str
) -> None:
    build = demo_builds[corpus_id]
    committed = profile_path(build.spec).read_bytes()
    assert build.profile_bytes == committed, f"{profile_path(build.spec)} is stale: {REGENERATE}"


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_profile_built_from_committed_corpus_equals_committed_profile(corpus_id: str) -> None:
    spec = load_demo_spec().speaker(corpus_id)
    corpus = AnnotatedCorpus.model_validate_json(corpus_path(spec).read_bytes())
    profile = build_speaker_profile(spec, corpus, SpeechAnalyzer.load())
    assert profile_bytes(profile) == profile_path(spec).read_bytes(), REGENERATE


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_committed_files_parse_and_describe_themselves(corpus_id: str) -> None:
    spec = load_demo_spec().speaker(corpus_id)
    corpus = AnnotatedCorpus.model_validate_json(corpus_path(spec).read_bytes())
    profile = GestureProfile.model_validate_json(profile_path(spec).read_bytes())
    assert corpus.source.format == "synthetic"
    for text in (corpus.source.note, profile.description):
        assert text is not None
        assert "Reconstruction from published statistics" in text
        assert "not the original annotations" in text
        assert "written for this project" in text
    assert profile.speaker == spec.profile_id
    assert profile.display_name == spec.display_name
    assert profile.rotation_rules == spec.rotation_rules
    assert shipped_profiles()[spec.profile_id] == profile


def test_generation_is_deterministic_for_a_seed() -> None:
    spec = load_demo_spec().speaker("mr-demo")
    analyzer = SpeechAnalyzer.load()
    first = corpus_json(build_demo_corpus(spec, analyzer).corpus)
    assert corpus_json(build_demo_corpus(spec, analyzer).corpus) == first
    other = spec.model_copy(update={"seed": spec.seed + 1})
    assert corpus_json(build_demo_corpus(other, analyzer).corpus) != first
