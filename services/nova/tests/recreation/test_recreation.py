"""Re-creation (Fig. 2): an annotated segment becomes a script that reproduces it."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

from gesture_schemas.corpus import AnnotatedCorpus, PhaseKind
from gesture_schemas.enums import Handshape, PhaseStructure, RestPose
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import WordSpan
from nova.corpus.load import import_corpus
from nova.planner.lexicon import gesture_lexicon
from nova.profile.builder import build_profile
from nova.recreation import RecreationError, recreate

FIXTURES = Path(__file__).parents[1] / "corpus" / "fixtures"


def _load_fakes() -> ModuleType:
    """The profile tests' hand-made corpus (tests/ is not a package, so load it by path)."""
    path = Path(__file__).parents[1] / "profile" / "fakes.py"
    spec = importlib.util.spec_from_file_location("nova_test_profile_fakes", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while being built
    spec.loader.exec_module(module)
    return module


_fakes = _load_fakes()
TAGS, FakeAnalyzer, hand_corpus = _fakes.TAGS, _fakes.FakeAnalyzer, _fakes.hand_corpus
MS = 1e-3


def _annotated_stroke_ends(corpus: AnnotatedCorpus) -> list[list[float]]:
    """Per phrase, every stroke end straight from the phase track (multi-strokes divided)."""
    out = []
    for phrase in corpus.phrases:
        ends: list[float] = []
        for p in corpus.phases:
            inside = phrase.start <= (p.start + p.end) / 2 <= phrase.end
            if inside and p.kind is PhaseKind.STROKE:
                step = (p.end - p.start) / p.stroke_count
                ends += [p.start + step * (k + 1) for k in range(p.stroke_count)]
        out.append(ends)
    return out


@pytest.mark.parametrize("corpus_name", ["tiny.anvil", "tiny.eaf", "hand"])
def test_recreating_the_whole_corpus_reproduces_the_annotation(corpus_name: str) -> None:
    corpus = (
        hand_corpus()
        if corpus_name == "hand"
        else import_corpus((FIXTURES / corpus_name).read_bytes(), file_name=corpus_name)
    )
    script = recreate(corpus, start_s=0.0, end_s=corpus.media_duration, time_origin="corpus")
    # the real consumer's model accepts it (round trip through JSON)
    assert GestureScript.model_validate_json(script.model_dump_json()) == script
    gestures = script.gestures()
    assert len(script.units) == len(corpus.units)
    assert len(gestures) == len(corpus.phrases)
    assert [g.lexeme for g in gestures] == [p.lexeme for p in corpus.phrases]
    assert [g.handedness for g in gestures] == [p.handedness for p in corpus.phrases]
    assert [u.retraction.pose for u in script.units] == [u.retraction for u in corpus.units]
    for gesture, phrase, ends in zip(
        gestures, corpus.phrases, _annotated_stroke_ends(corpus), strict=True
    ):
        assert gesture.provenance.source == "recreated"
        assert gesture.provenance.sample_choice == "annotated"
        if ends:
            assert gesture.stroke is not None
            got = [gesture.stroke.end, *gesture.stroke.after_stroke_ends]
            assert got == pytest.approx(ends, abs=MS)
            assert gesture.stroke.count == len(ends)
            assert phrase.location_1 is not None
            assert gesture.stroke.start_position.height == phrase.location_1.height
            if phrase.location_2 is not None:
                assert gesture.stroke.end_position.radial == phrase.location_2.radial
        else:
            assert gesture.stroke is None and gesture.hold is not None
            assert gesture.hold.position is not None
        assert gesture.handshape is gesture_lexicon().default(phrase.lexeme)


def test_positions_timing_and_structure_of_the_fixture() -> None:
    corpus = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
    cup, wipe, finger = recreate(corpus, start_s=0, end_s=8, time_origin="corpus").gestures()
    assert cup.phase_structure is PhaseStructure.PREP_STROKE_HOLD
    assert (cup.start, cup.end) == (0.5, 1.6)
    assert cup.hold is not None and (cup.hold.start, cup.hold.duration) == pytest.approx((1.3, 0.3))
    assert cup.stroke is not None and cup.stroke.start_position.hand_separation == 0.6  # 60 / 100
    assert wipe.phase_structure is PhaseStructure.STROKE
    assert wipe.stroke is not None and wipe.stroke.duration == pytest.approx(0.3)
    assert finger.phase_structure is PhaseStructure.PREP_HOLD
    assert finger.hold is not None and finger.hold.start == 6.0
    assert finger.handshape is Handshape.INDEX
    assert cup.provenance.trigger_words == "attack"
    # stroke end - affiliate end, as annotated: 1.3 - 1.5
    assert cup.provenance.stroke_end_offset == pytest.approx(-0.2)


def test_segment_selects_overlapping_units_and_shifts_times() -> None:
    corpus = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
    late = recreate(corpus, start_s=5.0, end_s=7.0)
    assert [g.lexeme for g in late.gestures()] == ["RaisedIndexfinger"]
    # t0 = min(5.0, unit start 5.6, first overlapping word 6.0) = 5.0
    assert late.gestures()[0].hold.start == pytest.approx(1.0)  # type: ignore[union-attr]
    assert [w.text for w in late.words] == ["here", "today"]
    assert late.words[0].start == pytest.approx(1.0)
    early = recreate(corpus, start_s=1.0, end_s=1.2)  # inside the first unit only
    assert [g.lexeme for g in early.gestures()] == ["Cup", "Wipe"]
    assert early.units[0].retraction.pose is RestPose.AT_SIDE
    # t0 = unit start 0.5; retraction at the annotated retraction phase 2.2 s
    assert early.units[0].retraction.start == pytest.approx(2.2 - 0.5)
    empty = recreate(corpus, start_s=3.7, end_s=5.5)
    assert empty.units == ()


def test_an_affiliate_before_the_range_widens_the_window() -> None:
    # A gesture's affiliate may begin before its unit (and before the range asked for): its
    # words come along and its trigger time is not before the script's start.
    corpus = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
    phrases = tuple(
        p.model_copy(update={"lexical_affiliate": WordSpan(start_word=0, end_word=1)})
        if p.lexeme == "RaisedIndexfinger"
        else p
        for p in corpus.phrases
    )
    moved = corpus.model_copy(update={"phrases": phrases})
    first = corpus.words[0]
    assert first.start < 5.6
    script = recreate(moved, start_s=5.6, end_s=7.0)
    (finger,) = script.gestures()
    assert finger.provenance.trigger_words == first.text
    assert finger.provenance.trigger_start == pytest.approx(0.0)
    assert script.words[0].text == first.text
    # the hold starts at 6.0 s in the corpus (test above)
    assert finger.hold.start == pytest.approx(6.0 - first.start)  # type: ignore[union-attr]


def test_semantic_tags_come_from_a_profile_of_the_same_corpus() -> None:
    corpus = hand_corpus()
    profile = build_profile(corpus, analyzer=FakeAnalyzer(TAGS))
    script = recreate(corpus, start_s=0, end_s=10, speaker_profile=profile)
    assert [g.provenance.semantic_tag for g in script.gestures()] == ["A", "B", "A", "C", None]
    other = corpus.model_copy(update={"media_duration": 11.0})
    assert all(
        g.provenance.semantic_tag is None
        for g in recreate(other, start_s=0, end_s=10, speaker_profile=profile).gestures()
    )


def test_missing_location_2_and_unannotated_retraction_are_noted() -> None:
    corpus = hand_corpus()
    phrases = list(corpus.phrases)
    phrases[4] = phrases[4].model_copy(update={"location_2": None})
    units = list(corpus.units)
    units[2] = units[2].model_copy(update={"retraction": None})
    script = recreate(
        corpus.model_copy(update={"phrases": tuple(phrases), "units": tuple(units)}),
        start_s=9.0,
        end_s=9.9,
    )
    (gesture,) = script.gestures()
    assert gesture.stroke is not None
    assert gesture.stroke.end_position == gesture.stroke.start_position
    assert "location 2 not annotated" in (gesture.provenance.note or "")
    assert "retraction not annotated" in (gesture.provenance.note or "")
    assert script.units[0].retraction.pose is RestPose.AT_SIDE


@pytest.mark.parametrize(
    ("start", "end"), [(-1.0, 2.0), (3.0, 3.0), (50.0, 60.0), (0.0, float("nan"))]
)
def test_bad_ranges(start: float, end: float) -> None:
    with pytest.raises(RecreationError):
        recreate(hand_corpus(), start_s=start, end_s=end)
