"""An observer that sees only motion: a speaker learned from the joint positions of clips.

The closer analog of §7.1's reviewers, who watched animations: it never reads a script. Each
clip is reduced to `motion_features` (gesture space and height, amplitude, handedness and rate
from the wrists, rest periods). A speaker is a Gaussian per feature, its mean learned from that
speaker's training clips and its variance pooled over all speakers' clips (within-speaker
scatter, as in linear discriminant analysis), so that

    log L(clip | speaker) = Σ_f log N(x_f; μ_{speaker,f}, σ²_f)

Two speakers with the same training clips get the same means and so equal likelihoods (a tie,
which the tests count as half). A feature that does not vary within speakers gets the variance
floor VARIANCE_FLOOR times its overall scale.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np

from gesture_tools.evaluation.motion_features import FloatArray, MotionFeatures

VARIANCE_FLOOR: Final = 1e-3
"""Relative floor of a pooled variance (ours): keeps every likelihood finite."""


@dataclass(frozen=True)
class MotionObserver:
    """One speaker as the motion observer learned it: per-feature means and pooled variances."""

    mean: FloatArray
    """(F,) this speaker's feature means."""
    variance: FloatArray
    """(F,) pooled within-speaker variances (shared by every speaker of one study)."""

    def log_likelihood_terms(self, features: MotionFeatures) -> FloatArray:
        """(F,) each feature's log N(x_f; μ_f, σ²_f), in `MOTION_FEATURES` order."""
        x = features.as_array()
        terms: FloatArray = -0.5 * (
            (x - self.mean) ** 2 / self.variance + np.log(2 * np.pi * self.variance)
        )
        return terms

    def log_likelihood(self, features: MotionFeatures) -> float:
        return float(np.sum(self.log_likelihood_terms(features)))


def learn_observers(training: Mapping[str, Sequence[MotionFeatures]]) -> dict[str, MotionObserver]:
    """Speaker -> observer from each speaker's training clips (at least one per speaker)."""
    if any(not clips for clips in training.values()) or not training:
        raise ValueError("every speaker needs at least one training clip")
    arrays = {s: np.stack([c.as_array() for c in clips]) for s, clips in training.items()}
    means = {s: a.mean(axis=0) for s, a in arrays.items()}
    residuals = np.concatenate([a - means[s] for s, a in arrays.items()])
    dof = max(len(residuals) - len(arrays), 1)
    pooled = np.sum(residuals**2, axis=0) / dof
    scale = np.concatenate(list(arrays.values())).std(axis=0)
    floor = VARIANCE_FLOOR * np.maximum(scale**2, 1e-6)
    variance = np.maximum(pooled, floor)
    return {s: MotionObserver(mean=means[s], variance=variance) for s in arrays}
