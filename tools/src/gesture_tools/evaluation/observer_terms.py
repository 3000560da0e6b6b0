"""Which of an observer's factors carry the signal, per true speaker (diagnosis).

For every tested script and every factor of the observer's log-likelihood
(`script_observer.TERMS`; for the motion observer, its features `MOTION_FEATURES`): the
log-likelihood ratio of the true speaker against the other one
(a two-speaker study), averaged over that speaker's scripts, and the share of its scripts that
the factor alone names right (ties count half). A factor with a ratio near 0 carries nothing;
a negative one pulls toward the wrong speaker. Printed by `make eval`, never used by the
observer.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

from gesture_tools.evaluation.motion_features import MotionFeatures
from gesture_tools.evaluation.motion_observer import MotionObserver
from gesture_tools.evaluation.recognizability import LabelledScript, Observed
from gesture_tools.evaluation.script_observer import TERMS, ScriptObserver
from gesture_tools.evaluation.style_model import ScriptFeatures


@dataclass(frozen=True)
class TermSignal:
    """One true speaker's per-factor figures, in `TERMS` (or `MOTION_FEATURES`) order."""

    speaker: str
    scripts: int
    mean_log_ratio: tuple[float, ...]
    """Mean of log L(own) − log L(other), per factor."""
    alone_correct: tuple[float, ...]
    """Share of the speaker's scripts the factor alone names right (ties half)."""


F = TypeVar("F", bound=Observed)


def _signals(
    speakers: Sequence[str],
    tested: Sequence[LabelledScript[F]],
    ratios_of: Callable[[str, str, F], Sequence[float]],
) -> tuple[TermSignal, ...]:
    """Per speaker (exactly two), the figures of `tested`; ratios_of(own, other, features) are
    the per-factor log ratios own − other."""
    if len(speakers) != 2:
        raise ValueError(f"the factor split compares two speakers, got {len(speakers)}")
    out = []
    for speaker in speakers:
        (other,) = (s for s in speakers if s != speaker)
        ratios = [
            list(ratios_of(speaker, other, t.features)) for t in tested if t.speaker == speaker
        ]
        count = max(len(ratios), 1)
        width = len(ratios[0]) if ratios else 0
        out.append(
            TermSignal(
                speaker=speaker,
                scripts=len(ratios),
                mean_log_ratio=tuple(sum(r[k] for r in ratios) / count for k in range(width)),
                alone_correct=tuple(
                    sum(1.0 if r[k] > 0 else 0.5 if r[k] == 0 else 0.0 for r in ratios) / count
                    for k in range(width)
                ),
            )
        )
    return tuple(out)


def term_signals(
    observers: Mapping[str, ScriptObserver],
    tested: Sequence[LabelledScript[ScriptFeatures]],
) -> tuple[TermSignal, ...]:
    """Per speaker of `observers` (exactly two), the figures of `tested` (module docstring)."""

    def ratios(own: str, other: str, features: ScriptFeatures) -> list[float]:
        mine = observers[own].log_likelihood_terms(features)
        theirs = observers[other].log_likelihood_terms(features)
        return [mine[k] - theirs[k] for k in TERMS]

    return _signals(list(observers), tested, ratios)


def motion_term_signals(
    observers: Mapping[str, MotionObserver],
    tested: Sequence[LabelledScript[MotionFeatures]],
) -> tuple[TermSignal, ...]:
    """The same per motion feature (`MOTION_FEATURES` order) for the motion observer."""

    def ratios(own: str, other: str, features: MotionFeatures) -> list[float]:
        mine = observers[own].log_likelihood_terms(features)
        theirs = observers[other].log_likelihood_terms(features)
        return [float(d) for d in mine - theirs]

    return _signals(list(observers), tested, ratios)
