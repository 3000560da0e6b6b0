"""A request without options plans with the paper's numbers (§5.2), written here as printed."""

from __future__ import annotations

from nova.planner.options import DEFAULT_OPTIONS, GenerationOptions


def test_the_defaults_are_the_numbers_of_section_5_2() -> None:
    options = GenerationOptions()
    assert options == DEFAULT_OPTIONS
    assert options.creation_threshold == 0.1  # §5.2.1: P̂(l|s) > 0.1 creates a gesture
    # §5.2.2: the selection maximizes Π (0.6 P̂(g_i|s) + 0.4 P̂(g_i|g_i-1))
    assert (options.tag_weight, options.bigram_weight) == (0.6, 0.4)
    hand_weights = (
        options.handedness_lexeme_weight,
        options.handedness_prior_weight,
        options.handedness_bigram_weight,
    )
    assert hand_weights == (0.5, 0.2, 0.3)  # §5.2.2: 0.5 P̂(h|g) + 0.2 P̂(h) + 0.3 P̂(h_i|h_i-1)
    assert options.selection == "map"  # the most likely sequences, as the paper chooses them
    # θ_unit and the gesture rate come from the profile unless a request overrides them
    assert options.theta_unit_s is None and options.gesture_rate_per_min is None


def test_rest_poses_follow_the_papers_gap_rule_by_default() -> None:
    assert GenerationOptions().rest_poses == "paper"  # §5.2.4's thresholds on the gap
