"""Errors of the physically simulated realization (paper §6.6).

The hierarchy::

    SimulationError (service_common.DomainError)    any failure of the MuJoCo realization
    ├── DynamicSimulationError            422  the simulation diverged (NaN, MuJoCo's bad-qacc
    │                                          reset, runaway velocity): `time_s`, `joint`
    ├── ClipTooLongError                  413  the script is longer than the dynamic-clip limit
    ├── GainTableError                    500  a shipped gain table is missing or malformed
    └── TrackShapeError                   500  control targets of the wrong shape or not finite

They carry no HTTP status: the animator's API layer maps them onto RFC 9457 problems with the
statuses shown (`animator.api.problem_map`), so the core stays free of HTTP.
"""

from __future__ import annotations

from typing import Any

from service_common.domain_errors import DomainError


class SimulationError(DomainError):
    """Root of the simulation errors."""


class DynamicSimulationError(SimulationError):
    """The MuJoCo simulation diverged: physics never fails silently (DESIGN.md §5).

    `time_s` is the simulated time at which the divergence was detected (seconds from the start
    of the clip), `joint` the skeleton joint (or DOF, `joint.dof`) where it showed first.
    """

    def __init__(self, time_s: float, joint: str, detail: str, **extensions: Any) -> None:
        super().__init__(
            f"The dynamic simulation diverged at t = {time_s:.3f} s near joint {joint!r}: "
            f"{detail}. The kinematic mode (mode 'kinematic') realizes the same script without "
            "physics.",
            time_s=round(float(time_s), 6),
            joint=joint,
            **extensions,
        )
        self.time_s = float(time_s)
        self.joint = joint
        self.reason = detail


class ClipTooLongError(SimulationError):
    """The script lasts longer than `limit_s`, the longest clip simulated in MuJoCo."""

    def __init__(self, duration_s: float, limit_s: float) -> None:
        super().__init__(
            f"The script lasts {duration_s:.3f} s but dynamic clips are limited to "
            f"{limit_s:g} s (setting max_dynamic_clip_s); split the script or use mode "
            "'kinematic'.",
            duration_s=float(duration_s),
            limit_s=float(limit_s),
        )
        self.duration_s = float(duration_s)
        self.limit_s = float(limit_s)


class GainTableError(SimulationError):
    """A gain table (data/gains/*.json) is missing, malformed or does not fit the skeleton."""


class TrackShapeError(SimulationError):
    """Control targets handed to the simulator have the wrong shape or are not finite."""
