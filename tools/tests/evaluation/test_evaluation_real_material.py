"""The protocol's ceiling: scored on build segments only, and against cases with a known answer.

Each build segment's window lies in the build part and overlaps no held-out window; a planted
overlap is refused; identical speakers give exactly 0.5 in both tests; a planted difference is
found; Test 2's interval resamples segments, not pairs.
"""

from __future__ import annotations

import dataclasses
from importlib import resources

import numpy as np
import pytest

from gesture_schemas.profile import GestureProfile
from gesture_tools.evaluation.corpus_split import split_corpus
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.real_material import (
    all_pairs_recognizability,
    build_recreations,
    build_windows_s,
    pair_table_interval,
)
from gesture_tools.evaluation.script_observer import ScriptObserver
from gesture_tools.evaluation.study import SpeakerSplit, demo_corpus
from gesture_tools.synthetic.script_features import planted_scripts


@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_every_build_window_is_in_the_build_part_and_in_no_held_out_window(
    corpus_id: str,
) -> None:
    corpus = demo_corpus(corpus_id)
    split = split_corpus(corpus)
    windows = build_windows_s(corpus, split)
    assert len(windows) == len(split.build_spans_s)
    for (a, b), (lo, hi) in zip(windows, split.build_spans_s, strict=True):
        assert lo <= a < b <= hi
        assert all(b <= c or d <= a for c, d in split.held_out_windows_s)


def test_a_build_window_over_a_held_out_segment_is_refused() -> None:
    corpus = demo_corpus("jl-demo")
    split = split_corpus(corpus)
    profile = GestureProfile.model_validate_json(
        resources.files("nova").joinpath("data", "profiles", "jl.json").read_text("utf-8")
    )
    planted = dataclasses.replace(
        split, build_spans_s=(*split.build_spans_s, split.held_out_windows_s[0])
    )
    with pytest.raises(EvaluationError, match="overlaps the held-out window"):
        build_recreations(SpeakerSplit("jl", corpus, planted, profile, ()))


def test_identical_speakers_give_exactly_one_half() -> None:
    rng = np.random.default_rng(3)
    training = planted_scripts(rng, 10, (0.4, 0.3, 0.2, 0.1))
    observers = {"a": ScriptObserver.learn(training), "b": ScriptObserver.learn(training)}
    tested = {
        "a": planted_scripts(rng, 9, (0.4, 0.3, 0.2, 0.1)),
        "b": planted_scripts(rng, 7, (0.1, 0.2, 0.3, 0.4)),
    }
    result, _single, pair = all_pairs_recognizability(tested, observers)
    assert result.single_accuracy == 0.5
    assert result.pair_accuracy == 0.5
    assert result.pair_count == 9 * 7
    assert pair == (0.5, 0.5)


def test_a_planted_difference_is_found() -> None:
    rng = np.random.default_rng(4)
    a_p, b_p = (0.7, 0.1, 0.1, 0.1), (0.1, 0.1, 0.1, 0.7)
    observers = {
        "a": ScriptObserver.learn(planted_scripts(rng, 7, a_p)),
        "b": ScriptObserver.learn(planted_scripts(rng, 7, b_p)),
    }
    tested = {"a": planted_scripts(rng, 10, a_p), "b": planted_scripts(rng, 8, b_p)}
    result, single, pair = all_pairs_recognizability(tested, observers)
    assert result.single_accuracy > 0.9 and single[0] > 0.8
    assert result.pair_accuracy > 0.95 and pair[0] > 0.9


def test_the_pair_interval_resamples_segments_not_pairs() -> None:
    # One segment of speaker a is always judged wrong, the others right: with 4 x 25 pairs
    # treated as independent the interval would be narrow; resampling a's 4 segments it is wide.
    table = np.ones((4, 25))
    table[0, :] = 0.0
    low, high = pair_table_interval(table)
    assert low <= 0.5 and high == 1.0
    with pytest.raises(EvaluationError, match="two speakers"):
        all_pairs_recognizability(
            {"a": []},
            {"a": ScriptObserver.learn(planted_scripts(np.random.default_rng(5), 2, (0.25,) * 4))},
        )
