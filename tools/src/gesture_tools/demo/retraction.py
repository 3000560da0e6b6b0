"""The rest pose a unit retracts to (§5.2.4): "if [the temporal distance to the following
g-unit is] small, retract to 'clasped'; if medium distance retract to 'at side'; if far retract
to 'in pockets'". In the generated corpus a share ``rule_following`` of the units obey the rule
and the others take one of the other two poses at random, as a human would not be perfectly
regular; the profile builder can then recover the thresholds from the data."""

from __future__ import annotations

import numpy as np

from gesture_schemas.enums import RestPose
from gesture_tools.demo.spec import RetractionRule


def rule_pose(gap_s: float, rule: RetractionRule) -> RestPose:
    """The pose §5.2.4's rule gives for a gap of ``gap_s`` seconds to the next unit."""
    if gap_s < rule.clasped_below_s:
        return RestPose.CLASPED
    if gap_s > rule.in_pockets_above_s:
        return RestPose.IN_POCKETS
    return RestPose.AT_SIDE


def draw_retraction_pose(gap_s: float, rule: RetractionRule, rng: np.random.Generator) -> RestPose:
    """:func:`rule_pose`, or with probability ``1 - rule_following`` one of the other poses."""
    pose = rule_pose(gap_s, rule)
    if rng.random() < rule.rule_following:
        return pose
    others = [p for p in RestPose if p is not pose]
    return others[int(rng.integers(len(others)))]
