"""The likelihood classifier: proper distributions, hand-computed values, the two tests of §7.1."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from gesture_schemas.profile import GestureProfile
from gesture_tools.evaluation.paper_results import (
    UNIT_SIZE_BUCKETS,
    paper_results,
    unit_size_bucket,
)
from gesture_tools.evaluation.recognizability import LabelledScript, pair_score, recognizability
from gesture_tools.evaluation.style_model import (
    HANDS,
    InterpolatedBigram,
    ScriptFeatures,
    StyleModel,
)
from gesture_tools.synthetic.profile import synthetic_profile


@pytest.fixture(scope="module")
def profile() -> GestureProfile:
    return synthetic_profile(seed=1)


@pytest.fixture(scope="module")
def other() -> GestureProfile:
    return synthetic_profile(seed=2).model_copy(update={"speaker": "other"})


def test_each_conditional_is_a_distribution_over_its_support(profile: GestureProfile) -> None:
    model = StyleModel.of(profile)
    for table in (model.lexemes, model.hands):
        for previous in ("^", *table.support[:5], "never-seen"):
            total = sum(table.probability(x, previous) for x in table.support)
            assert total == pytest.approx(1.0, abs=1e-12)
            assert min(table.probability(x, previous) for x in table.support) > 0
    assert sum(model.unit_size_probability.values()) == pytest.approx(1.0)


def test_sequences_of_length_two_sum_to_one() -> None:
    """Σ over all (x1, x2) of exp(log L) is 1: the score is a log probability."""
    table = InterpolatedBigram.of(
        HANDS, {"LH": 0.2, "RH": 0.5, "2H": 0.3}, {"^": {"RH": 1.0}, "RH": {"RH": 0.8, "LH": 0.2}}
    )
    total = sum(math.exp(table.log_likelihood(pair)) for pair in itertools.product(HANDS, repeat=2))
    assert total == pytest.approx(1.0, abs=1e-12)


def test_a_probability_by_hand() -> None:
    table = InterpolatedBigram.of(
        HANDS, {"LH": 0.2, "RH": 0.5, "2H": 0.3}, {"RH": {"RH": 0.8, "LH": 0.2}}
    )
    # the interpolation weights (ours): bigram 0.7, unigram 0.25, uniform over 3 hands 0.05
    expected = 0.7 * 0.8 + 0.25 * 0.5 + 0.05 / 3
    assert table.probability("RH", "RH") == pytest.approx(expected)
    # No row for '^': the bigram weight is dropped and the others renormalized.
    unseen = (0.25 * 0.3 + 0.05 / 3) / (0.25 + 0.05)
    assert table.probability("2H", "^") == pytest.approx(unseen)


def test_the_log_likelihood_adds_the_three_factors(profile: GestureProfile) -> None:
    model = StyleModel.of(profile)
    features = ScriptFeatures(lexemes=("Cup", "Beat", "Cup"), hands=("RH", "RH", "2H"),
                              unit_sizes=(2, 1))  # fmt: skip
    sizes = math.log(model.unit_size_probability["2"]) + math.log(model.unit_size_probability["1"])
    assert model.log_likelihood(features) == pytest.approx(
        model.lexemes.log_likelihood(features.lexemes)
        + model.hands.log_likelihood(features.hands)
        + sizes
    )
    assert model.lexemes.log_likelihood(features.lexemes) == pytest.approx(
        math.log(model.lexemes.probability("Cup", "^"))
        + math.log(model.lexemes.probability("Beat", "Cup"))
        + math.log(model.lexemes.probability("Cup", "Beat"))
    )


def _sample(profile: GestureProfile, rng: np.random.Generator, n: int) -> ScriptFeatures:
    """A script drawn from the profile's own bigram tables (what a faithful generator does)."""
    model = StyleModel.of(profile)

    def draw(table: InterpolatedBigram) -> tuple[str, ...]:
        out, previous = [], "^"
        for _ in range(n):
            p = np.array([table.probability(x, previous) for x in table.support])
            previous = table.support[int(rng.choice(len(p), p=p / p.sum()))]
            out.append(previous)
        return tuple(out)

    buckets = list(UNIT_SIZE_BUCKETS)
    p = np.array([model.unit_size_probability[b] for b in buckets])
    sizes = [int(rng.choice(6, p=p[:6] / p[:6].sum())) + 1 for _ in range(3)]
    return ScriptFeatures(draw(model.lexemes), draw(model.hands), tuple(sizes))


def test_scripts_drawn_from_a_profile_are_recognized(
    profile: GestureProfile, other: GestureProfile
) -> None:
    rng = np.random.default_rng(5)
    models = {p.speaker: StyleModel.of(p) for p in (profile, other)}
    scripts = [
        LabelledScript(p.speaker, f"trial{k}", _sample(p, rng, 12))
        for k in range(30)
        for p in (profile, other)
    ]
    result = recognizability(scripts, models)
    assert result.single_count == 60 and result.pair_count == 30
    assert result.single_accuracy > 0.8 and result.pair_accuracy > 0.9
    # Swapping the labels turns right answers into wrong ones.
    swapped = [
        LabelledScript("other" if s.speaker == profile.speaker else profile.speaker, s.trial,
                       s.features)
        for s in scripts
    ]  # fmt: skip
    flipped = recognizability(swapped, models)
    assert flipped.single_accuracy == pytest.approx(1 - result.single_accuracy)
    assert flipped.pair_accuracy == pytest.approx(1 - result.pair_accuracy)


def test_the_pair_goes_the_way_of_the_higher_joint_likelihood(
    profile: GestureProfile, other: GestureProfile
) -> None:
    rng = np.random.default_rng(9)
    models = {p.speaker: StyleModel.of(p) for p in (profile, other)}
    for _ in range(20):
        a = LabelledScript(profile.speaker, "t", _sample(profile, rng, 4))
        b = LabelledScript(other.speaker, "t", _sample(other, rng, 4))
        ll = {(s.speaker, m): models[m].log_likelihood(s.features) for s in (a, b) for m in models}
        right = ll[(a.speaker, a.speaker)] + ll[(b.speaker, b.speaker)]
        wrong = ll[(a.speaker, b.speaker)] + ll[(b.speaker, a.speaker)]
        assert pair_score(a, b, models) == (0.5 if right == wrong else float(right > wrong))


def test_empty_scripts_are_guesses(profile: GestureProfile, other: GestureProfile) -> None:
    models = {p.speaker: StyleModel.of(p) for p in (profile, other)}
    empty = ScriptFeatures((), (), ())
    result = recognizability(
        [LabelledScript(profile.speaker, "t", empty), LabelledScript(other.speaker, "t", empty)],
        models,
    )
    assert result.single_accuracy == 0.5 and result.pair_accuracy == 0.5
    assert result.empty_scripts == 2


def test_table_i_rows_are_shares_and_buckets_cover_every_size() -> None:
    results = paper_results()
    table_i_percent = {  # Table I: g-units of 1, 2, ..., 6 and more than 6 gestures
        "jl": (35.7, 15.7, 17.1, 5.7, 11.4, 5.7, 8.6),
        "mr": (33.3, 16.7, 11.1, 14.8, 9.3, 3.7, 11.1),
    }
    assert results.unit_size_shares.keys() == table_i_percent.keys()
    for speaker, percent in table_i_percent.items():
        row = results.unit_size_shares[speaker]
        assert tuple(row) == ("1", "2", "3", "4", "5", "6", ">6")
        assert sum(row.values()) == pytest.approx(1.0)
        assert tuple(row.values()) == pytest.approx(np.array(percent) / sum(percent))
    assert [unit_size_bucket(n) for n in (1, 6, 7, 40)] == ["1", "6", ">6", ">6"]
    with pytest.raises(ValueError, match="at least one gesture"):
        unit_size_bucket(0)
    assert (results.single_recognition, results.side_by_side_recognition) == (0.69, 0.88)
