"""Percentile bootstrap confidence interval of a mean accuracy (seeded, so runs repeat)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

import numpy as np

RESAMPLES: Final = 2000
CONFIDENCE: Final = 0.95
BOOTSTRAP_SEED: Final = 20080107
"""Fixed seed of the resampling: the same scores always give the same interval."""


def bootstrap_interval(
    scores: Sequence[float], *, seed: int = BOOTSTRAP_SEED, resamples: int = RESAMPLES
) -> tuple[float, float]:
    """(low, high) of the CONFIDENCE percentile interval of mean(scores); NaNs if empty.

    `scores` are independent trials (one per script, or per pair); shape (n,).
    """
    values = np.asarray(scores, dtype=np.float64)
    if len(values) == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)
    tail = 100.0 * (1.0 - CONFIDENCE) / 2.0
    low, high = np.percentile(means, [tail, 100.0 - tail])
    return float(low), float(high)
