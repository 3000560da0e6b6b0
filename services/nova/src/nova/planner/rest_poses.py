"""Rest poses matched to the corpus's mix (beyond §5.2.4; the paper's rule stays the default).

§5.2.4 picks a unit's rest pose by the gap to the next unit: "if small, retract to 'clasped';
if medium distance retract to 'at side'; if far retract to 'in pockets'", with thresholds we
learn on the corpus's gaps (`nova.profile.statistics.retraction_thresholds`). Generated gaps
are not the corpus's: units closer than θ_unit merge (§5.2.3), so the short gaps on which a
speaker clasps hardly occur, and the last unit of every script has no next unit (we read that
as "far", in pockets). The mix of poses is then not the speaker's (jl: 4.5 % clasped against
20.9 % in the corpus).

`matched`: keep the rule's order (the shorter the gap, the nearer the pose to clasped; the last
unit counts as the farthest) but set the thresholds on the script's own gaps, at the quantiles
of the speaker's pose shares in the corpus. The U units of a script, ranked by gap, take
positions q_r = (r + u) / U, r = 0..U-1, with one offset u ~ U[0, 1) drawn from the seeded rng
(systematic sampling: each pose's expected share over scripts is exactly its corpus share,
whatever U); a unit takes clasped when q_r < share(clasped), at-side when q_r < share(clasped) +
share(at-side), else in pockets.

`matched_time`: the same order, but the shares are of rest *time*, not of units. An onlooker
sees time: a frame in a pose counts, not a unit, so a long gap weighs more than a short one.
Generated gaps are longer and fewer than the corpus's, and their lengths spread differently,
so the unit shares of `matched` give another mix of time in each pose (jl's build part: 12 % of
its units but 27 % of its rest time in the pockets, 21 % of its units but 6 % of its time
clasped). The target is each pose's share of the corpus's rest time between units (Σ of the
gaps after the units in that pose / Σ of all gaps; the last unit has no gap and no weight). The
units ranked by gap lay their gaps end to end on [0, G), G = Σ gaps; unit r covers [C_r, C_r +
g_r) and takes the pose of the point (C_r + u·g_r) / G, with one u ~ U[0, 1) from the seeded
rng. Each unit's point is uniform on its own stretch, so the expected time in each pose is
exactly its share of G (Σ_r |stretch_r ∩ band| = the band's length), whatever the gaps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Final

import numpy as np

from gesture_schemas.enums import RestPose
from gesture_schemas.profile import RetractionSample

POSE_ORDER: Final = (RestPose.CLASPED, RestPose.AT_SIDE, RestPose.IN_POCKETS)
"""§5.2.4's order of the poses by the gap they follow: small, medium, far."""


def pose_shares(samples: Sequence[RetractionSample]) -> dict[RestPose, float]:
    """Each pose's share of the corpus's retractions (every unit, the last one too).

    Without samples, the shares are equal (the profile says nothing about the speaker).
    """
    counts = {pose: 0 for pose in POSE_ORDER}
    for sample in samples:
        counts[sample.pose] += 1
    total = sum(counts.values())
    if total == 0:
        return {pose: 1.0 / len(POSE_ORDER) for pose in POSE_ORDER}
    return {pose: n / total for pose, n in counts.items()}


def rest_time_shares(samples: Sequence[RetractionSample]) -> dict[RestPose, float]:
    """Each pose's share of the corpus's rest time between units (`matched_time`).

    A retraction without a next unit (the corpus's last) has no gap and so no weight. Without
    any rest time, the unit shares (`pose_shares`).
    """
    times = dict.fromkeys(POSE_ORDER, 0.0)
    for sample in samples:
        if sample.gap_to_next_unit is not None:
            times[sample.pose] += float(sample.gap_to_next_unit)
    total = sum(times.values())
    if total <= 0.0:
        return pose_shares(samples)
    return {pose: t / total for pose, t in times.items()}


def time_matched_rest_poses(
    gaps_s: Sequence[float], shares: Mapping[RestPose, float], offset: float
) -> tuple[RestPose, ...]:
    """The rest pose of each unit so that the expected time in each pose is its share of the
    total gap (module docstring, `matched_time`).

    Args:
        gaps_s: (U,) rest in s after each unit (to the next unit's start; for the last unit,
            until the script ends), each >= 0. Equal gaps keep the units' order.
        shares: each pose's share of rest time, summing to 1.
        offset: u in [0, 1).
    Without any rest (all gaps 0) every unit weighs the same (`matched_rest_poses`).
    """
    if not 0.0 <= offset < 1.0:
        raise ValueError(f"offset must be in [0, 1), got {offset}")
    gaps = np.asarray(gaps_s, dtype=np.float64)  # (U,)
    if gaps.size and float(gaps.min()) < 0.0:
        raise ValueError(f"gaps must be >= 0, got {gaps.min()}")
    total = float(gaps.sum())
    if gaps.size == 0 or total <= 0.0:
        return matched_rest_poses(list(gaps_s), shares, offset)
    order = np.argsort(gaps, kind="stable")  # (U,) unit indices by gap
    before = np.concatenate([[0.0], np.cumsum(gaps[order])[:-1]])  # (U,) C_r in rank order
    point = np.empty(gaps.size)
    point[order] = (before + offset * gaps[order]) / total  # (U,) in [0, 1)
    bounds = np.cumsum([shares.get(pose, 0.0) for pose in POSE_ORDER])  # (3,)
    which = np.searchsorted(bounds[:-1], point, side="right")  # (U,) in 0..2
    return tuple(POSE_ORDER[int(k)] for k in which)


def matched_rest_poses(
    gaps_s: Sequence[float | None], shares: Mapping[RestPose, float], offset: float
) -> tuple[RestPose, ...]:
    """The rest pose of each unit (module docstring).

    Args:
        gaps_s: (U,) gap in s from each unit's end to the next unit's start; None for a unit
            with no next unit (ranked as the farthest). Equal gaps keep the units' order.
        shares: each pose's share, summing to 1.
        offset: u in [0, 1).
    """
    if not 0.0 <= offset < 1.0:
        raise ValueError(f"offset must be in [0, 1), got {offset}")
    count = len(gaps_s)
    if count == 0:
        return ()
    keys = np.array([math.inf if g is None else float(g) for g in gaps_s])
    order = np.argsort(keys, kind="stable")  # (U,) unit indices by gap
    rank = np.empty(count, dtype=np.int64)
    rank[order] = np.arange(count)
    position = (rank + offset) / count  # (U,) in [0, 1)
    bounds = np.cumsum([shares.get(pose, 0.0) for pose in POSE_ORDER])  # (3,)
    # The last bound is 1 up to rounding: anything at or above the second bound is in pockets.
    which = np.searchsorted(bounds[:-1], position, side="right")  # (U,) in 0..2
    return tuple(POSE_ORDER[int(k)] for k in which)
