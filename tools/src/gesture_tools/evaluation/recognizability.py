"""Whose style is it? §7.1's two tests, answered by the likelihood classifier.

* Test 1 (one clip): a script is assigned the speaker under whose profile it is most likely
  (`style_model`). The paper's reviewers were right 69 % of the time.
* Test 2 (side by side): two scripts of the same text and seed, one per speaker, are assigned
  the two speakers the way with the higher joint likelihood, log L(a|A) + log L(b|B) against
  log L(a|B) + log L(b|A). The reviewers were right 88 % of the time.

A tie (equal likelihoods, e.g. two scripts without gestures) counts as half right: a guess.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar


class Observed(Protocol):
    """What the tests need of any observed features: whether anything was gestured at all."""

    @property
    def gesture_count(self) -> int: ...


F = TypeVar("F", bound=Observed)
F_contra = TypeVar("F_contra", contravariant=True)


class StyleScorer(Protocol[F_contra]):
    """Anything that scores features for one speaker (profile model, script or motion observer)."""

    def log_likelihood(self, features: F_contra, /) -> float: ...


@dataclass(frozen=True)
class LabelledScript(Generic[F]):
    """A generated script's (or clip's) features, with the speaker and text/seed it was made for."""

    speaker: str
    trial: str
    """What pairs scripts side by side: the text name and seed, e.g. 'weather-report.en#3'."""
    features: F


@dataclass(frozen=True)
class Recognizability:
    """Accuracies (fractions) of both tests, overall and per true speaker."""

    single_accuracy: float
    single_by_speaker: Mapping[str, float]
    single_count: int
    pair_accuracy: float
    pair_count: int
    empty_scripts: int
    """Scripts without gestures (they can only be guessed)."""
    single_scores: tuple[float, ...] = ()
    """Each script's Test 1 score (1, 0 or a tie's share), for confidence intervals."""
    pair_scores: tuple[float, ...] = ()
    """Each pair's Test 2 score."""


def _score(correct: bool, tie: bool) -> float:
    return 0.5 if tie else float(correct)


def single_score(script: LabelledScript[F], models: Mapping[str, StyleScorer[F]]) -> float:
    """1 if the most likely speaker is the true one, 0.5 for a tie involving it, else 0."""
    scores = {name: m.log_likelihood(script.features) for name, m in models.items()}
    best = max(scores.values())
    winners = [name for name, s in scores.items() if s == best]
    if script.speaker not in winners:
        return 0.0
    return 1.0 / len(winners)


def pair_score(
    first: LabelledScript[F], second: LabelledScript[F], models: Mapping[str, StyleScorer[F]]
) -> float:
    """1 if assigning the two speakers the right way round is the more likely assignment."""
    a, b = models[first.speaker], models[second.speaker]
    right = a.log_likelihood(first.features) + b.log_likelihood(second.features)
    swapped = b.log_likelihood(first.features) + a.log_likelihood(second.features)
    return _score(right > swapped, right == swapped)


def recognizability(
    scripts: Sequence[LabelledScript[F]], models: Mapping[str, StyleScorer[F]]
) -> Recognizability:
    """Both tests over `scripts`; Test 2 pairs every two scripts of one trial (two speakers)."""
    if not scripts:
        raise ValueError("recognizability needs at least one script")
    speakers = sorted(models)
    singles = [single_score(s, models) for s in scripts]
    by_speaker = {
        speaker: [score for s, score in zip(scripts, singles, strict=True) if s.speaker == speaker]
        for speaker in speakers
    }
    trials: dict[str, dict[str, LabelledScript[F]]] = {}
    for s in scripts:
        trials.setdefault(s.trial, {})[s.speaker] = s
    pairs = [
        pair_score(trial[first], trial[second], models)
        for trial in trials.values()
        for i, first in enumerate(speakers)
        for second in speakers[i + 1 :]
        if first in trial and second in trial
    ]
    return Recognizability(
        single_accuracy=sum(singles) / len(singles),
        single_by_speaker={k: sum(v) / len(v) for k, v in by_speaker.items() if v},
        single_count=len(singles),
        pair_accuracy=sum(pairs) / len(pairs) if pairs else float("nan"),
        pair_count=len(pairs),
        empty_scripts=sum(1 for s in scripts if s.features.gesture_count == 0),
        single_scores=tuple(singles),
        pair_scores=tuple(pairs),
    )
