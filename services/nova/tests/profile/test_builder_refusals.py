"""Corpora the builder refuses, each with a message naming the element."""

from __future__ import annotations

import pytest

from gesture_schemas.corpus import AnnotatedCorpus, PhaseKind, UnitAnnotation
from nova.api.problem_map import NOVA_PROBLEMS
from nova.profile.builder import build_profile
from nova.profile.errors import ProfileBuildError
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind

from .fakes import TAGS, FakeAnalyzer, hand_corpus, phase


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, NOVA_PROBLEMS).status


def _refused(corpus: AnnotatedCorpus, analyzer: FakeAnalyzer | None = None) -> str:
    with pytest.raises(ProfileBuildError) as caught:
        build_profile(corpus, analyzer=analyzer or FakeAnalyzer(TAGS))
    assert http_status(caught.value) == 422
    return caught.value.detail


def test_phrase_without_stroke_or_hold() -> None:
    corpus = hand_corpus()
    phases = tuple(p for p in corpus.phases if not (9.0 <= p.start < 9.5))
    detail = _refused(corpus.model_copy(update={"phases": phases}))
    assert "phrases[4] (Cup, 9.000–9.500 s)" in detail and "no stroke and no hold" in detail


def test_gesture_outside_every_unit_and_unit_without_gesture() -> None:
    corpus = hand_corpus()
    detail = _refused(corpus.model_copy(update={"units": corpus.units[:2]}))
    assert "phrases[4]" in detail and "no unit" in detail
    extra = (*corpus.units, UnitAnnotation(start=9.85, end=9.95))
    assert "units[3]" in _refused(corpus.model_copy(update={"units": extra}))


def test_unsupported_language_is_a_build_error() -> None:
    corpus = hand_corpus().model_copy(update={"language": "fr"})
    assert "language 'fr'" in _refused(corpus)


def test_zero_length_stroke_phases() -> None:
    corpus = hand_corpus()
    phases = list(corpus.phases)
    phases[3] = phase(PhaseKind.STROKE, 2.0, 2.0, 3)
    assert "do not increase" in _refused(corpus.model_copy(update={"phases": tuple(phases)}))


def test_missing_location_1_and_unnormalizable_separation() -> None:
    corpus = hand_corpus()
    phrases = list(corpus.phrases)
    phrases[1] = phrases[1].model_copy(update={"location_1": None})
    assert "no location 1" in _refused(corpus.model_copy(update={"phrases": tuple(phrases)}))
    phrases = list(corpus.phrases)
    phrases[2] = phrases[2].model_copy(update={"shoulder_width": None})
    assert "no shoulder width" in _refused(corpus.model_copy(update={"phrases": tuple(phrases)}))
