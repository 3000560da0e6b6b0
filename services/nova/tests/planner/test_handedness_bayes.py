"""Handedness combined as evidence (`combination="bayes"`, beyond §5.2.2): a speaker's habit of
keeping the same hand(s) survives, and a lexeme's own handedness still decides."""

from __future__ import annotations

import itertools

import numpy as np

from nova.planner.handedness import HANDS, assign_handedness, handedness_model

WEIGHTS = (0.5, 0.2, 0.3)


def _keeper(profile, keep: float):
    """A profile whose speaker keeps the previous gesture's hand(s) with probability `keep`
    and whose lexemes say nothing about the hand (uniform P̂(h|l))."""
    hands = [h.value for h in HANDS]
    other = (1.0 - keep) / 2
    return profile.model_copy(
        update={
            "handedness": dict.fromkeys(hands, 1 / 3),
            "handedness_bigram": {
                "^": dict.fromkeys(hands, 1 / 3),
                **{h: {g: keep if g == h else other for g in hands} for h in hands},
            },
            "handedness_given_lexeme": {"Cup": dict.fromkeys(hands, 1 / 3)},
        }
    )


def _kept_share(case, combination: str, rng: np.random.Generator) -> float:
    kept = total = 0
    for _ in range(200):
        drawn = assign_handedness(["Cup"] * 8, case, WEIGHTS, rng, combination)  # type: ignore[arg-type]
        hands = [c.handedness for c in drawn]
        kept += sum(a == b for a, b in itertools.pairwise(hands))
        total += len(hands) - 1
    return kept / total


def test_the_speakers_hand_keeping_survives_where_the_mixture_dilutes_it(profile) -> None:
    case = _keeper(profile, keep=0.9)
    rng = np.random.default_rng(0)
    # the paper's mixture: 0.5/3 + 0.2/3 + 0.3 * 0.9 = 0.503 of the factor mass stays
    assert abs(_kept_share(case, "paper", rng) - 0.503) < 0.04
    # as evidence, with uninformative lexemes, the bigram itself: 0.9
    assert abs(_kept_share(case, "bayes", rng) - 0.9) < 0.03


def test_a_lexeme_that_is_always_two_handed_stays_two_handed(profile) -> None:
    case = _keeper(profile, keep=0.9)
    tables = dict(case.handedness_given_lexeme)
    tables["HandClap"] = {"2H": 1.0}
    case = case.model_copy(update={"handedness_given_lexeme": tables})
    drawn = assign_handedness(["Cup", "Cup", "HandClap"], case, WEIGHTS, None, "bayes")
    assert drawn[-1].handedness.value == "2H"


def test_the_bayes_factors_are_conditional_distributions(profile) -> None:
    model = handedness_model(["Cup", "Cup"], _keeper(profile, 0.7), WEIGHTS, "bayes")
    first, rest = model.factors()
    assert np.isclose(first.sum(), 1.0)
    assert np.allclose(rest.sum(axis=2), 1.0)
