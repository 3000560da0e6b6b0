"""The demo corpora meet the paper's published figures (Tables I, II, V, §3.1, Fig. 9) and
are annotated consistently (affiliates on tagged words, ordered words, durations)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from gesture_schemas.enums import InformationKind, MonologueLabel
from gesture_tools.demo.build import DemoBuild
from gesture_tools.demo.data_files import load_lexeme_tags
from gesture_tools.demo.spec import HANDEDNESS_ORDER
from gesture_tools.demo.statistics import LARGE_UNIT, corpus_figures
from nova.speech import SpeechAnalyzer

SPEAKERS = ("jl-demo", "mr-demo")
TABLE_V = {"jl-demo": (544.0, 574, 229, 70), "mr-demo": (511.0, 496, 192, 54)}
TABLE_I = {
    "jl-demo": {"1": 25, "2": 11, "3": 12, "4": 4, "5": 8, "6": 4, LARGE_UNIT: 6},
    "mr-demo": {"1": 18, "2": 9, "3": 6, "4": 8, "5": 5, "6": 2, LARGE_UNIT: 6},
}
TABLE_II = {
    "jl-demo": {
        "Cup": 24.4,
        "PointingAbstract": 8.9,
        "PointingPerson": 6.7,
        "HandClap": 6.7,
        "Shrug": 6.2,
        "Progressive": 4.4,
    },
    "mr-demo": {
        "Cup": 6.9,
        "RaisedIndexfinger": 6.9,
        "FlingDown": 5.8,
        "Wipe": 5.8,
        "Beat": 5.3,
        "Calm": 5.3,
    },
}
DISTINCT = {"jl-demo": 35, "mr-demo": 31}
TOLERANCE_PP = 2.0


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_table_v_counts_exactly(demo_builds: dict[str, DemoBuild], corpus_id: str) -> None:
    f = corpus_figures(demo_builds[corpus_id].demo.corpus)
    assert (f.duration_s, f.phases, f.gestures, f.units) == TABLE_V[corpus_id]
    profile = demo_builds[corpus_id].profile
    assert (profile.gesture_count, profile.unit_count) == TABLE_V[corpus_id][2:]


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_table_i_unit_sizes_exactly(demo_builds: dict[str, DemoBuild], corpus_id: str) -> None:
    build = demo_builds[corpus_id]
    f = corpus_figures(build.demo.corpus)
    assert f.table_i_counts() == TABLE_I[corpus_id]
    assert sum(f.unit_sizes) == TABLE_V[corpus_id][2]
    assert sorted(n for n in f.unit_sizes if n > 6) == sorted(build.spec.large_unit_sizes)
    profile_sizes = {int(k): v for k, v in build.profile.unit_sizes.items()}
    assert sorted(n for n, c in profile_sizes.items() for _ in range(c)) == sorted(f.unit_sizes)


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_table_ii_top_six_within_two_points(
    demo_builds: dict[str, DemoBuild], corpus_id: str
) -> None:
    build = demo_builds[corpus_id]
    f = corpus_figures(build.demo.corpus)
    for lexeme, percent in TABLE_II[corpus_id].items():
        assert abs(100 * f.lexeme_share(lexeme) - percent) <= TOLERANCE_PP, lexeme
        assert abs(100 * build.profile.lexeme_frequency[lexeme] - percent) <= TOLERANCE_PP
    top = sorted(f.lexeme_counts.items(), key=lambda kv: -kv[1])[:6]
    assert {name for name, _ in top} == set(TABLE_II[corpus_id])
    sixth = min(f.lexeme_counts[name] for name in TABLE_II[corpus_id])
    assert all(
        count < sixth for name, count in f.lexeme_counts.items() if name not in TABLE_II[corpus_id]
    )


def test_lexeme_subsets_of_section_3_1(demo_builds: dict[str, DemoBuild]) -> None:
    used = {c: set(corpus_figures(demo_builds[c].demo.corpus).lexeme_counts) for c in SPEAKERS}
    assert {c: len(u) for c, u in used.items()} == DISTINCT
    assert len(used["jl-demo"] & used["mr-demo"]) == 27
    assert len(used["jl-demo"] | used["mr-demo"]) == 39


def test_fig_9_handedness_caption(demo_builds: dict[str, DemoBuild]) -> None:
    jl = corpus_figures(demo_builds["jl-demo"].demo.corpus)
    mr = corpus_figures(demo_builds["mr-demo"].demo.corpus)
    both = HANDEDNESS_ORDER.index(HANDEDNESS_ORDER[0])
    rh, lh = 1, 2
    # "MR uses 2H more often than JL."
    assert mr.handedness[both] > jl.handedness[both]
    # "JL stays in one mode more often than MR": every self-transition is higher.
    assert np.all(np.diag(jl.transitions) > np.diag(mr.transitions))
    # "A switch from RH to LH and vice versa is rarely done by either speaker."
    for f in (jl, mr):
        assert f.transitions[rh, lh] < 0.10
        assert f.transitions[lh, rh] < 0.10
    for build in demo_builds.values():
        bigram = build.profile.handedness_bigram
        assert bigram["RH"]["LH"] < 0.10
        assert bigram["LH"]["RH"] < 0.10
    assert (
        demo_builds["mr-demo"].profile.handedness["2H"]
        > demo_builds["jl-demo"].profile.handedness["2H"]
    )


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_every_affiliate_lies_on_a_fitting_tag(
    demo_builds: dict[str, DemoBuild], corpus_id: str
) -> None:
    corpus = demo_builds[corpus_id].demo.corpus
    analysis = SpeechAnalyzer.load().analyze([w.text for w in corpus.words], corpus.language)
    tag_of = {(t.start_word, t.end_word): t.tag for t in analysis.tags}
    affinity = load_lexeme_tags().affinity
    for phrase in corpus.phrases:
        assert phrase.lexical_affiliate is not None
        span = (phrase.lexical_affiliate.start_word, phrase.lexical_affiliate.end_word)
        assert span in tag_of, f"{phrase.lexeme} affiliate {span} is not a tag span"
        assert tag_of[span] in affinity[phrase.lexeme], (phrase.lexeme, tag_of[span])


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_tracks_are_consistent(demo_builds: dict[str, DemoBuild], corpus_id: str) -> None:
    corpus = demo_builds[corpus_id].demo.corpus
    starts = np.array([w.start for w in corpus.words])
    ends = np.array([w.end for w in corpus.words])
    assert np.all(ends >= starts) and np.all(starts[1:] >= ends[:-1])
    assert abs(ends[-1] - corpus.media_duration) < 2.0
    phases = corpus.phases
    assert all(b.start >= a.end - 1e-9 for a, b in itertools.pairwise(phases))
    assert all(p.end - p.start >= 0.099 for p in phases)
    units = corpus.units
    assert all(b.start > a.end for a, b in itertools.pairwise(units))
    cores = [p for p in phases if p.kind.value == "stroke"] + [
        p for p in phases if p.kind.value == "hold"
    ]
    for phrase in corpus.phrases:
        co = phrase.co_occurrence
        assert co is not None
        core = next(
            p for p in cores if phrase.start <= p.start < phrase.end and p.end <= phrase.end
        )
        overlapping = np.flatnonzero((starts < core.end) & (ends > core.start))
        if overlapping.size:
            # The co-occurrence is exactly the words that overlap the stroke (or the hold).
            assert (co.start_word, co.end_word) == (overlapping[0], overlapping[-1] + 1)
        else:
            # A stroke in a pause co-occurs with one neighbouring word.
            assert co.end_word - co.start_word == 1
        if phrase.handedness.value == "2H":
            assert phrase.shoulder_width is not None and phrase.hand_separation_1 is not None
        else:
            assert phrase.shoulder_width is None and phrase.hand_separation_1 is None


@pytest.mark.parametrize("corpus_id", SPEAKERS)
def test_information_structure_per_utterance(
    demo_builds: dict[str, DemoBuild], corpus_id: str
) -> None:
    corpus = demo_builds[corpus_id].demo.corpus
    assert {u.start_word for u in corpus.utterances} >= {0}
    covered = sum(u.end_word - u.start_word for u in corpus.utterances)
    assert covered == len(corpus.words)
    for u in corpus.utterances:
        inside = [
            s for s in corpus.information_structure if u.start_word <= s.start_word < u.end_word
        ]
        kinds = [s.kind for s in inside]
        assert kinds.count(InformationKind.RHEME) == 1
        assert kinds.count(InformationKind.FOCUS) == 1
        assert all(s.end_word <= u.end_word for s in inside)


def test_jl_jokes_are_labelled_and_about_ten_seconds(demo_builds: dict[str, DemoBuild]) -> None:
    corpus = demo_builds["jl-demo"].demo.corpus
    segments = corpus.monologue_segments
    openings = [s for s in segments if s.label is MonologueLabel.JOKE_OPENING]
    punchlines = [s for s in segments if s.label is MonologueLabel.PUNCHLINE]
    assert len(openings) == len(punchlines) >= 40
    durations = [
        corpus.words[p.end_word - 1].end - corpus.words[o.start_word].start
        for o, p in zip(openings, punchlines, strict=True)
    ]
    assert all(p.start_word == o.end_word for o, p in zip(openings, punchlines, strict=True))
    assert 7.0 <= float(np.median(durations)) <= 13.0
    assert demo_builds["mr-demo"].demo.corpus.monologue_segments == ()
