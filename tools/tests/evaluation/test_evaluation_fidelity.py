"""Total variation and the pooled fidelity figures."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from gesture_schemas.enums import RestPose
from gesture_schemas.profile import RetractionSample
from gesture_tools.evaluation.fidelity import (
    distribution,
    fidelity,
    profile_unit_sizes,
    total_variation,
)
from gesture_tools.evaluation.style_model import ScriptFeatures
from gesture_tools.synthetic.profile import synthetic_profile


def test_total_variation_is_half_the_l1_distance_and_a_metric() -> None:
    rng = np.random.default_rng(3)
    keys = list("abcdef")
    tables = []
    for _ in range(6):
        w = rng.random(len(keys)) * (rng.random(len(keys)) > 0.3) + 1e-9
        tables.append(dict(zip(keys, w / w.sum(), strict=True)))
    for p, q, r in itertools.permutations(tables, 3):
        assert total_variation(p, q) == pytest.approx(0.5 * sum(abs(p[k] - q[k]) for k in keys))
        assert total_variation(p, q) == pytest.approx(total_variation(q, p))
        assert total_variation(p, r) <= total_variation(p, q) + total_variation(q, r) + 1e-12
    assert total_variation({"a": 1.0}, {"b": 1.0}) == 1.0
    assert total_variation({"a": 2.0, "b": 2.0}, {"a": 0.5, "b": 0.5}) == 0.0


def test_total_variation_refuses_what_is_no_distribution() -> None:
    with pytest.raises(ValueError, match="negative"):
        total_variation({"a": -0.1, "b": 1.1}, {"a": 1.0})
    with pytest.raises(ValueError, match="empty"):
        total_variation({}, {"a": 1.0})


def test_scripts_matching_the_profile_exactly_have_zero_distance() -> None:
    profile = synthetic_profile()
    # Integer counts proportional to the profile's shares: 1000 gestures.
    lexemes = [lex for lex, p in profile.lexeme_frequency.items() for _ in range(round(p * 1000))]
    hands = [h for h, p in profile.handedness.items() for _ in range(round(p * 1000))]
    sizes = [int(s) for s, n in profile.unit_sizes.items() for _ in range(n)]
    features = ScriptFeatures(tuple(lexemes), tuple(hands[: len(lexemes)]), tuple(sizes))
    minutes = len(lexemes) / profile.gesture_rate_per_min
    result = fidelity([features], [minutes * 60.0], profile)
    assert result.lexeme_tv < 0.01 and result.handedness_tv < 0.01
    assert result.unit_size_tv == pytest.approx(0.0, abs=1e-12)
    assert result.gesture_rate_per_min == pytest.approx(profile.gesture_rate_per_min)
    assert result.unit_size_tv_table_i is None  # 'synthetic' is not in Table I


def test_fidelity_pools_scripts_and_compares_with_table_i_for_jl() -> None:
    profile = synthetic_profile().model_copy(update={"speaker": "jl"})
    a = ScriptFeatures(("Cup", "Cup"), ("RH", "RH"), (2,))
    b = ScriptFeatures(("Beat",), ("LH",), (1,))
    result = fidelity([a, b], [30.0, 30.0], profile)
    assert (result.gestures, result.units, result.scripts) == (3, 2, 2)
    assert result.gesture_rate_per_min == pytest.approx(3.0)
    assert result.lexeme_tv == pytest.approx(
        total_variation({"Cup": 2 / 3, "Beat": 1 / 3}, profile.lexeme_frequency)
    )
    assert result.unit_size_tv_table_i is not None
    assert result.lexeme_shares == pytest.approx({"Cup": 2 / 3, "Beat": 1 / 3})
    assert result.handedness_shares == pytest.approx({"RH": 2 / 3, "LH": 1 / 3})
    assert result.profile_handedness_shares == profile.handedness
    assert distribution(["1", "2"]) == {"1": 0.5, "2": 0.5}
    assert sum(profile_unit_sizes(profile).values()) == pytest.approx(1.0)


def test_gesture_space_and_rest_poses_are_compared_with_the_profile() -> None:
    retractions = tuple(
        RetractionSample(pose=pose, gap_to_next_unit=1.0)
        for pose in (RestPose.AT_SIDE, RestPose.AT_SIDE, RestPose.CLASPED, RestPose.IN_POCKETS)
    )
    profile = synthetic_profile().model_copy(update={"retractions": retractions})
    heights = tuple(g.start_position.height.value for g in profile.gesture_db)
    poses = tuple(r.pose.value for r in profile.retractions)
    same = ScriptFeatures(("Cup",), ("RH",), (1,), heights=heights, rest_poses=poses)
    result = fidelity([same], [60.0], profile)
    assert result.height_tv == pytest.approx(0.0, abs=1e-12)
    assert result.rest_pose_tv == pytest.approx(0.0, abs=1e-12)
    # every unit to the pockets, every gesture at head height: the distance is 1 minus the
    # profile's own share of that value
    planted = ScriptFeatures(("Cup",), ("RH",), (1,), heights=("head",), rest_poses=("in-pockets",))
    result = fidelity([planted], [60.0], profile)
    assert result.height_tv == pytest.approx(1.0 - distribution(heights).get("head", 0.0))
    assert result.rest_pose_tv == pytest.approx(1.0 - distribution(poses).get("in-pockets", 0.0))
    assert result.rest_pose_shares == {"in-pockets": 1.0}
    assert ScriptFeatures(("Cup",), ("RH",), (1,)).heights == ()
    assert fidelity([ScriptFeatures(("Cup",), ("RH",), (1,))], [60.0], profile).height_tv is None


def test_rest_time_weighs_each_unit_by_its_rest_and_the_corpus_by_its_gaps() -> None:
    # corpus: clasped after 1 s gaps, at-side after a 6 s gap: by units 2/3 clasped, by time
    # 1/4; the last unit has no gap and no weight
    retractions = (
        RetractionSample(pose=RestPose.CLASPED, gap_to_next_unit=1.0),
        RetractionSample(pose=RestPose.AT_SIDE, gap_to_next_unit=6.0),
        RetractionSample(pose=RestPose.CLASPED, gap_to_next_unit=1.0),
        RetractionSample(pose=RestPose.IN_POCKETS, gap_to_next_unit=None),
    )
    profile = synthetic_profile().model_copy(update={"retractions": retractions})
    script = ScriptFeatures(
        ("Cup", "Cup", "Cup"),
        ("RH",) * 3,
        (1, 1, 1),
        rest_poses=("clasped", "at-side", "clasped"),
        rest_times_s=(1.0, 6.0, 1.0),
    )
    result = fidelity([script], [60.0], profile)
    assert result.profile_rest_time_shares == pytest.approx(
        {"clasped": 0.25, "at-side": 0.75, "in-pockets": 0.0}
    )
    assert result.rest_time_shares == pytest.approx({"clasped": 0.25, "at-side": 0.75})
    assert result.rest_time_tv == pytest.approx(0.0, abs=1e-12)
    swapped = ScriptFeatures(
        ("Cup",) * 3,
        ("RH",) * 3,
        (1, 1, 1),
        rest_poses=("at-side", "clasped", "at-side"),
        rest_times_s=(1.0, 6.0, 1.0),
    )
    assert fidelity([swapped], [60.0], profile).rest_time_tv == pytest.approx(0.5)
