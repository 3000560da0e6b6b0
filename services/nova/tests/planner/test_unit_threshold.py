"""Per-speaker θ_unit (beyond §5.2.3): the fit recovers a planted θ; the option picks it."""

from __future__ import annotations

import itertools
from collections import Counter

import pytest

from gesture_schemas.speech import TaggedSpeech, Utterance, Word
from nova.planner.generate import plan, theta_unit_s
from nova.planner.options import GenerationOptions
from nova.planner.unit_threshold import (
    bucket_shares,
    fit_theta_unit,
    replanned_unit_sizes,
    with_fitted_theta,
)
from nova.planner.units import segment_units, unit_gap_s

SENTENCES = ("you go and attack all", "not here you destroy", "and all you go now")
PAUSES_S = (0.4, 1.1, 2.6, 0.8, 3.6, 1.9, 0.6, 4.4, 1.4, 2.2, 3.1, 0.5)
"""Gaps after each utterance: varied, so that every θ of the grid merges a different set."""


def varied_speech(repeats: int = 3) -> TaggedSpeech:
    words: list[Word] = []
    utterances: list[Utterance] = []
    t = 0.3
    k = 0
    for _ in range(repeats):
        for sentence in SENTENCES * 4:
            first = len(words)
            for text in sentence.split():
                words.append(Word(text=text, start=t, end=t + 0.3))
                t += 0.35
            utterances.append(Utterance(start_word=first, end_word=len(words)))
            t += PAUSES_S[k % len(PAUSES_S)]
            k += 1
    return TaggedSpeech(language="en", words=tuple(words), utterances=tuple(utterances))


@pytest.mark.parametrize("planted_s", [0.5, 2.0, 3.5])
def test_the_fit_recovers_a_planted_theta(profile, analyzer, planted_s: float) -> None:
    """A 'corpus' whose unit sizes were made with θ* (the paper's argmax planning, so the only
    unknown is θ): the fit reproduces them exactly, with a θ that merges the same gaps as θ*
    (every θ between two neighbouring gap lengths gives the same units), and the paper's 1.5 s
    does not unless θ* merges the same gaps as 1.5 s."""
    options = GenerationOptions(selection="map", rotations=False, face="none")
    speech = varied_speech()
    planted = plan(
        speech,
        profile,
        analyzer,
        seed=0,
        options=options.model_copy(update={"theta_unit_s": planted_s}),
    )
    truth = Counter(len(u.gestures) for u in planted.units)
    grid = tuple(0.25 * k for k in range(0, 21))
    fit = fit_theta_unit([speech], profile, analyzer, truth, options=options, grid_s=grid, seeds=1)
    assert fit.unit_size_tv == 0.0, fit
    gaps = sorted(
        unit_gap_s(planted.graph, a, b)
        for a, b in itertools.pairwise(segment_units(planted.specified, planted.graph))
    )
    merged_by = lambda theta: sum(g < theta for g in gaps)  # noqa: E731
    assert merged_by(fit.theta_unit_s) == merged_by(planted_s)
    assert (fit.paper_unit_size_tv == 0.0) == (merged_by(1.5) == merged_by(planted_s))


def test_larger_theta_gives_larger_units(profile, analyzer) -> None:
    options = GenerationOptions(selection="sample", rotations=False, face="none")
    sizes = replanned_unit_sizes([varied_speech(1)], profile, analyzer, (0.0, 6.0), options, 1)
    mean = [sum(k * n for k, n in s.items()) / sum(s.values()) for s in sizes]
    assert mean[1] > mean[0]
    assert sum(bucket_shares(sizes[0]).values()) == pytest.approx(1.0)


def test_the_fitted_theta_is_used_unless_the_paper_is_asked_for(profile, analyzer) -> None:
    fit = fit_theta_unit(
        [varied_speech(1)], profile, analyzer, {5: 3, 6: 2}, options=GenerationOptions(), seeds=1
    )
    fitted = with_fitted_theta(profile, fit)
    assert fitted.theta_unit == profile.theta_unit == 1.5
    assert theta_unit_s(fitted, GenerationOptions()) == fit.theta_unit_s
    assert theta_unit_s(fitted, GenerationOptions(theta_unit_source="paper")) == 1.5
    assert theta_unit_s(fitted, GenerationOptions(theta_unit_s=0.7)) == 0.7
    assert theta_unit_s(profile, GenerationOptions()) == 1.5
    # the field is additive: a profile without it serializes without it
    assert "unit_formation" not in profile.model_dump_json()
    assert "unit_formation" in fitted.model_dump_json()


def test_the_rate_fit_matches_the_corpus_rhythm_that_the_sizes_leave_open(
    profile, analyzer
) -> None:
    """A 'corpus' whose units came from θ* = 3.5 s but whose sizes alone point elsewhere (all
    singletons, which only θ = 0 comes near): fitted to the sizes, θ gives far more units a
    minute than the corpus; fitted to sizes and rate, its units a minute are the corpus's."""
    options = GenerationOptions(selection="map", rotations=False, face="none")
    speech = varied_speech()
    planted = plan(
        speech, profile, analyzer, seed=0, options=options.model_copy(update={"theta_unit_s": 3.5})
    )
    rate = len(planted.units) / (speech.duration / 60.0)
    grid = tuple(0.25 * k for k in range(0, 21))
    sizes_only = fit_theta_unit(
        [speech], profile, analyzer, {1: 10}, options=options, grid_s=grid, seeds=1
    )
    with_rate = fit_theta_unit(
        [speech],
        profile,
        analyzer,
        {1: 10},
        options=options,
        grid_s=grid,
        seeds=1,
        target_units_per_min=rate,
    )
    assert sizes_only.method == "replan-unit-sizes"
    assert with_rate.method == "replan-unit-sizes-and-rate"
    assert with_rate.target_units_per_min == rate
    assert sizes_only.units_per_min is not None and with_rate.units_per_min is not None
    assert sizes_only.units_per_min > 1.5 * rate
    assert abs(with_rate.units_per_min / rate - 1.0) < 0.1
