"""The dynamic-timing compensation of §6.6, applied by the planner when the MuJoCo path asks.

Kinematic playback (the default) leaves everything off. The dynamic path uses `DYNAMIC_TIMING`:
all poses start 0.12 s earlier; strokes and preps are shortened with pauses inserted after them
so the lagging simulation can catch up; progressives widen their angular span instead.
`lag_matched_timing` (beyond the paper, the MuJoCo path's default) leads poses by the joints'
measured PD lag instead and keeps the scripted durations.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

from animator.planning.phase_reach import PhaseReach

DYNAMIC_POSE_LEAD_S: Final = 0.12
"""§6.6: "we moved the start time of all poses earlier in dynamic simulation ... -0.12 s"."""

STROKE_MIN_S: Final = 0.15
STROKE_CUT_S: Final = 0.3
"""§6.6: d_s = min(d_s, max(.15, d_s - .3))."""

PREP_MIN_S: Final = 0.1
PREP_CUT_S: Final = 0.15
"""§6.6: d_p = min(d_p, max(.1, d - .15)), "a shorter offset being used for preparations"."""

DYNAMIC_PROGRESSIVE_SPAN_GAIN: Final = 1.6
"""§6.6: "multiplying the angular span of the movement α by a factor of 1.6"."""


@dataclass(frozen=True)
class TimingAdjust:
    """Timing compensation for physically simulated playback (§6.6); all off by default."""

    pose_lead_s: float = 0.0
    """Every key moves this much earlier (markers keep the script's times)."""
    shorten_phases: bool = False
    """Shorten strokes and preps by the §6.6 rules and insert the freed time as a pause."""
    progressive_span_gain: float = 1.0
    """Multiplies the progressive's α (eq. 8)."""
    limit_after_stroke_velocity: bool = True
    """Keep §6.5's average-velocity limits on after-strokes ("unnecessary in the dynamic case")."""
    prep_rule_uses_stroke_duration: bool = False
    """The paper prints the prep rule as max(.1, d_s - .15) with the *stroke's* d_s; the text
    around it ("a shorter offset being used for preparations as they normally have shorter base
    durations") reads as the prep's own duration, our default. True follows the print."""
    reach: PhaseReach | None = None
    """Where `shorten_phases` is off: shorten by §6.6's prep rule only the preparations this
    arm model cannot complete in their time (`animator.planning.phase_reach`), so that the
    stroke starts from its pose; strokes keep their durations (a shortened stroke ends early
    by the cut once a lead already times it). None: never."""

    def __post_init__(self) -> None:
        if not 0.0 <= self.pose_lead_s <= 1.0:
            raise ValueError(f"pose_lead_s must lie in [0, 1] s, got {self.pose_lead_s}")
        if not 0.1 <= self.progressive_span_gain <= 5.0:
            raise ValueError(
                f"progressive_span_gain must lie in [0.1, 5], got {self.progressive_span_gain}"
            )

    def stroke_duration(self, d_s: float) -> float:
        """Shortened stroke duration (the stroke then pauses until its scripted end)."""
        if not self.shorten_phases:
            return d_s
        return min(d_s, max(STROKE_MIN_S, d_s - STROKE_CUT_S))

    def prep_duration(self, d_p: float, d_s: float, distance_m: float | None = None) -> float:
        """Shortened prep duration; d_s is the following stroke's (unshortened) duration,
        `distance_m` the wrist's travel in the prep (for the `reach` test)."""
        unreachable = (
            self.reach is not None
            and distance_m is not None
            and not self.reach.reaches(d_p, distance_m)
        )
        if not (self.shorten_phases or unreachable):
            return d_p
        basis = d_s if self.prep_rule_uses_stroke_duration else d_p
        return min(d_p, max(PREP_MIN_S, basis - PREP_CUT_S))


KINEMATIC_TIMING: Final = TimingAdjust()
DYNAMIC_TIMING: Final = TimingAdjust(
    pose_lead_s=DYNAMIC_POSE_LEAD_S,
    shorten_phases=True,
    progressive_span_gain=DYNAMIC_PROGRESSIVE_SPAN_GAIN,
    limit_after_stroke_velocity=False,
)
"""§6.6's compensation as printed (0.12 s lead, shortened phases, ×1.6 progressive span)."""

PAPER_DYNAMIC_TIMING: Final = DYNAMIC_TIMING
"""The paper's compensation under the name the MuJoCo realization's `compensation="paper"` uses."""


def lag_matched_timing(tracking_lag_s: float, reach: PhaseReach | None = None) -> TimingAdjust:
    """Compensation for PD joints that lag their set point by `tracking_lag_s` (beyond §6.6).

    A DOF with stiffness k_p and damping k_d following a set point that moves at a steady speed
    trails it by k_d / k_p seconds (= 2ζ/ω₀); the paper's 0.12 s lead is that lag for soft
    joints (ω₀ ≈ 12 rad/s, ζ ≈ 0.7). Poses start that much earlier. With stiff enough joints
    the extent of a movement is no longer lost (a second-order system with ω₀ ≈ 24 rad/s passes
    gesture-rate motion at full amplitude), so strokes and preps keep their scripted durations
    and progressives their span: shortening them would make strokes end early instead —
    except for the preparations that `reach` says the arm cannot complete in their time: those
    are shortened by §6.6's rule, so that the stroke starts from its pose.
    """
    return TimingAdjust(
        pose_lead_s=tracking_lag_s,
        shorten_phases=False,
        progressive_span_gain=1.0,
        limit_after_stroke_velocity=False,
        reach=reach,
    )
