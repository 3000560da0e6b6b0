"""How alike the two parts of a corpus split are: the split's representativeness, printed.

A split is a study design, to be chosen on how well each part stands for the speaker, not on
the observers' scores. Per property of the annotation, the total-variation distance
(`fidelity.total_variation`) between the build part and the held-out part:

    lexemes      the phrases' lexemes (Table II)
    handedness   the phrases' LH / RH / 2H (Fig. 9)
    unit sizes   gestures per g-unit in Table I's buckets
    rest time    each rest pose's share of the time between consecutive units (within one
                 held-out script for the held-out part: what its clips show)

Both parts are read from the annotation itself (no profile, no re-creation), so the figures
are the same for every planner setting. `chance_balance` gives the yardstick: the same
distances over seeded random assignments of whole segments, i.e. how far apart two parts of
this size are by sampling alone.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gesture_schemas.corpus import AnnotatedCorpus, PhraseAnnotation, UnitAnnotation
from gesture_tools.evaluation.corpus_split import CorpusSplit, segment_count, split_by_segments
from gesture_tools.evaluation.fidelity import distribution, total_variation
from gesture_tools.evaluation.paper_results import unit_size_bucket

PROPERTIES = ("lexemes", "handedness", "unit sizes", "rest time")


@dataclass(frozen=True)
class SplitBalance:
    """TV between the build and held-out parts per property (`PROPERTIES` order)."""

    speaker: str
    rule: str
    tv: tuple[float, ...]
    build_gestures: int
    held_out_gestures: int


def _unit_sizes(units: Sequence[UnitAnnotation], phrases: Sequence[PhraseAnnotation]) -> list[int]:
    """Gestures per unit: the phrases whose start lies inside the unit."""
    return [sum(1 for p in phrases if u.start <= p.start < u.end) for u in units]


def _rest_time(groups: Sequence[Sequence[UnitAnnotation]]) -> dict[str, float]:
    """Each pose's share of the gaps between consecutive units of each group."""
    times: dict[str, float] = {}
    for units in groups:
        for a, b in itertools.pairwise(sorted(units, key=lambda u: u.start)):
            if a.retraction is not None and b.start > a.end:
                times[a.retraction.value] = times.get(a.retraction.value, 0.0) + b.start - a.end
    total = sum(times.values())
    return {k: v / total for k, v in times.items()} if total > 0 else {}


def _tv(p: dict[str, float], q: dict[str, float]) -> float:
    return total_variation(p, q) if p and q else float("nan")


def split_balance(corpus: AnnotatedCorpus, split: CorpusSplit) -> SplitBalance:
    """The build part (`split.build`) against the held-out windows of `corpus`."""
    windows = split.held_out_windows_s
    held_units = [[u for u in corpus.units if a <= u.start and u.end <= b] for a, b in windows]
    held_phrases = [p for p in corpus.phrases if any(a <= p.start < b for a, b in windows)]
    build = split.build
    return SplitBalance(
        speaker=corpus.speaker,
        rule=split.rule,
        tv=(
            _tv(
                distribution(p.lexeme for p in build.phrases),
                distribution(p.lexeme for p in held_phrases),
            ),
            _tv(
                distribution(p.handedness.value for p in build.phrases),
                distribution(p.handedness.value for p in held_phrases),
            ),
            _tv(
                distribution(unit_size_bucket(n) for n in _unit_sizes(build.units, build.phrases)),
                distribution(
                    unit_size_bucket(n)
                    for units in held_units
                    for n in _unit_sizes(units, held_phrases)
                ),
            ),
            _tv(_rest_time([build.units]), _rest_time(held_units)),
        ),
        build_gestures=len(build.phrases),
        held_out_gestures=len(held_phrases),
    )


NULL_DRAWS = 100
"""Random splits drawn for `chance_balance` (ours)."""
NULL_SEED = 20080115
"""Seed of those draws (fixed: the same figures on every run)."""


def chance_balance(
    corpus: AnnotatedCorpus, held_out_share: float = 0.4, draws: int = NULL_DRAWS
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(median, 90th percentile) per property of the TV between the parts over `draws` seeded
    random assignments of whole segments, round(held_out_share · segments) held out: how far
    apart two parts of this size drift by chance, whichever the rule."""
    count = segment_count(corpus)
    held = max(1, round(held_out_share * count))
    rng = np.random.default_rng(NULL_SEED)
    rows = []
    for _ in range(draws):
        flags = np.ones(count, dtype=bool)
        flags[rng.choice(count, size=held, replace=False)] = False
        rows.append(split_balance(corpus, split_by_segments(corpus, flags.tolist())).tv)
    table = np.asarray(rows)  # (draws, len(PROPERTIES))
    return (
        tuple(float(x) for x in np.nanmedian(table, axis=0)),
        tuple(float(x) for x in np.nanpercentile(table, 90, axis=0)),
    )
