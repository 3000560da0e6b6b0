"""One arm's pose at a key, for a batch of keys (paper §6.3.1, steps 1-4).

(1) the spine and collar posture is given (default + lexicon variant + automatic collar
offset); (2) the wrist is placed on its target by the two-bone IK; (3) the swivel angle follows
the elbow inclination; (4) the palm orientation is solved with the forearm twist and the wrist.
All in the left arm's frame (`canonical`); a right-arm request carries mirrored inputs and its
result applies to the right arm's DOFs unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.character.character import ARM_DOFS, Character
from animator.character.posture import SpinePosture
from animator.lexicon.animation_lexicon import HandOrientation
from animator.poses.arm_ik import ArmLengths, arm_candidates, select_candidates
from animator.poses.hand_orientation import (
    HandAngles,
    desired_hand_frame,
    forearm_frame,
    hand_frame_from_angles,
    solve_hand,
)
from animator.poses.spatial import bucket_targets
from animator.poses.torso import TorsoPose, torso_pose
from animator.quaternion import FloatArray
from gesture_schemas.enums import Distance, Height, Radial

SWIVEL_COST = 0.4
"""Palm-orientation error (radians) worth one radian of swivel away from the inclination's."""
LIMIT_PENALTY = 100.0
"""Score per radian of shoulder-limit violation (effectively: feasible candidates first)."""
ORIENTATION_TOLERANCE_RAD = float(np.radians(15.0))
"""A palm within this of its constraint counts as oriented (else `orientation_limited`)."""


@dataclass(frozen=True)
class _HandResult:
    angles: HandAngles
    error_rad: FloatArray
    """(N,) angle between the reached and the wanted palm normal (0 for joint-angle entries)."""

    @property
    def supination_rad(self) -> FloatArray:
        return self.angles.supination_rad

    @property
    def flexion_rad(self) -> FloatArray:
        return self.angles.flexion_rad

    @property
    def deviation_rad(self) -> FloatArray:
        return self.angles.deviation_rad

    @property
    def limited(self) -> NDArray[np.bool_]:
        return self.error_rad > ORIENTATION_TOLERANCE_RAD


@dataclass(frozen=True)
class ArmPoseRequest:
    """What one arm must do at one key, in the canonical (left-arm) frame."""

    spine: SpinePosture
    """Spine posture (already mirrored for a right-arm request)."""
    collar_rad: tuple[float, float]
    """Total collar angles (elevation, protraction) at this key."""
    height: Height
    distance: Distance
    radial: Radial
    swivel_rad: float
    orientation: HandOrientation
    target_offset_w: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Added to the bucket centre, world metres (spatial conflicts, downbeats, separation)."""
    after_offset_up_out_m: tuple[float, float] = (0.0, 0.0)
    """After-stroke wrist offset: up, and outward along the chest's left axis (§6.5)."""
    elbow_offset_rad: float = 0.0
    """Added to the solved elbow flexion (after-stroke elbow bend)."""
    hand_offset_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Added to the solved supination, wrist flexion and wrist deviation."""


@dataclass(frozen=True)
class ArmPoses:
    """Solved poses for N requests (canonical left arm)."""

    angles_rad: FloatArray
    """(N, 9) in ARM_DOFS order."""
    upper_arm_local: FloatArray
    """(N, 4) the shoulder ball joint's local rotation (relative to the collar joint)."""
    target_w: FloatArray
    """(N, 3) requested wrist positions."""
    wrist_w: FloatArray
    """(N, 3) wrist positions reached by the arm IK (before after-stroke elbow offsets)."""
    out_of_reach: NDArray[np.bool_]
    """(N,) target beyond reach or outside the shoulder's joint limits (moved to the nearest
    reachable point)."""
    orientation_limited: NDArray[np.bool_]
    """(N,) the palm orientation hit a forearm or wrist limit."""
    torso: TorsoPose


def _root_position(character: Character) -> FloatArray:
    root = np.array(character.skeleton.rest_positions_w[0], dtype=np.float64)
    root[2] -= character.pelvis_drop_m
    return root


def request_torso(character: Character, requests: Sequence[ArmPoseRequest]) -> TorsoPose:
    """The posed torso of each request."""
    share = character.spine_lower_share
    spine = np.empty((len(requests), 3))
    chest = np.empty((len(requests), 3))
    for i, r in enumerate(requests):
        spine[i], chest[i] = r.spine.joint_angles(share)
    collar = np.array([r.collar_rad for r in requests], dtype=np.float64).reshape(-1, 2)
    return torso_pose(character.skeleton, _root_position(character), spine, chest, collar)


def request_targets(
    character: Character, requests: Sequence[ArmPoseRequest], torso: TorsoPose
) -> FloatArray:
    """(N, 3) the wrist targets: bucket centres plus the requests' offsets."""
    base = bucket_targets(
        character,
        torso,
        [r.height for r in requests],
        [r.distance for r in requests],
        [r.radial for r in requests],
    )
    offset = np.array([r.target_offset_w for r in requests], dtype=np.float64)
    return np.asarray(base + offset + after_offsets_w(requests, torso), dtype=np.float64)


def after_offsets_w(requests: Sequence[ArmPoseRequest], torso: TorsoPose) -> FloatArray:
    """(N, 3) the after-stroke wrist offsets: up, and outward along the chest's left axis."""
    up_out = np.array([r.after_offset_up_out_m for r in requests], dtype=np.float64)
    chest = torso.chest_rotation_w
    heading = np.arctan2(chest[:, 1, 0], chest[:, 0, 0])
    left = np.stack((-np.sin(heading), np.cos(heading), np.zeros_like(heading)), axis=-1)
    return np.asarray(up_out[:, :1] * np.array([0.0, 0.0, 1.0]) + up_out[:, 1:] * left)


def solve_arm_poses(
    character: Character,
    requests: Sequence[ArmPoseRequest],
    targets_w: FloatArray,
    torso: TorsoPose,
) -> ArmPoses:
    """Solve N arm poses to the given wrist targets (canonical frame)."""
    skeleton = character.skeleton
    n = len(requests)
    joint = skeleton.joints[skeleton.joint_index("leftUpperArm")]
    axes = np.array([d.axis for d in joint.dofs])
    limits = character.arm_limits_rad()
    lengths = ArmLengths.of(skeleton)
    swivel = np.array([r.swivel_rad for r in requests])
    args = (
        torso.upper_arm_position_w,
        torso.shoulder_rotation_w,
        targets_w,
        swivel,
        axes,
        limits[2:5],
    )
    cands = arm_candidates(lengths, *args)
    k = cands.count
    rep = np.repeat(np.arange(n), k)
    # score every swivel candidate: shoulder-limit violations first, then how well the palm
    # can be oriented from there, then the distance from the inclination's swivel (§6.3.1
    # steps 3-4 solved together, as this skeleton's forearm range couples them)
    forearm_all = forearm_frame(
        skeleton, cands.trial.upper_arm_rotation_w, cands.trial.elbow_flexion_rad
    )
    hand_all = _hand_angles(character, requests, forearm_all, torso.chest_rotation_w[rep], rep)
    error = hand_all.error_rad.reshape(n, k)
    score = (
        LIMIT_PENALTY * cands.violation_rad
        + error
        + SWIVEL_COST * np.abs(cands.swivel_offset_rad)[None, :]
    )
    pick = np.argmin(score, axis=1)
    arm = select_candidates(lengths, cands, pick, *args)
    sol = arm.solution
    forearm = forearm_frame(skeleton, sol.upper_arm_rotation_w, sol.elbow_flexion_rad)
    hand = _hand_angles(character, requests, forearm, torso.chest_rotation_w)
    offsets = np.array([r.hand_offset_rad for r in requests], dtype=np.float64).reshape(n, 3)
    hand_angles = np.stack((hand.supination_rad, hand.flexion_rad, hand.deviation_rad), -1)
    hand_angles = hand_angles + offsets
    elbow = sol.elbow_flexion_rad + np.array([r.elbow_offset_rad for r in requests])

    angles = np.empty((n, len(ARM_DOFS)))
    angles[:, 0:2] = np.array([r.collar_rad for r in requests]).reshape(n, 2)
    angles[:, 2:5] = arm.upper_arm_angles_rad
    angles[:, 5] = elbow
    angles[:, 6:9] = hand_angles
    # offsets from the lexicon may push the elbow, forearm or wrist past a limit: stop there
    lo, hi = limits[:, 0], limits[:, 1]
    beyond = np.any((angles[:, 5:] < lo[5:] - 1e-9) | (angles[:, 5:] > hi[5:] + 1e-9), axis=-1)
    angles[:, 5:] = np.clip(angles[:, 5:], lo[5:], hi[5:])
    return ArmPoses(
        angles_rad=angles,
        upper_arm_local=quat.from_matrix(arm.upper_arm_local),
        target_w=targets_w,
        wrist_w=sol.wrist_position_w,
        out_of_reach=sol.clamped,
        orientation_limited=hand.limited | beyond,
        torso=torso,
    )


def _hand_angles(
    character: Character,
    requests: Sequence[ArmPoseRequest],
    forearm_w: FloatArray,
    chest_w: FloatArray,
    rows: NDArray[np.int64] | None = None,
) -> _HandResult:
    """Hand angles of every row: row r is `requests[rows[r]]` (every request once, in order,
    when `rows` is None) with forearm and chest frames `forearm_w[r]`, `chest_w[r]`.

    What the requests give is read once per request and gathered by `rows`: the swivel
    candidates repeat each request ~13 times.
    """
    orientations = [r.orientation for r in requests]
    source = np.arange(len(requests)) if rows is None else rows
    given = np.array(
        [(o.supination_rad, o.wrist_flexion_rad, o.wrist_deviation_rad) for o in orientations],
        dtype=np.float64,
    ).reshape(len(requests), 3)[source]
    chest_u = [o.frame == "chest" for o in orientations]
    n = source.shape[0]
    error = np.zeros(n)
    sup, flex, dev = given[:, 0].copy(), given[:, 1].copy(), given[:, 2].copy()
    idx = np.flatnonzero(np.array(chest_u, dtype=bool)[source])
    if idx.size:
        mirror = np.array([1.0, -1.0, 1.0])  # authored for the right hand; canonical is left
        from_request = source[idx]
        normals_u = np.array(
            [
                o.palm_normal if c else (0.0, 0.0, 0.0)
                for o, c in zip(orientations, chest_u, strict=True)
            ],
            dtype=np.float64,
        ).reshape(len(requests), 3)
        normals = normals_u[from_request] * mirror
        normals_w = np.einsum("nij,nj->ni", chest_w[idx], normals)
        has_fingers_u = [
            c and o.fingers is not None for o, c in zip(orientations, chest_u, strict=True)
        ]
        fingers_w: FloatArray | None = None
        given_rows = np.flatnonzero(np.array(has_fingers_u, dtype=bool)[from_request])
        if given_rows.size:
            fingers_u = np.array(
                [
                    o.fingers if f else (0.0, 0.0, 0.0)
                    for o, f in zip(orientations, has_fingers_u, strict=True)
                ],
                dtype=np.float64,
            ).reshape(len(requests), 3)
            fingers_w = forearm_w[idx][:, :, 1].copy()
            # one batched matrix-vector product (numpy's per-item gemv: the bits of one `@`
            # per row)
            mirrored = fingers_u[from_request[given_rows]] * mirror
            fingers_w[given_rows] = np.matmul(chest_w[idx[given_rows]], mirrored[..., None])[..., 0]
        desired = desired_hand_frame(forearm_w[idx], normals_w, fingers_w)
        solved = solve_hand(character.skeleton, forearm_w[idx], desired)
        reached = hand_frame_from_angles(character.skeleton, forearm_w[idx], solved)
        palm = -reached[:, :, 2]  # the palm normal is the hand's local -Z
        unit_normals = normals_w / np.linalg.norm(normals_w, axis=-1, keepdims=True)
        error[idx] = np.arccos(np.clip(np.einsum("ij,ij->i", palm, unit_normals), -1.0, 1.0))
        # chest-frame entries' angle fields are offsets on top of the solved angles
        sup[idx] += solved.supination_rad
        flex[idx] += solved.flexion_rad
        dev[idx] += solved.deviation_rad
    return _HandResult(HandAngles(sup, flex, dev, error > ORIENTATION_TOLERANCE_RAD), error)
