"""Emitting tracks (paper §6.3-6.5): the collected keys and solved poses as motion tracks.

Arm keys become DOF and upper-arm quaternion tracks, refined by curved paths (§6.4.1) and
progressives (§6.4.2); fingers, posture, body rotations (§6.3.2, on offset layers) and gaze
(§6.3) get their own tracks; a forward succession shifts proximal joints' starts (§6.2).
The keys themselves are collected by `animator.planning.key_collection`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Final

import numpy as np

from animator import quaternion as quat
from animator.character.character import ARM_DOFS, BodyRotation, Character
from animator.motion.motion_tracks import GAZE_TRACKS, ROOT_TRACKS, KeyPose, PlanDiagnostic
from animator.motion.track import QuaternionTrack, ScalarTrack, VectorTrack
from animator.motion.transition import EASE_IN_OUT, LINEAR
from animator.planning.curved_path import curve_peak_rad, curve_peak_time
from animator.planning.key_collection import ArmKey, CurveSpec, KeyCollector, ProgressiveSpec, Side
from animator.planning.progressive import amplitude_rad, progressive_keys
from animator.planning.timing import BODY_ROTATION_S, HEAD_MOVE_S, rotation_timing
from animator.poses.arm_pose import ArmPoses
from animator.poses.gaze import gaze_target_w
from animator.quaternion import FloatArray
from animator.rotations import hinge_chain
from gesture_schemas.enums import RestPose, RotationDirection
from gesture_schemas.script import GestureScript

BODY_PART_LAG: Final = 0.1
"""§6.3.2: pelvis, abdomen and chest rotations are each offset by 10 % of the duration."""

SPINE_CHANNELS: Final = tuple(
    f"{joint}.{dof}" for joint in ("spine", "chest") for dof in ("axial", "flexion", "lateral")
)
QUATERNION_MIRROR: Final = np.array([1.0, -1.0, 1.0, -1.0])
"""A left-side rotation (w, x, y, z) seen in the mirror y -> -y: the right side's rotation."""
_UPPER = slice(2, 5)
_SCALAR_ARM = (0, 1, 5, 6, 7, 8)
"""ARM_DOFS indices that are scalar tracks (collar, elbow, forearm, wrist); 2-4 are the ball."""


@dataclass
class TrackBuilders:
    """Track builders by name, for the main tracks, each offset layer and the extra tracks."""

    main: dict[str, ScalarTrack] = field(default_factory=dict)
    vectors: dict[str, VectorTrack] = field(default_factory=dict)
    """Main tracks of DOF groups keyed together: each hand's fingers, the spine."""
    offsets: dict[tuple[str, str], ScalarTrack] = field(default_factory=dict)
    upper_arms: dict[Side, QuaternionTrack] = field(default_factory=dict)
    pelvis: VectorTrack = field(default_factory=lambda: VectorTrack("pelvis", ROOT_TRACKS[:3]))
    balance: VectorTrack = field(default_factory=lambda: VectorTrack("balance", ROOT_TRACKS[3:]))
    gaze: VectorTrack = field(default_factory=lambda: VectorTrack("gaze", GAZE_TRACKS))

    def dof(self, name: str) -> ScalarTrack:
        if name not in self.main:
            self.main[name] = ScalarTrack(name)
        return self.main[name]

    def vector(self, name: str, channels: tuple[str, ...]) -> VectorTrack:
        if name not in self.vectors:
            self.vectors[name] = VectorTrack(name, channels)
        return self.vectors[name]

    def offset(self, layer: str, name: str) -> ScalarTrack:
        key = (layer, name)
        if key not in self.offsets:
            self.offsets[key] = ScalarTrack(f"{layer}:{name}")
        return self.offsets[key]


def _rest_values(character: Character, pose: RestPose) -> tuple[FloatArray, FloatArray]:
    """The nine angles of a rest pose and its shoulder quaternion (left arm)."""
    angles = character.rest_poses[pose]
    joint = character.skeleton.joints[character.skeleton.joint_index("leftUpperArm")]
    axes = np.array([d.axis for d in joint.dofs])
    q = quat.from_matrix(hinge_chain(axes, angles[_UPPER]))
    return angles, q


_REST_CACHE: dict[int, tuple[Character, dict[RestPose, tuple[FloatArray, FloatArray]]]] = {}
"""`_rest_values` of every rest pose per character: static data of the character (characters
are loaded once and live for the process), computed once instead of for every clip."""
_REST_CACHE_SIZE = 16


def _all_rest_values(character: Character) -> dict[RestPose, tuple[FloatArray, FloatArray]]:
    """Every rest pose's `_rest_values` (read-only arrays: shared between clips)."""
    hit = _REST_CACHE.get(id(character))
    if hit is not None and hit[0] is character:
        return hit[1]
    rest = {pose: _rest_values(character, pose) for pose in RestPose}
    for _, q in rest.values():
        q.setflags(write=False)
    if len(_REST_CACHE) >= _REST_CACHE_SIZE:  # uploaded avatars are characters too: bounded
        del _REST_CACHE[next(iter(_REST_CACHE))]
    _REST_CACHE[id(character)] = (character, rest)
    return rest


def emit_arm(
    planner: KeyCollector, tracks: TrackBuilders, side: Side, poses: ArmPoses | None
) -> None:
    character = planner.character
    plan = planner.plan
    keys = plan.arm_keys[side]
    names = [side + n for n in ARM_DOFS]
    qtrack = tracks.upper_arms.setdefault(side, QuaternionTrack(f"{side}UpperArm"))
    mirror = QUATERNION_MIRROR if side == "right" else np.ones(4)

    rest = _all_rest_values(character)
    rest_lists = {pose: (a.tolist(), q * mirror) for pose, (a, q) in rest.items()}
    # plain Python floats: each key below is a handful of scalar appends
    solved_angles: list[list[float]] = [] if poses is None else poses.angles_rad.tolist()
    solved_q = None if poses is None else poses.upper_arm_local * mirror
    arm_tracks = [
        {n: tracks.dof(names[n]) for n in _SCALAR_ARM},
        {n: tracks.offset("collar_auto", names[n]) for n in (0, 1)},
    ]

    def values(key: ArmKey) -> tuple[list[float], FloatArray, tuple[float, float]]:
        if key.pose is None:
            assert key.rest is not None
            angles, q = rest_lists[key.rest]
            return angles, q, (0.0, 0.0)
        assert solved_q is not None
        return solved_angles[key.pose], solved_q[key.pose], plan.meta[key.pose].collar_auto

    i = 0
    while i < len(keys):
        key = keys[i]
        angles, q, auto = values(key)
        if key.progressive is not None and poses is not None:
            block = plan.progressives[key.progressive]
            j = i + 1
            while keys[j].progressive != key.progressive:
                j += 1
            _emit_progressive(planner, tracks, side, block, key, keys, j, poses)
            i = j + 1
            continue
        for k, track in arm_tracks[0].items():
            track.key(key.time_s, angles[k] - (auto[k] if k < 2 else 0.0), key.transition)
        for k, track in arm_tracks[1].items():
            track.key(key.time_s, auto[k], key.transition)
        qtrack.key(key.time_s, q, key.transition)
        i += 1

    for curve in plan.curves:
        if curve.side != side or poses is None:
            continue
        _emit_curve(planner, tracks, curve, poses, rest, names[5])


def _emit_curve(
    planner: KeyCollector,
    tracks: TrackBuilders,
    curve: CurveSpec,
    poses: ArmPoses,
    rest: dict[RestPose, tuple[FloatArray, FloatArray]],
    elbow_name: str,
) -> None:
    """§6.4.1: an elbow-bend offset 0 -> peak -> 0 over the stroke, bowing the path outward."""
    character = planner.character
    start = curve.start_key
    if start.pose is not None:
        a0, q0 = poses.angles_rad[start.pose], poses.upper_arm_local[start.pose]
    else:
        assert start.rest is not None
        a0, q0 = rest[start.rest]
    end = curve.end_pose
    a1, q1 = poses.angles_rad[end], poses.upper_arm_local[end]
    w0 = _wrist_of(planner, start, poses)
    w1 = poses.wrist_w[end]
    # the middle of the uncurved stroke (canonical frame), and which way more flexion moves it
    r_mid = poses.torso.shoulder_rotation_w[end] @ quat.to_matrix(quat.slerp(q0, q1, 0.5))
    flex_mid = 0.5 * (a0[5] + a1[5])
    bone, axis = r_mid[:, 1], -r_mid[:, 2]
    across = np.cross(axis, bone)
    lengths = planner.lengths
    elbow = poses.torso.upper_arm_position_w[end] + lengths.upper_m * bone
    wrist_mid = elbow + lengths.fore_m * (np.cos(flex_mid) * bone + np.sin(flex_mid) * across)
    d_wrist = lengths.fore_m * (-np.sin(flex_mid) * bone + np.cos(flex_mid) * across)
    bow = wrist_mid - 0.5 * (w0 + w1)
    sign = -1.0 if float(np.dot(bow, d_wrist)) < 0.0 else 1.0
    limits = character.arm_limits_rad()[5]
    path = float(np.linalg.norm(w1 - w0))
    peak = curve_peak_rad(
        path, lengths.fore_m, float(a0[5]), float(a1[5]), (limits[0], limits[1]), sign
    )
    track = tracks.offset("curve", elbow_name)
    if len(track) == 0:
        track.key(curve.start_s, 0.0)
    else:
        track.hold(curve.start_s)
    track.key(curve_peak_time(curve.start_s, curve.end_s, curve.warp), peak)
    track.key(curve.end_s, 0.0)


def _wrist_of(planner: KeyCollector, key: ArmKey, poses: ArmPoses) -> FloatArray:
    if key.pose is not None:
        return np.asarray(poses.wrist_w[key.pose], dtype=np.float64)
    # a rest pose's wrist: forward kinematics of the default torso with the rest angles
    character = planner.character
    assert key.rest is not None
    angles = np.zeros(character.dof_limits_rad.shape[0])
    angles[list(character.arm_dof_indices("left"))] = character.rest_poses[key.rest]
    sp, ch = character.default_posture.spine.joint_angles(character.spine_lower_share)
    for k, dof in enumerate(("axial", "flexion", "lateral")):
        angles[character.dof_index(f"spine.{dof}")] = sp[k]
        angles[character.dof_index(f"chest.{dof}")] = ch[k]
    root = np.array(character.skeleton.rest_positions_w[0])
    root[2] -= character.pelvis_drop_m
    pos, _ = character.skeleton.forward_kinematics(character.skeleton.local_rotations(angles), root)
    return np.asarray(pos[character.skeleton.joint_index("leftHand")], dtype=np.float64)


def _emit_progressive(
    planner: KeyCollector,
    tracks: TrackBuilders,
    side: Side,
    block: ProgressiveSpec,
    start_key: ArmKey,
    keys: list[ArmKey],
    end_index: int,
    poses: ArmPoses,
) -> None:
    character = planner.character
    names = [side + n for n in ARM_DOFS]
    a0, a1 = poses.angles_rad[block.start_pose], poses.angles_rad[block.end_pose]
    q0, q1 = poses.upper_arm_local[block.start_pose], poses.upper_arm_local[block.end_pose]
    auto0 = planner.plan.meta[block.start_pose].collar_auto
    auto1 = planner.plan.meta[block.end_pose].collar_auto
    form = block.entry.progressive
    assert form is not None
    span = float(np.linalg.norm(poses.target_w[block.end_pose] - poses.target_w[block.start_pose]))
    alpha = amplitude_rad(
        span,
        planner.lengths.fore_m,
        block.cycles,
        character.progressive_multiplier,
        form.forearm_scale * planner.timing.progressive_span_gain,
    )
    pk = progressive_keys(
        start_key.time_s,
        block.end_s,
        q0,
        q1,
        float(a0[5]),
        float(a1[5]),
        float(a0[7]),
        float(a1[7]),
        block.cycles,
        alpha,
        form.wrist_scale,
        form.direction,
    )
    t_start, t_end = start_key.time_s, block.end_s
    # DOFs that simply interpolate between the start and end poses
    for k in (0, 1, 6, 8):
        auto_a = auto0[k] if k < 2 else 0.0
        auto_b = auto1[k] if k < 2 else 0.0
        tracks.dof(names[k]).key(t_start, a0[k] - auto_a, start_key.transition)
        tracks.dof(names[k]).key(t_end, a1[k] - auto_b)
    for k in (0, 1):
        tracks.offset("collar_auto", names[k]).key(t_start, auto0[k], start_key.transition)
        tracks.offset("collar_auto", names[k]).key(t_end, auto1[k])
    qtrack = tracks.upper_arms[side]
    mirror = QUATERNION_MIRROR if side == "right" else np.ones(4)
    for n, (t, q) in enumerate(pk.upper_arm):
        qtrack.key(t, q * mirror, start_key.transition if n == 0 else EASE_IN_OUT)
    for n, ((t, y), (_, w)) in enumerate(zip(pk.elbow, pk.wrist_flexion, strict=True)):
        tr = start_key.transition if n == 0 else EASE_IN_OUT
        tracks.dof(names[5]).key(t, y, tr)
        tracks.dof(names[7]).key(t, w, tr)
    # step 6: the elbow's translation as a linear offset that hands back to the main track at
    # the next movement (held, then eased back to 0 together with the main track's next key)
    ramp = tracks.offset("progressive", names[5])
    if len(ramp) == 0:
        ramp.key(t_start, 0.0)
    else:
        ramp.hold(t_start)
    ramp.key(t_end, pk.elbow_ramp, LINEAR)
    end, nxt = keys[end_index], end_index + 1
    if nxt < len(keys) and (keys[nxt].pose, keys[nxt].rest) == (end.pose, end.rest):
        ramp.key(keys[nxt].time_s, pk.elbow_ramp)  # held with the main track
        nxt += 1
    if nxt < len(keys):
        ramp.key(keys[nxt].time_s, 0.0, keys[nxt].transition)


def emit_fingers(planner: KeyCollector, tracks: TrackBuilders, side: Side) -> None:
    track = tracks.vector(f"{side}Fingers", tuple(side + n for n in planner.hands.dof_names))
    current = planner.hands.relaxed_rad
    for t, angles in planner.plan.finger_keys[side]:
        if angles is not None:
            current = angles
        track.key(t, current)


def emit_posture(planner: KeyCollector, tracks: TrackBuilders) -> None:
    character = planner.character
    current = character.default_posture
    track = tracks.vector("spine", SPINE_CHANNELS)
    for t, posture in planner.plan.posture_keys:
        if posture is not None:
            current = posture
        spine, chest = current.spine.joint_angles(character.spine_lower_share)
        track.key(t, np.concatenate((spine, chest)))
        tracks.balance.key(t, np.array(current.weight_shift_m))


def _key_after(track: ScalarTrack, time_s: float, value: float) -> None:
    """Key at `time_s`, or right after the track's last key when that is later (overlaps)."""
    track.key(max(time_s, track.last_time_s), value)


def emit_body_rotations(
    planner: KeyCollector, tracks: TrackBuilders, script: GestureScript
) -> None:
    character = planner.character
    moves = rotation_timing(script.body_rotations, BODY_ROTATION_S, planner.rng)
    pelvis = tracks.pelvis
    spine_axial = tracks.offset("body_rotation", "spine.axial")
    spine_lateral = tracks.offset("body_rotation", "spine.lateral")
    chest_axial = tracks.offset("body_rotation", "chest.axial")
    for tr in (spine_axial, spine_lateral, chest_axial):
        tr.key(0.0, 0.0)
    current = character.body_rotations[RotationDirection.FRONT]
    kb = character.knee_bend

    def pelvis_pose(r: BodyRotation) -> FloatArray:
        # §6.3.2: the pelvic twist with an opposing knee bend (roll and drop, see KneeBend)
        yaw = r.pelvis_rad
        return np.array((yaw, kb.pelvis_roll_per_yaw * yaw, kb.pelvis_drop_m_per_rad * abs(yaw)))

    for move in moves:
        if move.duration_s < 1e-3:
            continue
        target = character.body_rotations[move.event.direction]
        t0, d = move.start_s, move.duration_s
        lag = BODY_PART_LAG * d
        # pelvis first, then abdomen, then chest (§6.3.2), each lasting the rotation's duration
        pelvis.key(max(t0, pelvis.last_time_s), pelvis_pose(current))
        pelvis.key(t0 + d, pelvis_pose(target))
        _key_after(spine_axial, t0 + lag, current.abdomen_rad)
        _key_after(spine_lateral, t0 + lag, -kb.pelvis_roll_per_yaw * current.pelvis_rad)
        spine_axial.key(t0 + lag + d, target.abdomen_rad)
        spine_lateral.key(t0 + lag + d, -kb.pelvis_roll_per_yaw * target.pelvis_rad)
        _key_after(chest_axial, t0 + 2 * lag, current.chest_rad)
        chest_axial.key(t0 + 2 * lag + d, target.chest_rad)
        current = target


def emit_gaze(planner: KeyCollector, tracks: TrackBuilders, script: GestureScript) -> None:
    character = planner.character
    moves = rotation_timing(script.head_rotations, HEAD_MOVE_S, planner.rng)

    def target(direction: RotationDirection) -> FloatArray:
        return gaze_target_w(
            character,
            character.gaze.azimuth_rad[direction],
            character.gaze.elevation_rad[direction],
        )

    current = target(RotationDirection.FRONT)
    track = tracks.gaze
    track.key(0.0, current)
    for move in moves:
        if move.duration_s < 1e-3:
            continue
        new = target(move.event.direction)
        track.key(max(move.start_s, track.last_time_s), current)
        track.key(move.start_s + move.duration_s, new)
        current = new


def succession_lead_s(character: Character, name: str) -> float:
    s = character.succession
    if name.startswith(("spine.", "chest.")):
        return s.spine_s
    for marker, lead in (
        ("Shoulder.", s.shoulder_s),
        ("UpperArm", s.upper_arm_s),
        ("LowerArm.", s.lower_arm_s),
        ("Hand.", s.hand_s),
    ):
        if marker in name:
            return lead
    if "Fingers" in name:
        return s.fingers_s
    return 0.0


def all_tracks(tracks: TrackBuilders) -> Iterable[ScalarTrack | VectorTrack | QuaternionTrack]:
    yield from tracks.main.values()
    yield from tracks.vectors.values()
    yield from tracks.offsets.values()
    yield from tracks.upper_arms.values()
    yield from (tracks.pelvis, tracks.balance, tracks.gaze)


def diagnostics(planner: KeyCollector, poses: ArmPoses | None) -> tuple[PlanDiagnostic, ...]:
    if poses is None:
        return ()
    out: list[PlanDiagnostic] = []
    for i, meta in enumerate(planner.plan.meta):
        if poses.out_of_reach[i]:
            err = float(np.linalg.norm(poses.wrist_w[i] - poses.target_w[i]))
            out.append(
                PlanDiagnostic(
                    meta.where,
                    f"wrist target out of reach by {err:.3f} m; "
                    "placed at the nearest reachable point",
                )
            )
        if poses.orientation_limited[i]:
            out.append(
                PlanDiagnostic(
                    meta.where, "palm orientation limited by forearm or wrist joint limits"
                )
            )
    return tuple(out)


def key_poses(planner: KeyCollector, poses: ArmPoses | None, lead_s: float) -> tuple[KeyPose, ...]:
    if poses is None:
        return ()
    plan = planner.plan
    if not plan.arrivals:
        return ()
    # every arrival's row mirrored at once (x * 1.0 and x * -1.0 are exact: the same values
    # as one small product per key)
    rows = np.array([i for _, i, _ in plan.arrivals], dtype=np.int64)
    mirror = np.array([1.0, -1.0, 1.0])
    signs = np.where(
        np.array([plan.meta[i].side == "right" for i in rows.tolist()])[:, None], mirror, 1.0
    )
    targets_w = poses.target_w[rows] * signs
    wrists_w = poses.wrist_w[rows] * signs
    out_of_reach = poses.out_of_reach[rows].tolist()
    out = []
    for k, (t, i, exact) in enumerate(plan.arrivals):
        meta = plan.meta[i]
        out.append(
            KeyPose(
                time_s=t - lead_s,
                side=meta.side,
                where=meta.where,
                target_w=targets_w[k],
                wrist_w=wrists_w[k],
                out_of_reach=bool(out_of_reach[k]),
                exact=exact and i not in plan.inexact,
            )
        )
    return tuple(out)
