"""A per-speaker θ_unit (beyond §5.2.3): fitted so that re-planning gives the corpus's unit sizes.

§5.2.3 merges neighbouring g-units closer than θ_unit and fixes θ_unit = 1.5 s, remarking that
"the threshold could be made speaker-dependent: a high value produces large units with many
gestures, a low value produces more isolated gestures". Here it is: the corpus's own text (as
TaggedSpeech) is planned with the speaker's profile; creation, selection and handedness run once
per seed, and only unit formation (§5.2.3) and unit planning (§5.2.4, which can drop colliding
gestures) are repeated for every θ of a grid. The fitted θ minimizes the total-variation distance
between the re-planned unit sizes and the annotated ones, in Table I's buckets (1, 2, ..., 6, >6);
ties go to the θ nearest the paper's 1.5 s.

The sizes alone do not fix the rhythm of units (how many a minute, hence how long each and how
long the rest between them): with `target_units_per_min` (method "replan-unit-sizes-and-rate")
the fit minimizes TV + RATE_WEIGHT · |ln(re-planned units per minute / target)|, the target
being the corpus's own units per minute (its unit count over its duration). Why: fitted on the
sizes, jl's θ (2.00 s on the evaluation's build part) re-plans that part with 9.7 units a minute
where it has 8.3, and the motion of jl's novel-text clips showed more and shorter excursions
than his held-out clips (11.5 a minute of 3.3 s against 10.2 of 4.1 s).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Final

import numpy as np

from gesture_schemas.profile import GestureProfile, UnitFormationFit
from gesture_schemas.speech import TaggedSpeech
from nova.planner.analysis import Analyzer
from nova.planner.generate import plan
from nova.planner.options import GenerationOptions
from nova.planner.unit_planning import PlanningContext, plan_units
from nova.planner.units import form_units
from nova.profile.statistics import THETA_UNIT_S

THETA_GRID_S: Final = tuple(round(0.25 * k, 2) for k in range(0, 25))
"""θ candidates, 0-6 s in steps of 0.25 s (ours)."""
FIT_SEEDS: Final = 3
"""Planning seeds per θ (ours): the re-planned sizes of a few hundred gestures settle by then."""
LARGEST_BUCKET: Final = 6
"""Table I's buckets: unit sizes 1..6 and '>6'."""
RATE_WEIGHT: Final = 1.0
"""Weight of the log ratio of units per minute against the size TV in the rate fit (ours: a
log ratio of 0.1, 10 % more units a minute, costs as much as 0.1 of TV)."""


def size_bucket(size: int) -> str:
    return str(size) if size <= LARGEST_BUCKET else f">{LARGEST_BUCKET}"


def bucket_shares(sizes: Mapping[int, float]) -> dict[str, float]:
    """Unit-size counts {size: n} as shares of Table I's buckets (empty for no units)."""
    out: dict[str, float] = {}
    for size, n in sizes.items():
        bucket = size_bucket(int(size))
        out[bucket] = out.get(bucket, 0.0) + float(n)
    total = sum(out.values())
    return {k: v / total for k, v in out.items()} if total > 0 else {}


def bucket_tv(p: Mapping[str, float], q: Mapping[str, float]) -> float:
    """½ Σ |p − q| over Table I's buckets (1 when either side is empty)."""
    if not p or not q:
        return 1.0
    return 0.5 * sum(abs(p.get(k, 0.0) - q.get(k, 0.0)) for k in set(p) | set(q))


def replanned_unit_sizes(
    speeches: Sequence[TaggedSpeech],
    profile: GestureProfile,
    analyzer: Analyzer,
    thetas_s: Sequence[float],
    options: GenerationOptions,
    seeds: int,
) -> list[Counter[int]]:
    """For every θ of `thetas_s`, the unit sizes {size: count} of all speeches and seeds."""
    out: list[Counter[int]] = [Counter() for _ in thetas_s]
    for speech in speeches:
        for seed in range(seeds):
            trace = plan(speech, profile, analyzer, seed=seed, options=options)
            for k, theta in enumerate(thetas_s):
                formed = form_units(trace.specified, trace.graph, theta)
                ctx = PlanningContext(
                    graph=trace.graph, profile=profile, rng=np.random.default_rng(seed)
                )
                out[k].update(len(u.gestures) for u in plan_units(ctx, formed))
    return out


def fit_theta_unit(
    speeches: Sequence[TaggedSpeech],
    profile: GestureProfile,
    analyzer: Analyzer,
    target_unit_sizes: Mapping[int, float],
    *,
    options: GenerationOptions,
    grid_s: Sequence[float] = THETA_GRID_S,
    seeds: int = FIT_SEEDS,
    target_units_per_min: float | None = None,
) -> UnitFormationFit:
    """The θ of `grid_s` whose re-planned unit sizes are nearest `target_unit_sizes` (docstring),
    and with `target_units_per_min` whose units per minute are also nearest that.

    `options` are those of the planning the θ is for (selection, tag lexemes); the fit ignores
    their θ settings and rotations/face (which do not change units).
    """
    if not grid_s:
        raise ValueError("the θ grid is empty")
    quiet = options.model_copy(update={"rotations": False, "face": "none", "theta_unit_s": None})
    target = bucket_shares(target_unit_sizes)
    thetas = [*grid_s, profile.theta_unit]
    sizes = replanned_unit_sizes(speeches, profile, analyzer, thetas, quiet, seeds)
    distances = [bucket_tv(bucket_shares(s), target) for s in sizes]
    minutes = seeds * sum(speech.duration for speech in speeches) / 60.0
    rates = [sum(s.values()) / minutes if minutes > 0 else 0.0 for s in sizes]
    objective = list(distances)
    if target_units_per_min is not None and target_units_per_min > 0:
        objective = [
            d + RATE_WEIGHT * abs(np.log(max(r, 1e-9) / target_units_per_min))
            for d, r in zip(distances, rates, strict=True)
        ]
    best = min(
        range(len(grid_s)), key=lambda k: (round(objective[k], 9), abs(grid_s[k] - THETA_UNIT_S))
    )
    return UnitFormationFit(
        theta_unit_s=float(grid_s[best]),
        unit_size_tv=distances[best],
        paper_unit_size_tv=distances[-1],
        grid_s=tuple(float(t) for t in grid_s),
        seeds=seeds,
        selection=options.selection,
        tag_lexemes=options.tag_lexemes,
        method="replan-unit-sizes"
        if target_units_per_min is None
        else "replan-unit-sizes-and-rate",
        units_per_min=rates[best],
        target_units_per_min=target_units_per_min,
    )


def corpus_units_per_min(profile: GestureProfile) -> float:
    """The profile's corpus's g-units per minute (its unit count over its duration)."""
    return profile.unit_count / (profile.corpus_duration / 60.0) if profile.corpus_duration else 0.0


def with_fitted_theta(profile: GestureProfile, fit: UnitFormationFit) -> GestureProfile:
    """`profile` with `fit` stored in its `unit_formation` (its `theta_unit` unchanged)."""
    return GestureProfile.model_validate({**profile.model_dump(), "unit_formation": fit})
