"""Pooled P(l|s) (`tag_lexemes: "pooled"`): the estimate, its fit, and the lexeme mix it keeps."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from gesture_schemas.profile import GestureProfile
from nova.planner.generate import plan
from nova.planner.options import GenerationOptions
from nova.planner.tag_lexemes import fit_prior_strength, pooled_tag_lexemes

from .conftest import make_speech


def _with_tags(profile: GestureProfile, occurrences, rows) -> GestureProfile:
    return profile.model_copy(update={"tag_occurrences": occurrences, "lexeme_given_tag": rows})


def test_a_tag_seen_once_is_not_certain_and_an_unseen_tag_gets_the_speaker_mix(profile) -> None:
    case = _with_tags(
        profile,
        {"CONJ_SEQ": 40, "TIME_POINT": 1},
        {"CONJ_SEQ": {"Beat": 0.25, "Cup": 0.075}, "TIME_POINT": {"Fist": 1.0}},
    )
    pooled = pooled_tag_lexemes(case, prior_strength=2.0)
    # counts behind the rows: 10 Beat + 3 Cup on 40 "and", 1 Fist on 1 TIME_POINT
    assert pooled.rate == pytest.approx(14 / 41)
    assert pooled.mix["Beat"] == pytest.approx(10 / 14)
    assert pooled.row("TIME_POINT")["Fist"] == pytest.approx((1 + 2 * (14 / 41) / 14) / 3)
    assert pooled.row("TIME_POINT")["Fist"] < 0.5 < 1.0
    unseen = pooled.row("GREETING")
    assert unseen == pytest.approx({k: pooled.rate * v for k, v in pooled.mix.items()})
    for tag in ("CONJ_SEQ", "TIME_POINT", "GREETING"):
        assert 0.0 < pooled.gesture_probability(tag) < 1.0
    # a frequent tag keeps (almost) its own estimate
    assert pooled.row("CONJ_SEQ")["Beat"] == pytest.approx(0.25, abs=0.01)


def test_the_prior_strength_fit_recovers_a_planted_pooling(profile) -> None:
    """Tags whose outcome probabilities are Dirichlet(κ·q) draws around one speaker mix q:
    the leave-one-out fit finds κ within a factor of two."""
    rng = np.random.default_rng(3)
    lexemes = ["Cup", "Beat", "Wipe", "Fist"]
    q = np.array([0.2, 0.1, 0.06, 0.04, 0.6])  # four lexemes, then 'no gesture'
    for kappa in (2.0, 8.0, 32.0):
        occurrences, rows = {}, {}
        for k in range(300):
            p = rng.dirichlet(kappa * q)
            n = int(rng.integers(5, 40))
            counts = rng.multinomial(n, p)
            tag = f"T{k}"
            occurrences[tag] = n
            rows[tag] = {lexemes[j]: counts[j] / n for j in range(4) if counts[j] > 0}
        fitted = fit_prior_strength(_with_tags(profile, occurrences, rows))
        assert kappa / 2 <= fitted <= kappa * 2, (kappa, fitted)


def test_pooled_generation_keeps_each_tags_probability_of_a_gesture(profile) -> None:
    """The cause of the lexeme-mix drift: §5.2.1's gate drops Cup (P̂ = 0.075 on every "and")
    and exactly-N selection ignores how likely a tag is to carry a gesture. Pooled, the share of
    each lexeme among the gestures follows what the pooled tag model asks for on the text."""
    case = _with_tags(
        profile,
        {"CONJ_SEQ": 40, "ADDRESSEE": 20},
        {"CONJ_SEQ": {"Beat": 0.25, "Cup": 0.075}, "ADDRESSEE": {"PointingPerson": 0.9}},
    )
    analyzer_words = ["and we and they saw you"] * 12
    speech = make_speech(analyzer_words, word_s=0.3, gap_s=0.05, pause_s=0.6)
    pooled = pooled_tag_lexemes(case)
    expected = Counter[str]()
    for _ in range(12):
        for tag, n in (("CONJ_SEQ", 2), ("ADDRESSEE", 1)):
            for lexeme, p in pooled.row(tag).items():
                expected[lexeme] += n * p
    total = sum(expected.values())
    rate = total / speech.duration * 60.0  # as many gestures as the tag model expects

    from gesture_tools.synthetic.lookup_analyzer import LookupAnalyzer

    analyzer = LookupAnalyzer({"and": "CONJ_SEQ", "you": "ADDRESSEE"})

    def shares(mode: str) -> dict[str, float]:
        got = Counter[str]()
        for seed in range(20):
            options = GenerationOptions(
                selection="sample", tag_lexemes=mode, focus_copies=False, gesture_rate_per_min=rate
            )
            trace = plan(speech, case, analyzer, seed=seed, options=options)
            got.update(f.lexeme for f in trace.selected)
        n = sum(got.values())
        return {k: v / n for k, v in got.items()}

    pooled_shares = shares("pooled")
    for lexeme in ("Beat", "Cup", "PointingPerson"):
        assert pooled_shares.get(lexeme, 0.0) == pytest.approx(
            expected[lexeme] / total, abs=0.05
        ), (lexeme, pooled_shares, {k: v / total for k, v in expected.items()})
    paper_shares = shares("paper")
    assert "Cup" not in paper_shares  # the gate: 0.075 < 0.1 on every "and"


def test_a_focus_copy_shares_its_tags_chance_of_a_gesture(profile) -> None:
    """§5.2.1 copies each frame onto the nearest focus; the copy is another place for the same
    tag's gesture, not a second chance. Counted whole for both, the candidates' gesture
    probabilities summed to about twice N and the exact-N selection became a contest won by
    the tags of highest w̃ (PointingPerson here). Shared, the mix follows the tag model."""
    from gesture_tools.synthetic.lookup_analyzer import LookupAnalyzer

    case = _with_tags(
        profile,
        {"CONJ_SEQ": 40, "ADDRESSEE": 20},
        {"CONJ_SEQ": {"Beat": 0.25, "Cup": 0.075}, "ADDRESSEE": {"PointingPerson": 0.9}},
    )
    utterances = ["and we and they saw you today"] * 12
    # each utterance one rheme, its focus on "today" (nearest focus of every tag, no overlap)
    information = [
        span
        for k in range(12)
        for span in (("rheme", 7 * k, 7 * k + 7), ("focus", 7 * k + 6, 7 * k + 7))
    ]
    speech = make_speech(utterances, word_s=0.3, gap_s=0.05, pause_s=0.6, information=information)
    pooled = pooled_tag_lexemes(case)
    expected = Counter[str]()
    for tag, n in (("CONJ_SEQ", 2), ("ADDRESSEE", 1)):
        for lexeme, p in pooled.row(tag).items():
            expected[lexeme] += 12 * n * p
    total = sum(expected.values())
    rate = total / speech.duration * 60.0
    analyzer = LookupAnalyzer({"and": "CONJ_SEQ", "you": "ADDRESSEE"})
    got = Counter[str]()
    copies = 0
    for seed in range(20):
        options = GenerationOptions(
            selection="sample", tag_lexemes="pooled", focus_copies=True, gesture_rate_per_min=rate
        )
        trace = plan(speech, case, analyzer, seed=seed, options=options)
        copies += sum(1 for c in trace.candidates if c.sync == "focus")
        got.update(f.lexeme for f in trace.selected)
    assert copies > 0
    n = sum(got.values())
    for lexeme in ("Beat", "PointingPerson"):
        assert got[lexeme] / n == pytest.approx(expected[lexeme] / total, abs=0.05), (
            lexeme,
            {k: v / n for k, v in got.items()},
            {k: v / total for k, v in expected.items()},
        )
