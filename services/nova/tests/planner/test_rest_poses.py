"""Rest poses matched to the corpus's shares (`nova.planner.rest_poses`, beyond §5.2.4)."""

from __future__ import annotations

import itertools

import pytest

from gesture_schemas.enums import RestPose
from gesture_schemas.profile import RetractionSample
from nova.planner.rest_poses import (
    POSE_ORDER,
    matched_rest_poses,
    pose_shares,
    rest_time_shares,
    time_matched_rest_poses,
)

SHARES = {RestPose.CLASPED: 0.2, RestPose.AT_SIDE: 0.5, RestPose.IN_POCKETS: 0.3}


def test_shares_count_every_retraction_the_last_unit_too() -> None:
    samples = [
        RetractionSample(pose=RestPose.CLASPED, gap_to_next_unit=0.5),
        RetractionSample(pose=RestPose.CLASPED, gap_to_next_unit=0.7),
        RetractionSample(pose=RestPose.AT_SIDE, gap_to_next_unit=3.0),
        RetractionSample(pose=RestPose.IN_POCKETS, gap_to_next_unit=None),
    ]
    assert pose_shares(samples) == {
        RestPose.CLASPED: 0.5,
        RestPose.AT_SIDE: 0.25,
        RestPose.IN_POCKETS: 0.25,
    }
    assert pose_shares([]) == dict.fromkeys(POSE_ORDER, pytest.approx(1 / 3))


@pytest.mark.parametrize("offset", [0.0, 0.3, 0.999])
def test_a_shorter_gap_never_gets_a_farther_pose_and_the_last_unit_is_the_farthest(
    offset: float,
) -> None:
    gaps: list[float | None] = [4.0, 1.0, 9.0, 2.5, 6.0, 3.0, None]
    poses = matched_rest_poses(gaps, SHARES, offset)
    order = {pose: k for k, pose in enumerate(POSE_ORDER)}
    for (g1, p1), (g2, p2) in itertools.combinations(zip(gaps, poses, strict=True), 2):
        k1, k2 = (float("inf") if g is None else g for g in (g1, g2))
        if k1 < k2:
            assert order[p1] <= order[p2]
        if k2 < k1:
            assert order[p2] <= order[p1]
    assert order[poses[-1]] == max(order[p] for p in poses)


@pytest.mark.parametrize("units", [1, 2, 3, 7])
def test_over_offsets_each_pose_takes_its_share_whatever_the_number_of_units(units: int) -> None:
    # u uniform on [0, 1): a fine grid of offsets stands for the seeds' draws
    grid = [(k + 0.5) / 1000 for k in range(1000)]
    gaps = [float(k) for k in range(units)]
    counts = dict.fromkeys(POSE_ORDER, 0)
    for u in grid:
        for pose in matched_rest_poses(gaps, SHARES, u):
            counts[pose] += 1
    for pose in POSE_ORDER:
        assert counts[pose] / (len(grid) * units) == pytest.approx(SHARES[pose], abs=2e-3)


def test_an_offset_outside_the_unit_interval_is_refused() -> None:
    with pytest.raises(ValueError, match=r"\[0, 1\)"):
        matched_rest_poses([1.0], SHARES, 1.0)


# Gaps as generated scripts have them: a few long ones among short ones (s).
SPREAD_GAPS = [0.4, 6.0, 0.8, 1.2, 9.5, 0.6, 2.0, 1.0, 14.0]
GRID = [(k + 0.5) / 1000 for k in range(1000)]
"""u uniform on [0, 1): a fine grid of offsets stands for the seeds' draws."""


def _time_shares(rule: object, gaps: list[float]) -> dict[RestPose, float]:
    time = dict.fromkeys(POSE_ORDER, 0.0)
    for u in GRID:
        poses = (
            time_matched_rest_poses(gaps, SHARES, u)
            if rule == "time"
            else matched_rest_poses(list(gaps), SHARES, u)
        )
        for pose, gap in zip(poses, gaps, strict=True):
            time[pose] += gap
    total = sum(time.values())
    return {pose: t / total for pose, t in time.items()}


def test_time_shares_weigh_each_retraction_by_its_gap_and_skip_the_last_unit() -> None:
    samples = [
        RetractionSample(pose=RestPose.CLASPED, gap_to_next_unit=0.5),
        RetractionSample(pose=RestPose.CLASPED, gap_to_next_unit=0.5),
        RetractionSample(pose=RestPose.AT_SIDE, gap_to_next_unit=3.0),
        RetractionSample(pose=RestPose.IN_POCKETS, gap_to_next_unit=None),
    ]
    assert rest_time_shares(samples) == {
        RestPose.CLASPED: 0.25,
        RestPose.AT_SIDE: 0.75,
        RestPose.IN_POCKETS: 0.0,
    }
    # no rest time at all: the unit shares
    only_last = [RetractionSample(pose=RestPose.AT_SIDE, gap_to_next_unit=None)]
    assert rest_time_shares(only_last) == pose_shares(only_last)


@pytest.mark.parametrize(
    "gaps", [SPREAD_GAPS, [1.0] * 5, [0.0, 3.0, 0.0, 0.5], [7.0], [2.0, 0.1, 30.0]]
)
def test_over_offsets_each_pose_takes_its_share_of_the_rest_time(gaps: list[float]) -> None:
    shares = _time_shares("time", gaps)
    for pose in POSE_ORDER:
        assert shares[pose] == pytest.approx(SHARES[pose], abs=3e-3)


def test_unit_shares_do_not_give_the_time_shares_when_gaps_spread() -> None:
    # The cause the time rule fixes: with unit shares the long gaps, ranked last, all go to
    # the pockets, and the pockets take far more than their 30 % of the time.
    shares = _time_shares("units", SPREAD_GAPS)
    assert shares[RestPose.IN_POCKETS] > 0.5
    assert shares[RestPose.CLASPED] < 0.1


@pytest.mark.parametrize("offset", [0.0, 0.5, 0.999])
def test_time_matching_keeps_the_rules_order(offset: float) -> None:
    poses = time_matched_rest_poses(SPREAD_GAPS, SHARES, offset)
    order = {pose: k for k, pose in enumerate(POSE_ORDER)}
    for (g1, p1), (g2, p2) in itertools.combinations(zip(SPREAD_GAPS, poses, strict=True), 2):
        if g1 < g2:
            assert order[p1] <= order[p2]
        if g2 < g1:
            assert order[p2] <= order[p1]


def test_time_matching_refuses_a_negative_gap_and_a_bad_offset() -> None:
    with pytest.raises(ValueError, match=">= 0"):
        time_matched_rest_poses([1.0, -0.5], SHARES, 0.2)
    with pytest.raises(ValueError, match=r"\[0, 1\)"):
        time_matched_rest_poses([1.0], SHARES, 1.0)
