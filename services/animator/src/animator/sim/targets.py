"""What the controller tracks: desired DOF angles per track, tension and hand relaxation.

`ControlTargets` is the simulator's view of the planner's `MotionTracks` (§6.1: every DOF has a
main track and offset layers; non-DOF tracks such as tension control real-time processes),
sampled at the control instants. Besides the adapter for the planner (`animator.sim.dynamic`),
this module builds targets from minimum-jerk hinge trajectories, which the gain tuning's
prototypical movements and the tests use.

Arrays: N control instants, D hinge DOFs in skeleton order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.character.skeleton import load_skeleton
from animator.motion.sampled import Marker
from animator.quaternion import FloatArray
from animator.sim.errors import TrackShapeError


@dataclass(frozen=True)
class ControlTargets:
    """Desired state at each control instant."""

    times_s: FloatArray = field(repr=False)
    """(N,) seconds, increasing."""
    main_rad: FloatArray = field(repr=False)
    """(N, D) desired angles of the main tracks."""
    offset_rad: FloatArray = field(repr=False)
    """(N, D) summed offset layers; the desired angle is main + offset (§6.1)."""
    tension_scale: FloatArray = field(repr=False)
    """(N, D) factor on the gain table's medium-tension kp (1 = medium)."""
    relaxed: FloatArray = field(repr=False)
    """(N, D) 0 = under normal control, 1 = fully relaxed (§6.6: hands in retractions; arms
    in retractions and rests). Only the DOFs of the spec's relaxed groups relax."""
    root_position_w: FloatArray = field(repr=False)
    """(N, 3) the kinematic root position (the simulated root is free; used for gravity and
    the initial state)."""
    root_quat: FloatArray = field(repr=False)
    """(N, 4) the kinematic root orientation."""
    markers: tuple[Marker, ...] = ()

    def __post_init__(self) -> None:
        n = self.times_s.shape[0]
        d = self.main_rad.shape[-1] if self.main_rad.ndim == 2 else -1
        shapes = {
            "times_s": (self.times_s.shape, (n,)),
            "main_rad": (self.main_rad.shape, (n, d)),
            "offset_rad": (self.offset_rad.shape, (n, d)),
            "tension_scale": (self.tension_scale.shape, (n, d)),
            "relaxed": (self.relaxed.shape, (n, d)),
            "root_position_w": (self.root_position_w.shape, (n, 3)),
            "root_quat": (self.root_quat.shape, (n, 4)),
        }
        for name, (got, want) in shapes.items():
            if got != want:
                raise TrackShapeError(f"control targets: {name} has shape {got}, expected {want}")
        for name in shapes:
            if not np.all(np.isfinite(getattr(self, name))):
                raise TrackShapeError(f"control targets: {name} contains NaN or infinite values")
        if n < 1 or np.any(np.diff(self.times_s) <= 0):
            raise TrackShapeError("control targets: times_s must be non-empty and increasing")
        if np.any(self.tension_scale <= 0):
            raise TrackShapeError("control targets: tension_scale must be > 0")
        if np.any((self.relaxed < 0) | (self.relaxed > 1)):
            raise TrackShapeError("control targets: relaxed must lie in [0, 1]")

    @property
    def desired_rad(self) -> FloatArray:
        """(N, D) main + offset."""
        return np.asarray(self.main_rad + self.offset_rad, dtype=np.float64)


def minimum_jerk(progress: FloatArray) -> FloatArray:
    """The minimum-jerk blend 10s³ − 15s⁴ + 6s⁵ of progress s clipped to [0, 1] (any shape)."""
    s = np.clip(progress, 0.0, 1.0)
    return np.asarray(s**3 * (10.0 - 15.0 * s + 6.0 * s * s), dtype=np.float64)


@dataclass(frozen=True)
class Move:
    """A minimum-jerk transition of some DOFs to new angles between two times."""

    start_s: float
    end_s: float
    angles_rad: dict[int, float]
    """DOF index (skeleton order) -> target angle."""


def minimum_jerk_targets(
    times_s: FloatArray,
    initial_rad: FloatArray,
    moves: Sequence[Move],
    *,
    tension_scale: float | FloatArray = 1.0,
    relaxed_spans_s: Sequence[tuple[float, float]] = (),
    relax_blend_s: float = 0.25,
    relaxed_dofs: NDArray[np.bool_] | None = None,
    root_position_w: FloatArray | None = None,
    offset_rad: FloatArray | None = None,
) -> ControlTargets:
    """Targets that start at `initial_rad` (D,) and move by minimum-jerk transitions.

    Moves of one DOF must not overlap in time. `offset_rad` (N, D) optionally adds an offset
    layer. During `relaxed_spans_s` the DOFs of `relaxed_dofs` (D,) relax (default: none).
    The root stays upright at `root_position_w` (default: the skeleton's rest position).
    """
    times = np.asarray(times_s, dtype=np.float64)
    n = times.shape[0]
    main = np.broadcast_to(np.asarray(initial_rad, dtype=np.float64), (n, initial_rad.shape[0]))
    main = main.copy()
    current = np.array(initial_rad, dtype=np.float64)
    for move in sorted(moves, key=lambda m: m.start_s):
        blend = minimum_jerk((times - move.start_s) / max(move.end_s - move.start_s, 1e-9))
        for dof, angle in move.angles_rad.items():
            start = current[dof]
            after = times >= move.start_s
            main[after, dof] = start + (angle - start) * blend[after]
            current[dof] = angle
    relaxed = np.zeros(n)
    for start, end in relaxed_spans_s:
        rise = np.clip((times - start) / relax_blend_s, 0.0, 1.0)
        fall = np.clip((end - times) / relax_blend_s, 0.0, 1.0)
        relaxed = np.maximum(relaxed, np.minimum(rise, fall))
    mask = np.zeros(main.shape[1], dtype=bool) if relaxed_dofs is None else relaxed_dofs
    root = load_skeleton().rest_positions_w[0] if root_position_w is None else root_position_w
    return ControlTargets(
        times_s=times,
        main_rad=main,
        offset_rad=np.zeros_like(main) if offset_rad is None else offset_rad,
        tension_scale=np.broadcast_to(
            np.asarray(tension_scale, dtype=np.float64), main.shape
        ).copy(),
        relaxed=relaxed[:, None] * mask[None, :],
        root_position_w=np.broadcast_to(root, (n, 3)).copy(),
        root_quat=np.broadcast_to(quat.IDENTITY, (n, 4)).copy(),
    )
