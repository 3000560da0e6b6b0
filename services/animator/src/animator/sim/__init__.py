"""Physically simulated realization in MuJoCo (paper §6.6): `mode: "dynamic"`.

Modules, one idea each: `mjcf` (the character as MJCF), `model` (compiled model and index
maps), `control` (eq. 10, C and Table IX), `gravity` (holding torques), `gains` (gain tables and
inertia weighting), `targets` and `schedule` (what the actuators track), `simulate` (stepping
and guards), `dynamic` (the realizer), `errors`. The overshoot sampling procedure that computes
the gain tables, the benchmark and the motion-quality report are tooling, in `gesture_tools`
(`sim.tuning`, `bench_support.dynamic`, `sim.report`).
"""

from animator.sim.dynamic import realize_dynamic
from animator.sim.errors import (
    ClipTooLongError,
    DynamicSimulationError,
    GainTableError,
    SimulationError,
    TrackShapeError,
)

__all__ = [
    "ClipTooLongError",
    "DynamicSimulationError",
    "GainTableError",
    "SimulationError",
    "TrackShapeError",
    "realize_dynamic",
]
