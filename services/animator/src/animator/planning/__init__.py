"""Animation planning (paper §6.2-6.6): from a GestureScript to keyed motion tracks.

Public entry points: `plan_tracks` (keyed tracks, with §6.6's `TimingAdjust` for the dynamic
path), `realize_kinematic` (plan + sample).
"""

from animator.planning.errors import (
    ContradictoryTimingError,
    HandshapeUnavailableError,
    LexemeNotAnimatedError,
    ScriptRealizationError,
)
from animator.planning.planner import plan_tracks
from animator.planning.realize import realize_kinematic
from animator.planning.timing_adjust import DYNAMIC_TIMING, KINEMATIC_TIMING, TimingAdjust

__all__ = [
    "DYNAMIC_TIMING",
    "KINEMATIC_TIMING",
    "ContradictoryTimingError",
    "HandshapeUnavailableError",
    "LexemeNotAnimatedError",
    "ScriptRealizationError",
    "TimingAdjust",
    "plan_tracks",
    "realize_kinematic",
]
