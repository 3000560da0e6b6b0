"""Which of the script observer's factors carry the signal, per true speaker (diagnosis).

For every tested script and every factor of the observer's log-likelihood
(`script_observer.TERMS`): the log-likelihood ratio of the true speaker against the other one
(a two-speaker study), averaged over that speaker's scripts, and the share of its scripts that
the factor alone names right (ties count half). A factor with a ratio near 0 carries nothing;
a negative one pulls toward the wrong speaker. Printed by `make eval`, never used by the
observer.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from gesture_tools.evaluation.recognizability import LabelledScript
from gesture_tools.evaluation.script_observer import TERMS, ScriptObserver
from gesture_tools.evaluation.style_model import ScriptFeatures


@dataclass(frozen=True)
class TermSignal:
    """One true speaker's per-factor figures, in `TERMS` order."""

    speaker: str
    scripts: int
    mean_log_ratio: tuple[float, ...]
    """Mean of log L(own) − log L(other), per factor."""
    alone_correct: tuple[float, ...]
    """Share of the speaker's scripts the factor alone names right (ties half)."""


def term_signals(
    observers: Mapping[str, ScriptObserver],
    tested: Sequence[LabelledScript[ScriptFeatures]],
) -> tuple[TermSignal, ...]:
    """Per speaker of `observers` (exactly two), the figures of `tested` (module docstring)."""
    if len(observers) != 2:
        raise ValueError(f"the factor split compares two speakers, got {len(observers)}")
    out = []
    for speaker in observers:
        (other,) = (s for s in observers if s != speaker)
        own = [t for t in tested if t.speaker == speaker]
        ratios = []
        for t in own:
            mine = observers[speaker].log_likelihood_terms(t.features)
            theirs = observers[other].log_likelihood_terms(t.features)
            ratios.append([mine[k] - theirs[k] for k in TERMS])
        count = max(len(ratios), 1)
        out.append(
            TermSignal(
                speaker=speaker,
                scripts=len(ratios),
                mean_log_ratio=tuple(sum(r[k] for r in ratios) / count for k in range(len(TERMS))),
                alone_correct=tuple(
                    sum(1.0 if r[k] > 0 else 0.5 if r[k] == 0 else 0.0 for r in ratios) / count
                    for k in range(len(TERMS))
                ),
            )
        )
    return tuple(out)
