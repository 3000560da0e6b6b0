"""Rest poses matched to the corpus's shares (`nova.planner.rest_poses`, beyond §5.2.4)."""

from __future__ import annotations

import itertools

import pytest

from gesture_schemas.enums import RestPose
from gesture_schemas.profile import RetractionSample
from nova.planner.rest_poses import POSE_ORDER, matched_rest_poses, pose_shares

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
