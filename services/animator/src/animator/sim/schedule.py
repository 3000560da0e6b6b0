"""From control targets to actuator commands: gravity, tension, Table IX, relaxed hands (§6.6).

For every control instant and DOF:

1. tension T = kp_table · tension_scale, and k_d = kd_table · √tension_scale (the damping
   ratio stays the tuned one when the lexicon's tension changes the stiffness);
2. where the targets relax a DOF (hands in retractions, arms in retractions and rests), its
   tension, damping ratio and gravity compensation blend toward the spec's relaxed values
   (`animator.sim.relaxation`): gravity shapes the relaxed hand (Table X: "Gravity will vary the
   relaxed hand-shape based on the orientation of the palm") and swings the relaxed arm;
3. the holding torques of the main-track pose and of the summed pose (`animator.sim.gravity`);
4. Table IX gains per track, summed, then rewritten as the position actuator's kp = T and
   set point θ_eq (`animator.sim.control`). The sum of Table IX's main and offset gains is
   C(θ_main + θ_offset); the simulator evaluates that sum directly and `track_gains` gives
   the per-track split for inspection.

Everything is vectorized over the N control instants.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Final

import numpy as np

from animator.quaternion import FloatArray
from animator.sim.control import TrackGains, compensating_gains, equilibrium_rad, table_ix_gains
from animator.sim.errors import TrackShapeError
from animator.sim.gain_table import GainTable
from animator.sim.gravity import holding_torques
from animator.sim.model import SimModel
from animator.sim.relaxation import relaxed_gains
from animator.sim.targets import ControlTargets

GRAVITY_SAMPLE_PERIOD_S: Final = 0.05
"""Holding torques are evaluated every 50 ms of the targets and interpolated linearly between.
The paper evaluates them only at the start and end of each transition (§6.6); 20 Hz is finer
than any gesture phase and keeps a 58 s clip's gravity pass at ~20 ms."""


@dataclass(frozen=True)
class ControlSchedule:
    """Actuator commands, constant over each control interval. Arrays (N, D), skeleton order."""

    steps_per_control: int
    setpoint_rad: FloatArray = field(repr=False)
    stiffness_nm: FloatArray = field(repr=False)
    damping_nms: FloatArray = field(repr=False)

    def __post_init__(self) -> None:
        if self.steps_per_control < 1:
            raise TrackShapeError("steps_per_control must be >= 1")
        shape = self.setpoint_rad.shape
        if self.stiffness_nm.shape != shape or self.damping_nms.shape != shape:
            raise TrackShapeError(
                f"schedule arrays differ in shape: setpoint {shape}, stiffness "
                f"{self.stiffness_nm.shape}, damping {self.damping_nms.shape}"
            )
        for name in ("setpoint_rad", "stiffness_nm", "damping_nms"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise TrackShapeError(f"control schedule: {name} contains NaN or infinite values")

    @property
    def control_count(self) -> int:
        return int(self.setpoint_rad.shape[0])


def build_schedule(
    model: SimModel, table: GainTable, targets: ControlTargets, steps_per_control: int
) -> ControlSchedule:
    """The actuator commands that track `targets` (one row per control interval)."""
    limits = model.skeleton.dof_limits_rad
    set_low, set_high = limits[:, 0], limits[:, 1]
    desired = targets.desired_rad
    scale, damping, hold = relaxed_gains(model.skeleton, table.spec).apply(
        targets.relaxed,
        targets.tension_scale,
        np.broadcast_to(table.damping_nms, desired.shape),
        _sampled_holding_torques(model, targets, desired),
    )
    tension = table.stiffness_nm * scale
    # Table IX's main and offset gains sum to C(θ_main + θ_offset) exactly (the main track's
    # gravity cancels in the sum; `track_gains` gives the split), and the sum is what drives
    # the DOF, so the simulator evaluates C once, on the summed angle.
    gains = compensating_gains(desired, tension, hold, set_low, set_high)
    return ControlSchedule(
        steps_per_control=steps_per_control,
        setpoint_rad=equilibrium_rad(gains, set_low, set_high),
        stiffness_nm=gains.tension,
        damping_nms=np.asarray(damping, dtype=np.float64),
    )


def _sampled_holding_torques(
    model: SimModel, targets: ControlTargets, angles_rad: FloatArray
) -> FloatArray:
    """(N, D) holding torques at every `GRAVITY_SAMPLE_PERIOD_S`, linear in between."""
    times = targets.times_s
    n = times.shape[0]
    if n < 3:
        return holding_torques(model, angles_rad, targets.root_position_w, targets.root_quat)
    step = max(1, round(GRAVITY_SAMPLE_PERIOD_S / float(np.median(np.diff(times)))))
    picks = np.unique(np.append(np.arange(0, n, step), n - 1))
    sampled = holding_torques(
        model, angles_rad[picks], targets.root_position_w[picks], targets.root_quat[picks]
    )
    if picks.size == n:
        return sampled
    # linear interpolation along time for every DOF at once
    right = np.clip(np.searchsorted(times[picks], times, side="right"), 1, picks.size - 1)
    t0, t1 = times[picks[right - 1]], times[picks[right]]
    w = ((times - t0) / (t1 - t0))[:, None]
    return np.asarray((1.0 - w) * sampled[right - 1] + w * sampled[right], dtype=np.float64)


def track_gains(model: SimModel, table: GainTable, targets: ControlTargets) -> TrackGains:
    """Table IX's main- and offset-track gains (medium tension scaled, no hand relaxation);
    `build_schedule` drives the DOFs with their sum."""
    limits = model.skeleton.dof_limits_rad
    tension = table.stiffness_nm * targets.tension_scale
    hold_main = holding_torques(model, targets.main_rad, targets.root_position_w, targets.root_quat)
    hold_full = holding_torques(
        model, targets.desired_rad, targets.root_position_w, targets.root_quat
    )
    return table_ix_gains(targets.main_rad, targets.offset_rad, tension, hold_main, hold_full,
                          limits[:, 0], limits[:, 1])  # fmt: skip
