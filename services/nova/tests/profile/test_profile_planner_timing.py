"""ΔT_end and ΔT_start as the generator reads them: the profile's offsets fed to the planner's
own timing rule (§5.2.4, `nova.planner.unit_planning.nominal_timing`) put a stroke (or hold) of
a lexeme with one sample exactly 0.3 s (§5.2.4's conservative offset) before where the corpus
annotated it, when the trigger words are the annotated lexical affiliate."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_schemas.enums import Handedness, Handshape
from gesture_schemas.speech import TaggedSpeech, Utterance
from nova.planner.frames import CandidateFrame, HandednessChoice, SelectedFrame, SpecifiedFrame
from nova.planner.graph import Arc, ArcKind, build_graph
from nova.planner.unit_planning import PlanningContext, nominal_timing
from nova.profile.builder import build_profile
from nova.profile.gestures import annotated_gestures
from nova.speech import SpeechAnalyzer

from .fakes import TAGS, FakeAnalyzer, hand_corpus


def _frame(lexeme: str, hand: Handedness, first_word: int, end_word: int) -> SpecifiedFrame:
    tag = Arc(first_word, end_word, ArcKind.TAG, "A")
    candidate = CandidateFrame(
        lexeme, tag, Arc(first_word, end_word, ArcKind.GESTURE, lexeme), "lexical-affiliate", 1.0
    )
    return SpecifiedFrame(
        SelectedFrame(candidate, "^", 1.0, 1.0),
        HandednessChoice(hand, 1.0, 1.0, 1.0, 1.0),
        Handshape.OPEN_RELAXED,
    )


@pytest.mark.parametrize("phrase_index", [2, 3])  # g2 Wipe (s-gesture), g3 RaisedIndexfinger (h)
def test_planner_timing_from_the_profile_reproduces_the_annotation(phrase_index: int) -> None:
    corpus = hand_corpus()
    profile = build_profile(corpus, analyzer=FakeAnalyzer(TAGS))
    speech = TaggedSpeech(
        language="en", words=corpus.words, utterances=(Utterance(start_word=0, end_word=10),)
    )
    analysis = SpeechAnalyzer.load().analyze([w.text for w in speech.words], "en")
    graph = build_graph(speech, analysis)
    context = PlanningContext(graph=graph, profile=profile, rng=np.random.default_rng(0))
    gesture = annotated_gestures(corpus)[phrase_index]
    phrase = gesture.phrase
    assert phrase.lexical_affiliate is not None
    (sample,) = [s for s in profile.gesture_db if s.lexeme == phrase.lexeme]
    frame = _frame(
        phrase.lexeme,
        phrase.handedness,
        phrase.lexical_affiliate.start_word,
        phrase.lexical_affiliate.end_word,
    )
    timing = nominal_timing(context, frame, sample)
    if gesture.kind == "s":
        # ΔT_end > 0 means the annotated stroke ended before the affiliate word did
        assert profile.delta_t_end[phrase.lexeme].mean > 0
        assert timing.main_end_s + 0.3 == pytest.approx(gesture.main_stroke_end_s)
    else:
        assert timing.kind == "h"
        assert timing.main_start_s + 0.3 == pytest.approx(gesture.hold_start_s)
