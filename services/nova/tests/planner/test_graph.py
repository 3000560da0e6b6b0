"""The generation graph (§5.1): nodes, arcs and TaggedSpeech's default information structure."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_tools.synthetic.lookup_analyzer import LookupAnalysis, LookupAnalyzer, LookupTagSpan
from nova.planner.content_words import is_content_word, last_content_word
from nova.planner.errors import AnalysisMismatchError
from nova.planner.graph import Arc, ArcKind, build_graph


def test_nodes_are_word_starts_then_the_last_end(speech_maker, analyzer) -> None:
    speech = speech_maker(["you will never go", "and all of it"])
    graph = build_graph(speech, analyzer.analyze([w.text for w in speech.words], "en"))
    assert graph.node_times_s.shape == (len(speech.words) + 1,)
    np.testing.assert_array_equal(graph.node_times_s[:-1], [w.start for w in speech.words])
    assert graph.node_times_s[-1] == speech.words[-1].end
    assert len(graph.of(ArcKind.WORD)) == len(graph.of(ArcKind.LEMMA)) == len(speech.words)
    tags = [(a.label, a.start_word, a.end_word) for a in graph.of(ArcKind.TAG)]
    assert tags == [
        ("ADDRESSEE", 0, 1), ("NEGATION", 2, 3), ("LOCOMOTION", 3, 4),
        ("CONJ_SEQ", 4, 5), ("TOTALITY", 5, 6),
    ]  # fmt: skip
    arc = graph.of(ArcKind.UTTERANCE)[1]
    assert graph.start_s(arc) == speech.words[4].start and graph.end_s(arc) == speech.words[7].end


def test_utterance_without_structure_is_a_rheme_focused_on_its_last_content_word(
    speech_maker, analyzer
) -> None:
    speech = speech_maker(["I saw the cat and the", "it is in the", "the war is lost."])
    graph = build_graph(speech, analyzer.analyze([w.text for w in speech.words], "en"))
    utterances = graph.of(ArcKind.UTTERANCE)
    assert [(r.start_word, r.end_word) for r in graph.of(ArcKind.RHEME)] == [
        (u.start_word, u.end_word) for u in utterances
    ]
    foci = [graph.text(f) for f in graph.of(ArcKind.FOCUS)]
    # "cat" is the last content word; "it is in the" has none, so its last word; "lost."
    # keeps its punctuation in the text but is a content word.
    assert foci == ["cat", "the", "lost."]
    assert graph.defaulted_utterances == (0, 1, 2)


def test_given_structure_is_kept_and_a_given_focus_is_not_duplicated(
    speech_maker, analyzer
) -> None:
    speech = speech_maker(
        ["during the battle rebels came", "they went home now"],
        information=[("theme", 0, 3), ("rheme", 3, 5), ("focus", 4, 5), ("focus", 6, 7)],
    )
    graph = build_graph(speech, analyzer.analyze([w.text for w in speech.words], "en"))
    assert [(a.start_word, a.end_word) for a in graph.of(ArcKind.THEME)] == [(0, 3)]
    # The second utterance has only a focus: it becomes a rheme and keeps that focus.
    assert [(a.start_word, a.end_word) for a in graph.of(ArcKind.RHEME)] == [(3, 5), (5, 9)]
    assert [(a.start_word, a.end_word) for a in graph.of(ArcKind.FOCUS)] == [(4, 5), (6, 7)]
    assert graph.defaulted_utterances == (1,)


def test_no_utterances_means_one_utterance(analyzer, speech_maker) -> None:
    speech = speech_maker(["a b c"]).model_copy(update={"utterances": ()})
    graph = build_graph(speech, analyzer.analyze([w.text for w in speech.words], "en"))
    assert graph.of(ArcKind.UTTERANCE) == (Arc(0, 3, ArcKind.UTTERANCE),)


def test_content_words_per_language() -> None:
    assert not is_content_word("The", "en") and is_content_word("cat,", "en")
    assert not is_content_word("und", "de-AT") and is_content_word("Krieg", "de")
    assert not is_content_word("--", "en")
    # A language without a stop-word list: every word with a letter is content.
    assert is_content_word("the", "xx")
    assert last_content_word(["the", "of"], "en") is None


def test_analysis_that_does_not_fit_the_words_is_an_error(speech_maker) -> None:
    speech = speech_maker(["a b c"])
    with pytest.raises(AnalysisMismatchError, match="2 lemmas for 3 words"):
        build_graph(speech, LookupAnalysis(("a", "b"), ()))
    with pytest.raises(AnalysisMismatchError, match="within the 3 words"):
        build_graph(speech, LookupAnalysis(("a", "b", "c"), (LookupTagSpan("X", 2, 4),)))
    assert LookupAnalyzer({}).analyze(["a"], "en").tags == ()
