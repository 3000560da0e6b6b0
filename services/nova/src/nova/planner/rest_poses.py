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
