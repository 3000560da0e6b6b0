"""The study's observer and tests against cases whose answer is known (synthetic, fast).

Identical speakers cannot be told apart (exactly 0.5), a speaker against a shuffled copy of
itself is at chance, and a planted difference in any one feature the observer reads is found.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.recognizability import LabelledScript, recognizability
from gesture_tools.evaluation.script_observer import DISTANCES, HEIGHTS, ScriptObserver
from gesture_tools.evaluation.style_model import HANDS, ScriptFeatures

LEXEMES = ("Cup", "Beat", "Frame", "Wipe", "Calm", "PointingAbstract")


def _scripts(
    rng: np.random.Generator,
    count: int,
    *,
    lexeme_p: Sequence[float] = (1 / 6,) * 6,
    hand_p: Sequence[float] = (1 / 3,) * 3,
    unit_size_mean: float = 2.0,
    rate_per_s: float = 0.4,
    duration_s: float = 30.0,
    height_p: Sequence[float] = (0.0, 0.1, 0.2, 0.4, 0.2, 0.1, 0.0),
) -> list[ScriptFeatures]:
    """`count` random scripts: Poisson gesture count, i.i.d. lexemes/hands, units of ~mean."""
    out = []
    for _ in range(count):
        n = int(rng.poisson(rate_per_s * duration_s))
        sizes: list[int] = []
        while sum(sizes) < n:
            sizes.append(min(n - sum(sizes), 1 + int(rng.poisson(unit_size_mean - 1))))
        out.append(
            ScriptFeatures(
                lexemes=tuple(str(x) for x in rng.choice(LEXEMES, size=n, p=lexeme_p)),
                hands=tuple(str(x) for x in rng.choice(HANDS, size=n, p=hand_p)),
                unit_sizes=tuple(sizes),
                duration_s=duration_s,
                heights=tuple(str(x) for x in rng.choice(HEIGHTS, size=n, p=height_p)),
                distances=tuple(str(x) for x in rng.choice(DISTANCES, size=n)),
            )
        )
    return out


def _paired(a: Sequence[ScriptFeatures], b: Sequence[ScriptFeatures]) -> list[LabelledScript]:
    return [
        LabelledScript(speaker, f"trial{k}", f)
        for k, (fa, fb) in enumerate(zip(a, b, strict=True))
        for speaker, f in (("a", fa), ("b", fb))
    ]


def test_identical_speakers_give_exactly_one_half() -> None:
    rng = np.random.default_rng(1)
    training = _scripts(rng, 20)
    observers = {"a": ScriptObserver.learn(training), "b": ScriptObserver.learn(training)}
    result = recognizability(_paired(_scripts(rng, 30), _scripts(rng, 30)), observers)
    assert result.single_accuracy == 0.5
    assert result.pair_accuracy == 0.5


def test_a_speaker_against_a_shuffled_copy_of_itself_is_at_chance() -> None:
    rng = np.random.default_rng(2)
    pool = _scripts(rng, 200)
    order = rng.permutation(len(pool))
    observers = {
        "a": ScriptObserver.learn([pool[k] for k in order[:100]]),
        "b": ScriptObserver.learn([pool[k] for k in order[100:]]),
    }
    result = recognizability(_paired(_scripts(rng, 150), _scripts(rng, 150)), observers)
    low, high = bootstrap_interval(result.single_scores)
    assert low <= 0.5 <= high
    assert abs(result.single_accuracy - 0.5) < 0.1
    assert abs(result.pair_accuracy - 0.5) < 0.15


def _planted(**difference: object) -> tuple[float, float]:
    rng = np.random.default_rng(3)
    observers = {
        "a": ScriptObserver.learn(_scripts(rng, 40)),
        "b": ScriptObserver.learn(_scripts(rng, 40, **difference)),  # type: ignore[arg-type]
    }
    tested = _paired(_scripts(rng, 40), _scripts(rng, 40, **difference))  # type: ignore[arg-type]
    result = recognizability(tested, observers)
    return result.single_accuracy, result.pair_accuracy


def test_a_planted_lexeme_difference_is_found() -> None:
    single, pair = _planted(lexeme_p=(0.5, 0.3, 0.05, 0.05, 0.05, 0.05))
    assert single > 0.9 and pair > 0.95


def test_a_planted_handedness_difference_is_found() -> None:
    single, pair = _planted(hand_p=(0.05, 0.15, 0.8))
    assert single > 0.9 and pair > 0.95


def test_a_planted_unit_size_difference_is_found() -> None:
    single, pair = _planted(unit_size_mean=5.0)
    assert single > 0.75 and pair > 0.85


def test_a_planted_rate_difference_is_found() -> None:
    single, pair = _planted(rate_per_s=1.0)
    assert single > 0.9 and pair > 0.95


def test_a_planted_gesture_space_difference_is_found() -> None:
    # higher gestures: shoulder and chest instead of chest and abdomen
    single, pair = _planted(height_p=(0.0, 0.1, 0.4, 0.4, 0.1, 0.0, 0.0))
    assert single > 0.8 and pair > 0.9


def test_bootstrap_interval_brackets_the_mean_and_repeats() -> None:
    scores = [1.0] * 30 + [0.0] * 10
    low, high = bootstrap_interval(scores)
    assert low < 0.75 < high
    assert (low, high) == bootstrap_interval(scores)
    assert bootstrap_interval([1.0] * 5) == (1.0, 1.0)
    assert all(math.isnan(x) for x in bootstrap_interval([]))


def test_the_factor_split_finds_the_planted_factor_and_sums_to_the_likelihood() -> None:
    from gesture_tools.evaluation.observer_terms import term_signals
    from gesture_tools.evaluation.script_observer import TERMS

    rng = np.random.default_rng(11)
    skew = (0.5, 0.1, 0.1, 0.1, 0.1, 0.1)
    observers = {
        "a": ScriptObserver.learn(_scripts(rng, 60, lexeme_p=skew)),
        "b": ScriptObserver.learn(_scripts(rng, 60)),
    }
    tested = _paired(_scripts(rng, 40, lexeme_p=skew), _scripts(rng, 40))
    signals = {t.speaker: t for t in term_signals(observers, tested)}
    lexemes = TERMS.index("lexemes")
    for speaker in ("a", "b"):
        ratio = signals[speaker].mean_log_ratio
        assert ratio[lexemes] > 1.0
        assert max(abs(r) for k, r in enumerate(ratio) if k != lexemes) < ratio[lexemes] / 3
        assert signals[speaker].alone_correct[lexemes] > 0.75
    one = tested[0].features
    terms = observers["a"].log_likelihood_terms(one)
    assert set(terms) == set(TERMS)
    assert math.isclose(observers["a"].log_likelihood(one), sum(terms.values()))
