"""The rotations of the alternate split and the pooled figures over them, on known answers.

Every rotation's parts partition the segments, and over the five rotations each segment is held
out twice and built three times; rotation 0 is the single split of `make eval`; identical
speakers pool to exactly 0.5; a planted difference is found; the intervals that resample
segments are wider than the ones that take every judgement as independent when one segment is
always judged wrong, and with one rotation they are the single-split study's.
"""

from __future__ import annotations

import functools
from collections import Counter

import numpy as np
import pytest

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.cluster_bootstrap import cluster_interval, two_way_interval
from gesture_tools.evaluation.corpus_split import (
    ALTERNATE_PATTERN,
    ROTATIONS,
    CorpusSplit,
    rotation_flags,
    segment_count,
    segment_spans_s,
    split_by_segments,
    split_corpus,
)
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.real_material import pair_table_interval
from gesture_tools.evaluation.recognizability import LabelledScript
from gesture_tools.evaluation.rotation_pool import RotationFigures, pool
from gesture_tools.evaluation.rotation_study import judge_segments, judge_trials, segment_of
from gesture_tools.evaluation.rotations import main
from gesture_tools.evaluation.script_observer import ScriptObserver
from gesture_tools.evaluation.study import demo_corpus
from gesture_tools.synthetic.script_features import planted_scripts

A_P, B_P = (0.7, 0.1, 0.1, 0.1), (0.1, 0.1, 0.1, 0.7)


@functools.cache
def _rotations(corpus_id: str) -> tuple[AnnotatedCorpus, tuple[CorpusSplit, ...]]:
    corpus = demo_corpus(corpus_id)
    return corpus, tuple(split_corpus(corpus, "alternate", r) for r in range(ROTATIONS))


def _parts(corpus: AnnotatedCorpus, split: CorpusSplit) -> tuple[list[int], list[int]]:
    """(build, held-out) segment indices of `split`."""
    segments = segment_spans_s(corpus)
    build = [segments.index(span) for span in split.build_spans_s]
    held = [segment_of(window, segments) for window in split.held_out_windows_s]
    return build, held


@pytest.mark.parametrize("count", [1, 5, 7, 14, 18])
def test_over_the_rotations_each_segment_is_built_three_times_and_held_out_twice(
    count: int,
) -> None:
    built = np.sum([rotation_flags(count, r) for r in range(ROTATIONS)], axis=0)
    assert built.tolist() == [3] * count
    assert rotation_flags(count, 0) == tuple(ALTERNATE_PATTERN[k % 5] for k in range(count))
    # rotation r is rotation 0 shifted by r segments
    assert rotation_flags(count + 2, 2)[2:] == rotation_flags(count, 0)


@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_every_rotation_partitions_the_corpus_segments(corpus_id: str) -> None:
    corpus, splits = _rotations(corpus_id)
    count = segment_count(corpus)
    built: Counter[int] = Counter()
    held_out: Counter[int] = Counter()
    for rotation, split in enumerate(splits):
        build, held = _parts(corpus, split)
        assert not set(build) & set(held), f"rotation {rotation}: a segment in both parts"
        assert sorted(build + held) == list(range(count)), f"rotation {rotation}"
        assert build == [k for k, flag in enumerate(rotation_flags(count, rotation)) if flag]
        built.update(build)
        held_out.update(held)
    assert built == dict.fromkeys(range(count), 3)
    assert held_out == dict.fromkeys(range(count), 2)


@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_rotation_zero_is_the_single_split(corpus_id: str) -> None:
    corpus, splits = _rotations(corpus_id)
    count = segment_count(corpus)
    today = split_by_segments(corpus, [ALTERNATE_PATTERN[k % 5] for k in range(count)])
    assert splits[0] == split_corpus(corpus) == today
    assert splits[1].build_spans_s != splits[0].build_spans_s


def test_a_rotation_that_does_not_exist_is_refused() -> None:
    corpus = demo_corpus("mr-demo")
    with pytest.raises(EvaluationError, match=r"rotations 0\.\.4"):
        split_corpus(corpus, "alternate", ROTATIONS)
    with pytest.raises(EvaluationError, match="contiguous split has no rotations"):
        split_corpus(corpus, "contiguous", 1)


@pytest.mark.parametrize("argument", ["5", "0,-1", "one", ""])
def test_the_command_refuses_a_rotation_that_does_not_exist(
    argument: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["--rotations", argument, "--no-generated"]) == 2
    assert "--rotations takes" in capsys.readouterr().err


def _rotated(
    rng: np.random.Generator, models: dict[str, ScriptObserver], a_p: tuple[float, ...]
) -> list[RotationFigures]:
    """Three rotations of 'a' (6 segments) and 'b' (5), each judging the segments it builds."""
    a_segments = dict(enumerate(planted_scripts(rng, 6, a_p)))
    b_segments = dict(enumerate(planted_scripts(rng, 5, B_P)))
    out = []
    for r in range(3):
        a_flags, b_flags = rotation_flags(6, r), rotation_flags(5, r)
        tested = {
            "a": {k: x for k, x in a_segments.items() if a_flags[k]},
            "b": {k: x for k, x in b_segments.items() if b_flags[k]},
        }
        out.append(judge_segments(r, tested, models))
    return out


def test_identical_speakers_pool_to_exactly_one_half() -> None:
    rng = np.random.default_rng(11)
    training = planted_scripts(rng, 8, A_P)
    same = {"a": ScriptObserver.learn(training), "b": ScriptObserver.learn(training)}
    pooled = pool("scripts", "real", _rotated(rng, same, A_P), two_way=True)
    assert pooled.single_accuracy == 0.5 and pooled.pair_accuracy == 0.5
    assert pooled.single_interval == (0.5, 0.5) and pooled.pair_interval == (0.5, 0.5)
    # every rotation judged its build segments, and every pair of them
    built = [(sum(rotation_flags(6, r)), sum(rotation_flags(5, r))) for r in range(3)]
    assert built == [(4, 3), (4, 3), (3, 3)]
    assert pooled.single_count == sum(a + b for a, b in built)
    assert pooled.pair_count == sum(a * b for a, b in built)
    trials = [
        LabelledScript(s, f"t#{k}", x)
        for s in ("a", "b")
        for k, x in enumerate(planted_scripts(rng, 4, A_P))
    ]
    generated = pool(
        "scripts", "generated", [judge_trials(r, trials, same) for r in range(3)], two_way=False
    )
    assert generated.single_accuracy == 0.5 and generated.pair_accuracy == 0.5
    assert generated.single_clusters == {"": 4} and generated.pair_count == 3 * 4


def test_a_planted_difference_is_found_pooled() -> None:
    rng = np.random.default_rng(12)
    models = {
        "a": ScriptObserver.learn(planted_scripts(rng, 8, A_P)),
        "b": ScriptObserver.learn(planted_scripts(rng, 8, B_P)),
    }
    pooled = pool("scripts", "real", _rotated(rng, models, A_P), two_way=True)
    assert pooled.single_accuracy > 0.8 and pooled.single_interval[0] > 0.5  # chance excluded
    assert pooled.pair_accuracy > 0.95
    assert pooled.single_clusters == {"a": 6, "b": 5}


def test_resampling_segments_is_wider_when_one_segment_is_always_wrong() -> None:
    # 10 segments judged in 3 rotations each; segment 0 is wrong every time, the others right
    sums = [0.0] + [3.0] * 9
    counts = [3] * 10
    flat = [0.0] * 3 + [1.0] * 27
    by_segment = cluster_interval([(sums, counts)])
    independent = bootstrap_interval(flat)
    assert by_segment[1] - by_segment[0] > independent[1] - independent[0]
    assert by_segment[0] < independent[0] and by_segment[1] == 1.0
    # Test 2: a's segment 0 always wrong beside each of b's 8 segments, in 3 rotations
    pair_sums = np.full((4, 8), 3.0)
    pair_sums[0, :] = 0.0
    pair_counts = np.full((4, 8), 3.0)
    two_way = two_way_interval(pair_sums, pair_counts)
    pairs_flat = bootstrap_interval(np.repeat((pair_sums / 3.0).ravel(), 3).tolist())
    assert two_way[1] - two_way[0] > 2 * (pairs_flat[1] - pairs_flat[0])


def test_one_rotation_gives_the_single_split_intervals() -> None:
    rng = np.random.default_rng(13)
    table = (rng.random((11, 8)) < 0.8).astype(float)
    assert two_way_interval(table, np.ones_like(table)) == pair_table_interval(table)
    scores = (rng.random(40) < 0.7).astype(float)
    assert cluster_interval([(scores.tolist(), [1] * 40)]) == bootstrap_interval(scores.tolist())
