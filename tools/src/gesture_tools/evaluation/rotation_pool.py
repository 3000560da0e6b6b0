"""Judgements of one observer in several rotations of the split, pooled with cluster intervals.

Each judgement carries the cluster it belongs to: a real segment (e.g. 'jl#04', judged in every
rotation that builds it) or a novel text and seed ('weather-report.en#3', judged in every
rotation). Pooled Test 1 is the mean over every (rotation, item), pooled Test 2 the mean over
every (rotation, pair); their intervals resample the clusters (`cluster_bootstrap`), so that a
segment judged in three rotations counts once, not as three independent samples. The interval
that treats every judgement as independent (`bootstrap.bootstrap_interval`) is kept beside it
for comparison.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.cluster_bootstrap import cluster_interval, two_way_interval
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.recognizability import Recognizability


@dataclass(frozen=True)
class Judged:
    """One Test 1 judgement."""

    speaker: str
    """The item's true speaker."""
    stratum: str
    """Clusters are resampled within their stratum (real segments: the speaker; texts×seeds:
    one stratum, '')."""
    cluster: str
    score: float


@dataclass(frozen=True)
class JudgedPair:
    """One Test 2 judgement: the first speaker's item beside the second's."""

    first: str
    """Cluster of the first speaker's item (a segment, or the text and seed)."""
    second: str
    """Cluster of the second speaker's item (for texts×seeds the same as `first`)."""
    score: float


@dataclass(frozen=True)
class RotationFigures:
    """One observer on one rotation's material, as the single-split study prints it."""

    rotation: int
    recognition: Recognizability
    single_interval: tuple[float, float]
    pair_interval: tuple[float, float]
    tested: Mapping[str, int]
    """Speaker -> items (scripts or clips) judged."""
    singles: tuple[Judged, ...]
    pairs: tuple[JudgedPair, ...]


@dataclass(frozen=True)
class PooledFigures:
    """One observer pooled over rotations: Test 1 / Test 2 with cluster intervals and counts."""

    observer: str
    """'scripts' or 'motion'."""
    material: str
    """'real' (build-part segments) or 'generated' (novel-text scripts)."""
    rotations: tuple[RotationFigures, ...]
    single_accuracy: float
    single_by_speaker: Mapping[str, float]
    single_count: int
    single_clusters: Mapping[str, int]
    """Stratum -> distinct clusters of the Test 1 judgements."""
    single_interval: tuple[float, float]
    """Clusters resampled."""
    single_independent_interval: tuple[float, float]
    """Every judgement resampled as if independent (for comparison only)."""
    pair_accuracy: float
    pair_count: int
    pair_interval: tuple[float, float]
    pair_independent_interval: tuple[float, float]


def _single_strata(singles: Sequence[Judged]) -> dict[str, tuple[list[float], list[int]]]:
    """Stratum -> (score sum, count) of each of its clusters, clusters in sorted order."""
    table: dict[str, dict[str, list[float]]] = {}
    for j in singles:
        table.setdefault(j.stratum, {}).setdefault(j.cluster, []).append(j.score)
    return {
        stratum: (
            [sum(clusters[k]) for k in sorted(clusters)],
            [len(clusters[k]) for k in sorted(clusters)],
        )
        for stratum, clusters in sorted(table.items())
    }


def pair_tables(pairs: Sequence[JudgedPair]) -> tuple[np.ndarray, np.ndarray]:
    """(sums, counts), each (n_first, n_second): the pairs' score sum and count per cluster
    pair, rows and columns in sorted cluster order."""
    rows = {k: i for i, k in enumerate(sorted({p.first for p in pairs}))}
    columns = {k: i for i, k in enumerate(sorted({p.second for p in pairs}))}
    sums = np.zeros((len(rows), len(columns)))
    counts = np.zeros((len(rows), len(columns)))
    for p in pairs:
        sums[rows[p.first], columns[p.second]] += p.score
        counts[rows[p.first], columns[p.second]] += 1.0
    return sums, counts


def pool(
    observer: str, material: str, rotations: Sequence[RotationFigures], *, two_way: bool
) -> PooledFigures:
    """Pool `rotations` (module docstring). `two_way`: a pair's two items are different
    clusters (real segments: rows and columns resampled); else one (the text and seed)."""
    singles = [j for r in rotations for j in r.singles]
    pairs = [p for r in rotations for p in r.pairs]
    if not singles:
        raise EvaluationError(f"{observer} ({material}): no judgements to pool")
    strata = _single_strata(singles)
    speakers = sorted({j.speaker for j in singles})
    by_speaker = {s: float(np.mean([j.score for j in singles if j.speaker == s])) for s in speakers}
    if two_way:
        sums, counts = pair_tables(pairs)
        pair_interval = two_way_interval(sums, counts)
    else:
        one: dict[str, list[float]] = {}
        for p in pairs:
            one.setdefault(p.first, []).append(p.score)
        pair_interval = cluster_interval(
            [([sum(one[k]) for k in sorted(one)], [len(one[k]) for k in sorted(one)])]
        )
    pair_scores = [p.score for p in pairs]
    return PooledFigures(
        observer=observer,
        material=material,
        rotations=tuple(rotations),
        single_accuracy=float(np.mean([j.score for j in singles])),
        single_by_speaker=by_speaker,
        single_count=len(singles),
        single_clusters={k: len(v[0]) for k, v in strata.items()},
        single_interval=cluster_interval(list(strata.values())),
        single_independent_interval=bootstrap_interval([j.score for j in singles]),
        pair_accuracy=float(np.mean(pair_scores)) if pairs else float("nan"),
        pair_count=len(pairs),
        pair_interval=pair_interval,
        pair_independent_interval=bootstrap_interval(pair_scores),
    )
