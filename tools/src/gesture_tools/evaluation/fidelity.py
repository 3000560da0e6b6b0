"""How close generated scripts come to the profile they were generated from.

For one speaker, the gestures of all its generated scripts are pooled into distributions of
lexemes (Table II), handedness (Fig. 9) and g-unit sizes (Table I's buckets), each compared with
the profile's by the total-variation distance

    TV(p, q) = ½ Σ_x |p(x) - q(x)|        (0: identical, 1: disjoint)

and the unit sizes also with Table I's row of the speaker. The gesture rate is gestures per
minute of speech (all scripts' gestures over all their durations) against the profile's rate
(§4.2, used by selection in §5.2.2). Gesture space: the heights of the gestures' start
positions (Table III) against those of the profile's GestureDB samples, which unit planning
draws from (§5.2.4). Rest poses: the units' retraction poses against the corpus units' (the
profile's `retractions`; §5.2.4 chooses them by the gap to the next unit), and each pose's
share of the rest *time* (from a unit's retraction to the next unit, the last one to the
script's end) against the corpus's rest time between units (`nova.planner.rest_poses`): what
an onlooker sees, since a long gap in one pose shows longer than a short one.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from gesture_schemas.profile import GestureProfile
from gesture_tools.evaluation.paper_results import (
    UNIT_SIZE_BUCKETS,
    paper_results,
    unit_size_bucket,
)
from gesture_tools.evaluation.style_model import ScriptFeatures
from nova.planner.rest_poses import rest_time_shares


def total_variation(p: Mapping[str, float], q: Mapping[str, float]) -> float:
    """½ Σ |p - q| over the union of the keys; both are normalized to sum 1 first.

    Raises:
        ValueError: a distribution is empty, has a negative entry or sums to 0.
    """
    p, q = _normalized(p, "p"), _normalized(q, "q")
    return 0.5 * sum(abs(p.get(k, 0.0) - q.get(k, 0.0)) for k in p.keys() | q.keys())


def _normalized(table: Mapping[str, float], name: str) -> dict[str, float]:
    if any(v < 0 for v in table.values()):
        raise ValueError(f"distribution {name} has a negative entry: {dict(table)}")
    total = sum(table.values())
    if not total > 0:
        raise ValueError(f"distribution {name} is empty or sums to 0")
    return {k: v / total for k, v in table.items()}


def distribution(values: Iterable[str]) -> dict[str, float]:
    """Relative frequencies of `values` (empty for no values)."""
    counts = Counter(values)
    total = sum(counts.values())
    return {k: n / total for k, n in counts.items()} if total else {}


def unit_size_distribution(sizes: Iterable[int]) -> dict[str, float]:
    """Shares of Table I's buckets among `sizes`."""
    return distribution(unit_size_bucket(n) for n in sizes)


def profile_unit_sizes(profile: GestureProfile) -> dict[str, float]:
    """The profile's unit-size counts as shares of Table I's buckets."""
    counts = dict.fromkeys(UNIT_SIZE_BUCKETS, 0.0)
    for size, n in profile.unit_sizes.items():
        counts[unit_size_bucket(int(size))] += n
    return _normalized(counts, f"{profile.speaker}.unit_sizes")


@dataclass(frozen=True)
class Fidelity:
    """One speaker's generated distributions against the profile's (TV distances)."""

    speaker: str
    scripts: int
    gestures: int
    units: int
    lexeme_tv: float
    handedness_tv: float
    unit_size_tv: float
    unit_size_tv_table_i: float | None
    """Against Table I's row for this speaker; None for a speaker not in Table I."""
    gesture_rate_per_min: float
    profile_gesture_rate_per_min: float
    lexeme_tv_other: Mapping[str, float]
    """The same generated lexemes against each other speaker's profile (a baseline)."""
    lexeme_shares: Mapping[str, float]
    """Share of each lexeme among the generated gestures."""
    handedness_shares: Mapping[str, float]
    """Share of LH, RH and 2H among the generated gestures."""
    profile_lexeme_shares: Mapping[str, float]
    profile_handedness_shares: Mapping[str, float]
    height_tv: float | None = None
    """Start-position heights against the profile's GestureDB samples' (None: no positions)."""
    rest_pose_tv: float | None = None
    """Retraction poses against the corpus units' (None: no units or no retractions)."""
    rest_pose_shares: Mapping[str, float] | None = None
    profile_rest_pose_shares: Mapping[str, float] | None = None
    rest_time_tv: float | None = None
    """Each pose's share of the rest time against the corpus's rest time between units (None:
    no rest time)."""
    rest_time_shares: Mapping[str, float] | None = None
    profile_rest_time_shares: Mapping[str, float] | None = None


def fidelity(
    speaker_scripts: Sequence[ScriptFeatures],
    durations_s: Sequence[float],
    profile: GestureProfile,
    others: Sequence[GestureProfile] = (),
) -> Fidelity:
    """Pool `speaker_scripts` (generated with `profile`) and compare (module docstring).

    Raises:
        ValueError: no gestures at all were generated (nothing to compare).
    """
    lexemes = [x for s in speaker_scripts for x in s.lexemes]
    hands = [x for s in speaker_scripts for x in s.hands]
    sizes = [x for s in speaker_scripts for x in s.unit_sizes]
    if not lexemes:
        raise ValueError(
            f"the {len(speaker_scripts)} scripts of {profile.speaker} have no gestures"
        )
    generated_lexemes = distribution(lexemes)
    generated_hands = distribution(hands)
    generated_sizes = unit_size_distribution(sizes)
    table_i = paper_results().unit_size_shares.get(profile.speaker)
    minutes = sum(durations_s) / 60.0
    heights = distribution(h for s in speaker_scripts for h in s.heights)
    profile_heights = distribution(g.start_position.height.value for g in profile.gesture_db)
    rests = distribution(r for s in speaker_scripts for r in s.rest_poses)
    profile_rests = distribution(r.pose.value for r in profile.retractions)
    rest_time_by_pose: dict[str, float] = {}
    for script in speaker_scripts:
        if len(script.rest_times_s) != len(script.rest_poses):
            continue  # features made without rest times (e.g. by hand): no rest time to add
        for pose, rest_s in zip(script.rest_poses, script.rest_times_s, strict=True):
            rest_time_by_pose[pose] = rest_time_by_pose.get(pose, 0.0) + rest_s
    rest_total_s = sum(rest_time_by_pose.values())
    rest_times = (
        {pose: t / rest_total_s for pose, t in rest_time_by_pose.items()}
        if rest_total_s > 0
        else {}
    )
    profile_rest_times = (
        {pose.value: share for pose, share in rest_time_shares(profile.retractions).items()}
        if profile.retractions
        else {}
    )
    return Fidelity(
        speaker=profile.speaker,
        scripts=len(speaker_scripts),
        gestures=len(lexemes),
        units=len(sizes),
        lexeme_tv=total_variation(generated_lexemes, profile.lexeme_frequency),
        handedness_tv=total_variation(generated_hands, profile.handedness),
        unit_size_tv=total_variation(generated_sizes, profile_unit_sizes(profile)),
        unit_size_tv_table_i=(
            total_variation(generated_sizes, table_i) if table_i is not None else None
        ),
        gesture_rate_per_min=len(lexemes) / minutes,
        profile_gesture_rate_per_min=profile.gesture_rate_per_min,
        lexeme_tv_other={
            other.speaker: total_variation(generated_lexemes, other.lexeme_frequency)
            for other in others
        },
        lexeme_shares=generated_lexemes,
        handedness_shares=generated_hands,
        profile_lexeme_shares=profile.lexeme_frequency,
        profile_handedness_shares=profile.handedness,
        height_tv=total_variation(heights, profile_heights)
        if heights and profile_heights
        else None,
        rest_pose_tv=total_variation(rests, profile_rests) if rests and profile_rests else None,
        rest_pose_shares=rests or None,
        profile_rest_pose_shares=profile_rests or None,
        rest_time_tv=total_variation(rest_times, profile_rest_times)
        if rest_times and profile_rest_times
        else None,
        rest_time_shares=rest_times or None,
        profile_rest_time_shares=profile_rest_times or None,
    )
