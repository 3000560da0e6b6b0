"""Whether a PD-driven arm covers a phase's distance in its time (§6.6's shortening, where needed).

§6.6: "if the kinematic trajectories are used as the basis of the PD-control, the extent of the
movement will be reduced in many cases as the movement will not have time to reach the desired
end-point before the control trajectory changes direction"; the paper's remedy is to shorten
strokes and preparations (d_s = min(d_s, max(.15, d_s − .3)), d_p = min(d_p, max(.1, d_p − .15)),
`animator.planning.timing_adjust`) and to let the motion catch up in the pause. The paper shortens
every phase; the dynamic mode's measured-lag compensation shortens only the preparations that
the arm cannot complete: those whose wrist would still be more than `REACH_TOLERANCE_M` short of
the pose at the phase's scripted end (the stroke then starts from its pose; strokes keep their
durations, `animator.planning.timing_adjust.TimingAdjust.reach`).

The arm is modelled as one second-order DOF (the shoulder and elbow of the gain table:
natural frequency ω = √(k_p / I) and damping ratio ζ at the phase's tension) following the
phase's ease-in-out (minimum-jerk) set point (led by `lead_s`, if given); the wrist's miss
is the phase's wrist distance times the fraction of the movement the DOF has not yet covered
at the scripted end. The model is linear, so the fraction depends on the duration only and the miss
grows with the distance: a far preparation in little time at a low tension is shortened, a
near one is not.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Final

import numpy as np

REACH_TOLERANCE_M: Final = 0.03
"""A phase whose wrist would end farther than this from its pose counts as not reaching it
(beyond the paper: §6.6 shortens every phase). 3 cm is about a third of the smallest spatial
bucket step of Table III and what the wrist-speed detector sees as still moving."""
REACH_STEP_S: Final = 0.001
"""Integration step of the one-DOF model."""


@lru_cache(maxsize=4096)
def _unreached_fraction(duration_s: float, omega_rad_s: float, zeta: float, lead_s: float) -> float:
    """max(0, 1 − x(d)) for x'' = ω²(r − x) − 2ζω x', r the minimum-jerk ramp 0→1 over
    [−lead, d − lead] (the set point led by `lead_s`), from rest at 0; semi-implicit Euler.
    A DOF that has passed its pose at d (overshoot) has reached it."""
    x = v = 0.0
    steps = max(1, round((duration_s + lead_s) / REACH_STEP_S))
    dt = (duration_s + lead_s) / steps
    w2, c = omega_rad_s * omega_rad_s, 2.0 * zeta * omega_rad_s
    for k in range(1, steps + 1):
        s = min(1.0, k * dt / duration_s)
        r = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
        v += dt * (w2 * (r - x) - c * v)
        x += dt * v
    return max(0.0, 1.0 - x)


@dataclass(frozen=True)
class PhaseReach:
    """The arm's response at the working tension, and how the compensation leads it."""

    natural_frequency_rad_s: float
    damping_ratio: float
    lead_s: float
    """How early the set point moves (the compensation's lead of the arm)."""
    tolerance_m: float = REACH_TOLERANCE_M

    def __post_init__(self) -> None:
        if not (self.natural_frequency_rad_s > 0 and self.damping_ratio > 0):
            raise ValueError("natural frequency and damping ratio must be positive")
        if not 0.0 <= self.lead_s <= 1.0:
            raise ValueError(f"lead_s must lie in [0, 1] s, got {self.lead_s}")

    def miss_m(self, duration_s: float, distance_m: float, tension_scale: float = 1.0) -> float:
        """How far the wrist is still short of the phase's pose at its scripted end, metres.

        `tension_scale` is the phase's tension over the working tension (a stroke at the
        lexicon's level): ω grows with its square root, ζ stays (as in the gain schedule)."""
        if duration_s <= 0.0 or distance_m <= 0.0:
            return 0.0
        omega = self.natural_frequency_rad_s * float(np.sqrt(tension_scale))
        fraction = _unreached_fraction(
            round(duration_s, 3), round(omega, 3), round(self.damping_ratio, 3), self.lead_s
        )
        return distance_m * fraction

    def reaches(self, duration_s: float, distance_m: float, tension_scale: float = 1.0) -> bool:
        """Whether the phase ends within `tolerance_m` of its pose."""
        return self.miss_m(duration_s, distance_m, tension_scale) <= self.tolerance_m
