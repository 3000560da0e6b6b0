"""Rules of the statistics module: retraction thresholds, affiliate tags, smoothing, mean/std."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_schemas.enums import RestPose
from gesture_schemas.profile import RetractionSample, Smoothing
from gesture_schemas.speech import WordSpan
from nova.profile.smoothing import conditional_table, distribution
from nova.profile.statistics import (
    AffiliateTagIndex,
    affiliate_tag,
    mean_std,
    retraction_thresholds,
)

from .fakes import FakeTag

C, S, P = RestPose.CLASPED, RestPose.AT_SIDE, RestPose.IN_POCKETS


def _samples(*pairs: tuple[RestPose, float | None]) -> list[RetractionSample]:
    return [RetractionSample(pose=pose, gap_to_next_unit=gap) for pose, gap in pairs]


def test_thresholds_are_midpoints_of_pose_medians() -> None:
    # medians: clasped 1.0, at-side 4.0, in-pockets 10.0 -> 2.5 and 7.0
    t = retraction_thresholds(
        _samples((C, 0.5), (C, 1.0), (C, 3.0), (S, 4.0), (P, 10.0), (P, None))
    )
    assert (t.clasped_below, t.in_pockets_above) == (2.5, 7.0)
    # every sample whose pose the rule reproduces falls on its side of the thresholds
    assert 1.0 < t.clasped_below < 4.0 < t.in_pockets_above < 10.0


def test_thresholds_fall_back_to_defaults() -> None:
    t = retraction_thresholds(_samples((S, 4.0)))
    assert (t.clasped_below, t.in_pockets_above) == (2.0, 6.0)  # ours: §5.2.4 gives no value
    t = retraction_thresholds([], default_clasped_below_s=1.0, default_in_pockets_above_s=3.0)
    assert (t.clasped_below, t.in_pockets_above) == (1.0, 3.0)
    # no at-side retraction: one boundary between clasped and in-pockets
    t = retraction_thresholds(_samples((C, 1.0), (P, 5.0)))
    assert (t.clasped_below, t.in_pockets_above) == (3.0, 3.0)
    # data midpoint above the default upper threshold: the upper one is raised, never below
    t = retraction_thresholds(_samples((C, 20.0), (S, 30.0)))
    assert t.clasped_below == 25.0 and t.in_pockets_above == 25.0


def test_affiliate_tag_takes_the_largest_overlap_then_the_earliest() -> None:
    tags = [FakeTag("A", 0, 2), FakeTag("B", 2, 5), FakeTag("C", 7, 8)]
    assert affiliate_tag(WordSpan(start_word=1, end_word=4), tags).tag == "B"  # type: ignore[union-attr]
    assert affiliate_tag(WordSpan(start_word=1, end_word=3), tags).tag == "A"  # type: ignore[union-attr]
    assert affiliate_tag(WordSpan(start_word=5, end_word=7), tags) is None


@pytest.mark.parametrize("seed", range(4))
def test_affiliate_tag_index_answers_like_the_full_scan(seed: int) -> None:
    # Random (also overlapping, unsorted) tag spans and affiliates: the index must give the
    # very span `affiliate_tag` picks over all spans, ties included.
    rng = np.random.default_rng(seed)
    tags = []
    for k in range(150):
        start = int(rng.integers(0, 200))
        tags.append(FakeTag(f"T{k % 7}", start, start + int(rng.integers(1, 9))))
    index = AffiliateTagIndex(tags)
    for _ in range(300):
        start = int(rng.integers(0, 210))
        span = WordSpan(start_word=start, end_word=start + int(rng.integers(1, 6)))
        assert index.lookup(span) is affiliate_tag(span, tags)
    assert AffiliateTagIndex([]).lookup(WordSpan(start_word=0, end_word=1)) is None


def test_mean_std_matches_numpy() -> None:
    values = np.random.default_rng(0).normal(size=17)
    stats = mean_std(values.tolist())
    assert stats.mean == pytest.approx(values.mean())
    assert stats.std == pytest.approx(values.std(ddof=1))
    assert (mean_std([2.5]).std, mean_std([]).n) == (0.0, 0)


@pytest.mark.parametrize("alpha", [0.0, 0.1, 0.5, 3.0])
def test_smoothed_rows_are_distributions(alpha: float) -> None:
    rng = np.random.default_rng(int(alpha * 10))
    outcomes = ["a", "b", "c", "d"]
    counts = {x: {y: int(rng.integers(0, 4)) for y in outcomes} for x in outcomes}
    counts["a"] = {}
    table = conditional_table(counts, ["^", *outcomes], outcomes, Smoothing(alpha=alpha))
    for condition, row in table.items():
        assert math.fsum(row.values()) == pytest.approx(1.0), condition
        total = sum(counts.get(condition, {}).values())
        for y, p in row.items():
            c = counts.get(condition, {}).get(y, 0)
            assert p == pytest.approx((c + alpha) / (total + alpha * len(outcomes)))
    if alpha > 0:
        assert set(table) == {"^", *outcomes}  # unobserved conditions get uniform rows
    none = distribution({"a": 0, "b": 2}, outcomes, Smoothing(method="none", alpha=0))
    assert none == {"b": 1.0}
