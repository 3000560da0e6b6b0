"""Analytic two-bone arm IK with a swivel angle (paper §6.3.1 steps 2-3).

The wrist is placed on its target by the shoulder's ball joint and the elbow's flexion; the
remaining freedom, the rotation of the elbow about the shoulder-wrist axis (the swivel angle), is
set from the elbow inclination of Table III. Swivel 0 puts the elbow as low as it goes (with a
slight backward bias, so an arm pointing straight up or down still has a defined elbow), and
positive swivel raises it out, away from the body. Solved for the left arm (see `torso`).

A target out of reach (farther than the straight arm, or nearer than the elbow's flexion limit
allows) is moved onto the reachable shell along the shoulder-wrist line; the solution says so
in `clamped` and `reach_error_m` instead of returning NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray
from animator.rotations import decompose, hinge_chain, unit, wrap_near

REACH_MARGIN = 0.999
"""A fully straight arm is singular for the swivel; stop at 99.9 % of the arm's length."""

DOWN_W = np.array([0.0, 0.0, -1.0])
BACKWARD_W = np.array([-1.0, 0.0, 0.0])
BACKWARD_BIAS = 0.25
"""Weight of the backward direction in the swivel reference (keeps it defined for vertical arms)."""


@dataclass(frozen=True)
class ArmLengths:
    upper_m: float
    fore_m: float
    max_flexion_rad: float

    @classmethod
    def of(cls, skeleton: Skeleton) -> ArmLengths:
        upper = float(np.linalg.norm(skeleton.offsets_m[skeleton.joint_index("leftLowerArm")]))
        fore = float(np.linalg.norm(skeleton.offsets_m[skeleton.joint_index("leftHand")]))
        flex = skeleton.joints[skeleton.joint_index("leftLowerArm")].dofs[0]
        return cls(upper, fore, flex.upper_rad)

    @property
    def max_reach_m(self) -> float:
        return REACH_MARGIN * (self.upper_m + self.fore_m)

    @property
    def min_reach_m(self) -> float:
        # the wrist cannot come closer to the shoulder than the most flexed elbow allows
        a, b = self.upper_m, self.fore_m
        return float(np.sqrt(a * a + b * b - 2 * a * b * np.cos(np.pi - self.max_flexion_rad)))


@dataclass(frozen=True)
class ArmSolution:
    """N solved arms (left side)."""

    upper_arm_rotation_w: FloatArray
    """(N, 3, 3) world orientation of the upper arm (its local +Y runs along the bone)."""
    elbow_flexion_rad: FloatArray
    """(N,) flexion of the elbow."""
    elbow_position_w: FloatArray
    """(N, 3)."""
    wrist_position_w: FloatArray
    """(N, 3) where the wrist ends up (the target, or its clamp onto the reachable shell)."""
    clamped: NDArray[np.bool_]
    """(N,) True where the target was out of reach."""
    reach_error_m: FloatArray
    """(N,) distance from the requested target to the reached wrist."""


def solve_arm(
    lengths: ArmLengths,
    shoulder_w: FloatArray,
    target_w: FloatArray,
    swivel_rad: FloatArray,
) -> ArmSolution:
    """Place the wrist on the target. shoulder_w, target_w: (N, 3); swivel_rad: (N,)."""
    l1, l2 = lengths.upper_m, lengths.fore_m
    v = target_w - shoulder_w
    d_req = np.linalg.norm(v, axis=-1)
    degenerate = d_req < 1e-9
    n = np.where(
        degenerate[:, None], np.array([1.0, 0.0, 0.0]), v / np.maximum(d_req, 1e-9)[:, None]
    )
    d = np.clip(d_req, lengths.min_reach_m, lengths.max_reach_m)
    clamped = (d_req < lengths.min_reach_m - 1e-9) | (d_req > lengths.max_reach_m + 1e-9)
    wrist = shoulder_w + n * d[:, None]

    cos_elbow = np.clip((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0, 1.0)
    flexion = np.pi - np.arccos(cos_elbow)
    cos_beta = np.clip((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d), -1.0, 1.0)
    sin_beta = np.sqrt(1.0 - cos_beta * cos_beta)

    ref = DOWN_W + BACKWARD_BIAS * BACKWARD_W
    u = ref - np.einsum("ij,j->i", n, ref)[:, None] * n
    # `ref` is parallel to n only for an arm pointing exactly along it; fall back to +Z then
    small = np.linalg.norm(u, axis=-1) < 1e-6
    if np.any(small):
        alt = np.array([0.0, 0.0, 1.0])
        u[small] = alt - np.einsum("ij,j->i", n[small], alt)[:, None] * n[small]
    u = unit(u)
    c = np.cross(n, u)
    e = np.cos(swivel_rad)[:, None] * u + np.sin(swivel_rad)[:, None] * c
    elbow = shoulder_w + l1 * (cos_beta[:, None] * n + sin_beta[:, None] * e)
    bone = (elbow - shoulder_w) / l1
    # flexion axis (local -Z of the upper arm): rotating the bone about e x n by +flexion
    # carries it onto the forearm
    flex_axis = np.cross(e, n)
    z_axis = -flex_axis
    x_axis = np.cross(bone, z_axis)
    rotation = np.stack((x_axis, bone, z_axis), axis=-1)
    return ArmSolution(
        upper_arm_rotation_w=rotation,
        elbow_flexion_rad=flexion,
        elbow_position_w=elbow,
        wrist_position_w=wrist,
        clamped=clamped,
        reach_error_m=np.linalg.norm(wrist - target_w, axis=-1),
    )


SWIVEL_SEARCH_STEP_RAD = float(np.radians(15.0))
"""Step of the search for a swivel angle whose shoulder angles lie within the joint limits."""
SWIVEL_SEARCH_STEPS = 6
"""Steps tried on each side of the preferred swivel (up to ±90°)."""


@dataclass(frozen=True)
class LimitedArmSolution:
    """An arm solution whose shoulder and elbow angles respect the joint limits."""

    solution: ArmSolution
    upper_arm_angles_rad: FloatArray
    """(N, 3) the shoulder ball joint as its three hinge angles (skeleton order)."""
    upper_arm_local: FloatArray
    """(N, 3, 3) the shoulder's rotation relative to the collar joint."""
    swivel_rad: FloatArray
    """(N,) the swivel angle used (the preferred one unless it broke a limit)."""
    limited: NDArray[np.bool_]
    """(N,) True where no swivel kept the shoulder within its limits and angles were clamped."""


@dataclass(frozen=True)
class ArmCandidates:
    """K swivel candidates for each of N arms, flattened request-major (row = n * K + k)."""

    count: int
    """K, candidates per request."""
    swivel_offset_rad: FloatArray
    """(K,) offset of each candidate from the preferred swivel (0 first)."""
    trial: ArmSolution
    """(N * K) solutions."""
    local: FloatArray
    """(N * K, 3, 3) shoulder rotation relative to the collar."""
    angles: FloatArray
    """(N * K, 3) shoulder hinge angles, wrapped toward the middle of their ranges."""
    violation_rad: FloatArray
    """(N, K) total amount by which the shoulder angles leave their limits."""


def arm_candidates(
    lengths: ArmLengths,
    shoulder_w: FloatArray,
    collar_rotation_w: FloatArray,
    target_w: FloatArray,
    swivel_rad: FloatArray,
    upper_arm_axes: FloatArray,
    upper_arm_limits_rad: FloatArray,
) -> ArmCandidates:
    """Solve every arm at its preferred swivel and at ±k steps around it (see `solve_arm`).

    shoulder_w, target_w: (N, 3); collar_rotation_w: (N, 3, 3); swivel_rad: (N,);
    upper_arm_axes: (3, 3); upper_arm_limits_rad: (3, 2).
    """
    n = target_w.shape[0]
    steps = np.arange(1, SWIVEL_SEARCH_STEPS + 1)
    offsets = (
        np.concatenate(([0.0], np.stack((steps, -steps), -1).ravel())) * SWIVEL_SEARCH_STEP_RAD
    )
    k = offsets.shape[0]
    swivels = (swivel_rad[:, None] + offsets[None, :]).ravel()
    rep = np.repeat(np.arange(n), k)
    trial = solve_arm(lengths, shoulder_w[rep], target_w[rep], swivels)
    local = np.swapaxes(collar_rotation_w[rep], -1, -2) @ trial.upper_arm_rotation_w
    lo, hi = upper_arm_limits_rad[:, 0], upper_arm_limits_rad[:, 1]
    angles = wrap_near(decompose(local, upper_arm_axes), 0.5 * (lo + hi))
    violation = np.sum(np.maximum(lo - angles, 0.0) + np.maximum(angles - hi, 0.0), axis=-1)
    return ArmCandidates(k, offsets, trial, local, angles, violation.reshape(n, k))


def select_candidates(
    lengths: ArmLengths,
    candidates: ArmCandidates,
    pick: NDArray[np.int64],
    shoulder_w: FloatArray,
    collar_rotation_w: FloatArray,
    target_w: FloatArray,
    swivel_rad: FloatArray,
    upper_arm_axes: FloatArray,
    upper_arm_limits_rad: FloatArray,
) -> LimitedArmSolution:
    """The chosen candidate of each arm; an infeasible choice has its angles clamped."""
    n = pick.shape[0]
    k = candidates.count
    rows = np.arange(n) * k + pick
    trial = candidates.trial
    lo, hi = upper_arm_limits_rad[:, 0], upper_arm_limits_rad[:, 1]
    limited = candidates.violation_rad[np.arange(n), pick] > 1e-9
    chosen = candidates.angles[rows]
    chosen_local = candidates.local[rows]
    rotation_w = trial.upper_arm_rotation_w[rows]
    wrist = trial.wrist_position_w[rows]
    elbow = trial.elbow_position_w[rows]
    flexion = trial.elbow_flexion_rad[rows]
    if np.any(limited):
        chosen[limited] = np.clip(chosen[limited], lo, hi)
        chosen_local[limited] = hinge_chain(upper_arm_axes, chosen[limited])
        rotation_w[limited] = collar_rotation_w[limited] @ chosen_local[limited]
        # the forearm keeps its flexion in the clamped upper arm's frame
        bone = rotation_w[limited][:, :, 1]
        flex_axis = -rotation_w[limited][:, :, 2]
        f = flexion[limited][:, None]
        fore = np.cos(f) * bone + np.sin(f) * np.cross(flex_axis, bone)
        elbow[limited] = shoulder_w[limited] + lengths.upper_m * bone
        wrist[limited] = elbow[limited] + lengths.fore_m * fore
    solution = ArmSolution(
        upper_arm_rotation_w=rotation_w,
        elbow_flexion_rad=flexion,
        elbow_position_w=elbow,
        wrist_position_w=wrist,
        clamped=trial.clamped[rows] | limited,
        reach_error_m=np.linalg.norm(wrist - target_w, axis=-1),
    )
    return LimitedArmSolution(
        solution, chosen, chosen_local, swivel_rad + candidates.swivel_offset_rad[pick], limited
    )


def solve_arm_within_limits(
    lengths: ArmLengths,
    shoulder_w: FloatArray,
    collar_rotation_w: FloatArray,
    target_w: FloatArray,
    swivel_rad: FloatArray,
    upper_arm_axes: FloatArray,
    upper_arm_limits_rad: FloatArray,
) -> LimitedArmSolution:
    """`solve_arm`, searching the swivel nearest the preferred one that keeps the shoulder's
    hinge angles within limits; where none does, the least violating one is clamped (and the
    wrist then misses its target: see `reach_error_m` and `limited`)."""
    cands = arm_candidates(
        lengths,
        shoulder_w,
        collar_rotation_w,
        target_w,
        swivel_rad,
        upper_arm_axes,
        upper_arm_limits_rad,
    )
    feasible = cands.violation_rad <= 1e-9
    pick = np.where(
        feasible.any(axis=1), np.argmax(feasible, axis=1), np.argmin(cands.violation_rad, axis=1)
    )
    return select_candidates(
        lengths,
        cands,
        pick,
        shoulder_w,
        collar_rotation_w,
        target_w,
        swivel_rad,
        upper_arm_axes,
        upper_arm_limits_rad,
    )
