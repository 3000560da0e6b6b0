"""The face planner's batched steps give what their one-at-a-time definitions give, bit for bit.

Blink proposals draw their gamma intervals in batches and sum them with numpy; phrase
boundaries come from the graph's span arrays; eyebrow times are rounded in one pass. Each is
checked here against the plain Python definition (one draw per proposal, one word pair at a
time, Python's `round` per value) on many draws, so that the script's bytes cannot drift.
"""

from __future__ import annotations

import numpy as np
import pytest

from gesture_schemas.speech import Word
from nova.face import face_rules
from nova.face.blinks import _proposals_s, phrase_boundaries_s, span_phrase_boundaries_s
from nova.face.candidates import RaiseCandidate
from nova.face.eyebrows import plan_raises


def _proposals_one_by_one(
    rng: np.random.Generator, mean_s: float, shape: float, scale_s: float, duration_s: float
) -> list[float]:
    """The renewal process as first written: one uniform, then one gamma per proposal."""
    found = []
    proposal_s = float(rng.uniform(0.0, mean_s))
    while proposal_s < duration_s:
        found.append(proposal_s)
        proposal_s += float(rng.gamma(shape, scale_s))
    return found


@pytest.mark.parametrize("rate_per_min", [3.0, 26.0, 120.0])
@pytest.mark.parametrize("duration_s", [0.4, 7.0, 58.0, 600.0])
def test_batched_blink_proposals_are_the_one_draw_per_proposal_ones(
    rate_per_min: float, duration_s: float
) -> None:
    mean_s = 60.0 / rate_per_min
    shape = face_rules().blinks.interval_shape
    for seed in range(40):
        want = _proposals_one_by_one(
            np.random.default_rng(seed), mean_s, shape, mean_s / shape, duration_s
        )
        got = _proposals_s(np.random.default_rng(seed), mean_s, shape, mean_s / shape, duration_s)
        assert got == want  # floats compared exactly


def _words(rng: np.random.Generator, n: int) -> list[Word]:
    gaps_s = rng.choice([0.0, 0.05, 0.15, 0.15000000000000002, 0.6], size=n)
    lengths_s = rng.uniform(0.05, 0.7, size=n)
    words, t = [], 0.0
    for gap_s, length_s in zip(gaps_s.tolist(), lengths_s.tolist(), strict=True):
        start = round(t + gap_s, 3)
        end = round(start + length_s, 3)
        words.append(Word(text="w", start=start, end=end))
        t = end
    return words


def test_phrase_boundaries_from_span_arrays_are_those_from_the_words() -> None:
    rng = np.random.default_rng(7)
    min_pause_s = face_rules().blinks.phrase_boundary_min_pause_s
    for n in (1, 2, 5, 150):
        words = _words(rng, n)
        starts = np.array([w.start for w in words])
        ends = np.array([w.end for w in words])
        assert span_phrase_boundaries_s(starts, ends, min_pause_s) == list(
            phrase_boundaries_s(words, min_pause_s)
        )


def test_eyebrow_times_are_pythons_rounding_of_the_rule() -> None:
    # The rule per raise (module docstring of nova.face.eyebrows), rounded by Python's round.
    rules = face_rules().eyebrows
    style = face_rules().neutral_style.model_copy(update={"eyebrow_raise_probability": 1.0})
    rng = np.random.default_rng(3)
    starts = np.cumsum(rng.uniform(0.9, 3.0, size=300))
    candidates = [
        RaiseCandidate(i, 1, float(s), float(s) + float(d))
        for i, (s, d) in enumerate(zip(starts, rng.uniform(0.03, 0.3, size=300), strict=True))
    ]
    raises = plan_raises(candidates, style, rules, duration_s=float(starts[-1]), rng=rng)
    assert len(raises) > 250
    by_word = {c.word_index: c for c in candidates}
    for raise_ in raises:
        c = by_word[raise_.word_index]
        apex = c.vowel_start_s + rules.apex_in_vowel * (c.vowel_end_s - c.vowel_start_s)
        start = max(0.0, apex - rules.rise_s)
        release = apex + rules.hold_s
        want = (
            round(start, 6),
            round(apex, 6),
            round(release, 6),
            round(release + rules.decay_s, 6),
        )
        assert (raise_.start, raise_.apex, raise_.release, raise_.end) == want
        assert raise_.amplitude == round(raise_.amplitude, 4)
