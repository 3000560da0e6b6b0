"""Bootstrap intervals of a pooled accuracy whose judgements come in clusters.

Pooled over the rotations of the split, one real segment is judged in up to three rotations
(and one novel text and seed in all of them): its judgements are not independent samples. These
intervals resample the clusters (segments, or texts×seeds), each bringing all its judgements,
with the study's settings (`bootstrap`: RESAMPLES, CONFIDENCE, BOOTSTRAP_SEED). The pooled mean
of a resample is the sum of its clusters' scores over the sum of their judgement counts.

* `cluster_interval`: clusters in strata (e.g. each speaker's segments), each stratum resampled
  on its own, so every resample keeps each speaker's number of segments.
* `two_way_interval`: Test 2 of real material pairs a segment of one speaker with one of the
  other, so the pair table is resampled by its rows and its columns (each speaker's segments)
  independently, as `real_material.pair_table_interval` does for one rotation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from gesture_tools.evaluation.bootstrap import BOOTSTRAP_SEED, CONFIDENCE, RESAMPLES


def _percentiles(means: np.ndarray) -> tuple[float, float]:
    tail = 100.0 * (1.0 - CONFIDENCE) / 2.0
    low, high = np.percentile(means, [tail, 100.0 - tail])
    return float(low), float(high)


def cluster_interval(
    strata: Sequence[tuple[Sequence[float], Sequence[int]]],
    *,
    seed: int = BOOTSTRAP_SEED,
    resamples: int = RESAMPLES,
) -> tuple[float, float]:
    """(low, high) of the CONFIDENCE interval of the pooled mean, resampling clusters.

    `strata`: per stratum, (score sum of each cluster (n,), judgement count of each cluster
    (n,)). Each stratum's clusters are drawn with replacement, as many as it has; NaNs if there
    is no judgement at all."""
    kept = [
        (np.asarray(s, dtype=np.float64), np.asarray(c, dtype=np.float64))
        for s, c in strata
        if len(s) > 0
    ]
    if not kept or sum(float(c.sum()) for _, c in kept) == 0.0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    sums = np.zeros(resamples)
    counts = np.zeros(resamples)
    for s, c in kept:
        drawn = rng.integers(0, len(s), size=(resamples, len(s)))
        sums += s[drawn].sum(axis=1)
        counts += c[drawn].sum(axis=1)
    valid = counts > 0
    return _percentiles(sums[valid] / counts[valid])


def two_way_interval(
    sums: np.ndarray,
    counts: np.ndarray,
    *,
    seed: int = BOOTSTRAP_SEED,
    resamples: int = RESAMPLES,
) -> tuple[float, float]:
    """(low, high) of the CONFIDENCE interval of Σ sums / Σ counts, resampling the rows and the
    columns of the tables independently.

    `sums` (n_a, n_b): score sum of the pairs of row segment a and column segment b (over the
    rotations both were judged in); `counts` (n_a, n_b): how many such pairs. NaNs if none."""
    s = np.asarray(sums, dtype=np.float64)
    c = np.asarray(counts, dtype=np.float64)
    if s.shape != c.shape or s.ndim != 2:
        raise ValueError(f"sums {s.shape} and counts {c.shape} must be one 2-D shape")
    if c.sum() == 0.0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    n_a, n_b = s.shape
    # weight of each row (column) in a resample = how often it was drawn: (R, n_a), (R, n_b)
    rows = rng.integers(0, n_a, size=(resamples, n_a))
    columns = rng.integers(0, n_b, size=(resamples, n_b))
    w_a = np.zeros((resamples, n_a))
    w_b = np.zeros((resamples, n_b))
    np.add.at(w_a, (np.arange(resamples)[:, None], rows), 1.0)
    np.add.at(w_b, (np.arange(resamples)[:, None], columns), 1.0)
    numerator = np.einsum("ri,ij,rj->r", w_a, s, w_b)
    denominator = np.einsum("ri,ij,rj->r", w_a, c, w_b)
    valid = denominator > 0
    return _percentiles(numerator[valid] / denominator[valid])
