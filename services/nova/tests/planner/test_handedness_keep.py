"""Handedness with the speaker's hand keeping (`combination="keep"`, beyond §5.2.2): sampled
sequences keep the previous gesture's hand(s) as often as the profile's bigram says, while the
mix of hands stays the paper's mixture's and a lexeme's own handedness still decides."""

from __future__ import annotations

import itertools
from collections import Counter

import numpy as np

from nova.planner.handedness import HANDS, assign_handedness, handedness_model, keep_rate_of

WEIGHTS = (0.5, 0.2, 0.3)


def _keeper(profile, keep: float, prior: tuple[float, float, float] = (1 / 3, 1 / 3, 1 / 3)):
    """A profile whose speaker keeps the previous gesture's hand(s) with probability `keep`
    (switching in proportion to `prior`), whose hands have the mix `prior` (LH, RH, 2H) and
    whose one lexeme, Cup, says nothing about the hand (P̂(h|Cup) = P̂(h))."""
    hands = [h.value for h in HANDS]
    p = dict(zip(hands, prior, strict=True))

    def row(h: str) -> dict[str, float]:
        others = sum(p[g] for g in hands if g != h)
        return {g: keep if g == h else (1.0 - keep) * p[g] / others for g in hands}

    return profile.model_copy(
        update={
            "handedness": p,
            "handedness_bigram": {"^": p, **{h: row(h) for h in hands}},
            "handedness_given_lexeme": {"Cup": p},
            "lexeme_frequency": {"Cup": 1.0},
        }
    )


def _draws(case, combination: str, rng: np.random.Generator, lexemes: list[str]):
    return [
        [c.handedness for c in assign_handedness(lexemes, case, WEIGHTS, rng, combination)]  # type: ignore[arg-type]
        for _ in range(300)
    ]


def _kept_share(draws) -> float:
    kept = sum(a == b for hands in draws for a, b in itertools.pairwise(hands))
    return kept / sum(len(hands) - 1 for hands in draws)


def test_the_speakers_share_of_kept_hands_survives_where_the_mixture_dilutes_it(profile) -> None:
    case = _keeper(profile, keep=0.9)
    # the paper's mixture: 0.5/3 + 0.2/3 + 0.3 * 0.9 = 0.503 of the transitions keep the hand
    assert (
        abs(_kept_share(_draws(case, "paper", np.random.default_rng(0), ["Cup"] * 8)) - 0.503)
        < 0.04
    )
    # with keeping on top: the profile's own 0.9
    assert (
        abs(_kept_share(_draws(case, "keep", np.random.default_rng(0), ["Cup"] * 8)) - 0.9) < 0.03
    )


def test_keeping_leaves_the_mix_of_hands_as_the_mixture_has_it(profile) -> None:
    case = _keeper(profile, keep=0.8, prior=(0.15, 0.25, 0.6))
    mixes = []
    for combination in ("paper", "keep"):
        counts = Counter(
            h.value
            for hands in _draws(case, combination, np.random.default_rng(1), ["Cup"] * 8)
            for h in hands
        )
        mixes.append(np.array([counts[h.value] for h in HANDS]) / sum(counts.values()))
    assert np.abs(mixes[0] - np.array([0.15, 0.25, 0.6])).max() < 0.04
    assert np.abs(mixes[1] - mixes[0]).max() < 0.04


def test_a_lexeme_that_is_always_two_handed_is_not_kept_one_handed(profile) -> None:
    case = _keeper(profile, keep=0.95)
    case = case.model_copy(
        update={
            "handedness_given_lexeme": {
                **case.handedness_given_lexeme,
                "HandClap": {"LH": 0.0, "RH": 0.0, "2H": 1.0},
                "Wipe": {"LH": 1.0, "RH": 0.0, "2H": 0.0},
            }
        }
    )
    after_lh = {}
    for combination in ("paper", "keep"):
        drawn = _draws(case, combination, np.random.default_rng(2), ["Wipe", "HandClap"])
        seconds = [hands[1].value for hands in drawn if hands[0].value == "LH"]
        after_lh[combination] = seconds.count("2H") / len(seconds)
    # the mixture gives HandClap 2H with 0.5 + 0.2/3 + 0.3 * 0.025 = 0.57 of its mass after an LH;
    # keeping the LH regardless of the lexeme (ρ about 0.9) would leave it about 0.06
    assert abs(after_lh["paper"] - 0.574) < 0.08
    assert abs(after_lh["keep"] - after_lh["paper"]) < 0.08


def test_the_keep_rate_is_zero_when_the_mixture_keeps_enough_and_rows_are_distributions(
    profile,
) -> None:
    assert keep_rate_of(_keeper(profile, keep=1 / 3), WEIGHTS) == 0.0
    model = handedness_model(["Cup", "Cup"], _keeper(profile, 0.7), WEIGHTS, "keep")
    assert 0.0 < model.keep_rate <= 1.0
    _first, rest = model.factors()
    assert np.allclose(rest.sum(axis=2), 1.0)
