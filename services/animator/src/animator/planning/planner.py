"""plan_tracks: a GestureScript and a character in, keyed motion tracks out (paper §6.2-6.5).

The steps follow the paper. Timing is completed (§6.2.1, eq. 7); every gesture's lexicon entry
adds hand orientation, a posture variant, after-stroke form and transition warps (§6.2.3); the
spatial buckets become wrist targets with 2H separation and conflict offsets (§6.2.2); the poses
are solved in one batch (§6.3.1: posture and automatic collar offsets, arm IK, swivel, palm);
keys are refined (curved paths §6.4.1, progressives §6.4.2, after-strokes §6.5); body rotations
and gaze go on offset layers and non-DOF tracks (§6.3.2, §6.3); a forward succession shifts
the start of proximal joints' movements (§6.2). `timing` switches on §6.6's compensation.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Final, Literal

import numpy as np

from animator import quaternion as quat
from animator.character.character import ARM_DOFS, BodyRotation, Character
from animator.character.hands import HandTable, load_hand_table
from animator.character.posture import CollarPosture, Posture
from animator.lexicon.animation_lexicon import (
    AfterStrokePose,
    AnimationLexicon,
    HandOrientation,
    LexemeAnimation,
    Tension,
    load_animation_lexicon,
)
from animator.motion.motion_tracks import (
    GAZE_TRACKS,
    ROOT_TRACKS,
    KeyPose,
    MotionTracks,
    PlanDiagnostic,
    RetractionSpan,
    TensionSpan,
)
from animator.motion.packed import PackedQuaternionTracks, PackedScalarTracks
from animator.motion.sampled import Marker
from animator.motion.track import QuaternionTrack, ScalarTrack, VectorTrack
from animator.motion.transition import EASE_IN_OUT, LINEAR, Transition, warped_ease
from animator.planning.after_strokes import (
    ZERO_OFFSET,
    after_stroke_times,
    limit_after_stroke,
)
from animator.planning.collar_offsets import collar_elevation_offset_rad
from animator.planning.curved_path import curve_peak_rad, curve_peak_time
from animator.planning.errors import HandshapeUnavailableError, LexemeNotAnimatedError
from animator.planning.progressive import amplitude_rad, progressive_keys
from animator.planning.spatial_conflicts import DOWNBEAT_M, same_location, separate_hands
from animator.planning.timing import (
    BODY_ROTATION_S,
    HEAD_MOVE_S,
    GestureTiming,
    complete_unit_timing,
    rotation_timing,
)
from animator.planning.timing_adjust import KINEMATIC_TIMING, TimingAdjust
from animator.poses.arm_ik import ArmLengths
from animator.poses.arm_pose import (
    ArmPoseRequest,
    ArmPoses,
    after_offsets_w,
    request_targets,
    request_torso,
    solve_arm_poses,
)
from animator.poses.gaze import gaze_target_w
from animator.quaternion import FloatArray
from animator.rotations import hinge_chain
from gesture_schemas.enums import Handedness, RestPose, RotationDirection
from gesture_schemas.position import Position
from gesture_schemas.script import Gesture, GestureScript

Side = Literal["left", "right"]
SIDES: Final[tuple[Side, Side]] = ("left", "right")

MIN_PREP_S: Final = 0.05
"""A prep shorter than this is no prep: the stroke starts from the previous pose."""
MIN_RETRACTION_S: Final = 1e-3
NO_PREP_CIRCLE_ENTRY_S: Final = 0.2
"""A progressive without a prep moves onto its circle during the stroke's first 0.2 s."""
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
class _ArmKey:
    """A key of one arm: a solved pose (request index) or a rest pose, and how to arrive."""

    time_s: float
    pose: int | None
    rest: RestPose | None
    transition: Transition = EASE_IN_OUT
    progressive: int | None = None
    """Index of the progressive block this key starts or ends."""

    def held(self, time_s: float) -> _ArmKey:
        return replace(self, time_s=time_s, transition=EASE_IN_OUT, progressive=None)


@dataclass(frozen=True)
class _RequestMeta:
    where: str
    side: Side
    collar_auto: tuple[float, float]


@dataclass(frozen=True)
class _Curve:
    side: Side
    start_s: float
    end_s: float
    start_key: _ArmKey
    end_pose: int
    warp: float


@dataclass(frozen=True)
class _Progressive:
    side: Side
    start_s: float
    end_s: float
    start_pose: int
    end_pose: int
    cycles: int
    entry: LexemeAnimation


@dataclass
class _Plan:
    """Everything collected before the poses are solved."""

    requests: list[ArmPoseRequest] = field(default_factory=list)
    meta: list[_RequestMeta] = field(default_factory=list)
    pairs: list[tuple[int, int, float | None, bool]] = field(default_factory=list)
    arm_keys: dict[Side, list[_ArmKey]] = field(default_factory=dict)
    finger_keys: dict[Side, list[tuple[float, FloatArray | None]]] = field(default_factory=dict)
    posture_keys: list[tuple[float, Posture | None]] = field(default_factory=list)
    curves: list[_Curve] = field(default_factory=list)
    progressives: list[_Progressive] = field(default_factory=list)
    arrivals: list[tuple[float, int, bool]] = field(default_factory=list)
    """(time, request, exact): when each solved pose's key is reached."""
    tension: list[TensionSpan] = field(default_factory=list)
    retractions: list[RetractionSpan] = field(default_factory=list)
    markers: list[Marker] = field(default_factory=list)
    inexact: set[int] = field(default_factory=set)
    """Requests whose keys get offsets after solving (a progressive's ends)."""


def _sides(handedness: Handedness) -> tuple[Side, ...]:
    if handedness is Handedness.LH:
        return ("left",)
    if handedness is Handedness.RH:
        return ("right",)
    return SIDES


def validate_for_animation(
    script: GestureScript, lexicon: AnimationLexicon, hands: HandTable
) -> None:
    """Errors beyond the contract: lexemes the lexicon lacks, handshapes the hand table lacks."""
    animated = lexicon.names()
    for u, unit in enumerate(script.units):
        for j, g in enumerate(unit.gestures):
            where = f"units[{u}].gestures[{j}]"
            if g.lexeme not in lexicon.entries:
                raise LexemeNotAnimatedError(where, g.lexeme, animated)
            if not hands.has(g.handshape):
                raise HandshapeUnavailableError(where, g.handshape.value, tuple(hands.shapes_rad))


class _Planner:
    def __init__(
        self,
        character: Character,
        lexicon: AnimationLexicon,
        hands: HandTable,
        timing: TimingAdjust,
        rng: np.random.Generator,
    ) -> None:
        self.c = character
        self.lexicon = lexicon
        self.hands = hands
        self.timing = timing
        self.rng = rng
        self.plan = _Plan()
        self.skeleton = character.skeleton
        self.lengths = ArmLengths.of(self.skeleton)
        self.arm_hand_dofs = {s: character.arm_dof_indices(s) + hands.dof_indices(s) for s in SIDES}
        left_upper = self.skeleton.joint_index("leftUpperArm")
        right_upper = self.skeleton.joint_index("rightUpperArm")
        self.shoulder_width_m = float(
            np.linalg.norm(
                self.skeleton.rest_positions_w[left_upper]
                - self.skeleton.rest_positions_w[right_upper]
            )
        )

    # ---- requests ---------------------------------------------------------------------------

    def _request(
        self,
        where: str,
        side: Side,
        position: Position,
        posture: Posture,
        collar: CollarPosture,
        orientation: HandOrientation,
        *,
        raise_m: float = 0.0,
        after: AfterStrokePose = ZERO_OFFSET,
    ) -> int:
        auto = (collar_elevation_offset_rad(position.height, self.c.collarbone_gain), 0.0)
        total = collar.angles() + np.array(auto)
        request = ArmPoseRequest(
            spine=posture.spine if side == "left" else posture.spine.mirrored(),
            collar_rad=(float(total[0]), float(total[1])),
            height=position.height,
            distance=position.distance,
            radial=position.radial,
            swivel_rad=self.c.space.swivel_rad[position.inclination],
            orientation=orientation,
            target_offset_w=(0.0, 0.0, raise_m),
            after_offset_up_out_m=(after.vertical_m, after.horizontal_m),
            elbow_offset_rad=after.elbow_bend_rad,
            hand_offset_rad=(
                after.forearm_rotation_rad,
                after.wrist_flexion_rad,
                after.wrist_deviation_rad,
            ),
        )
        self.plan.requests.append(request)
        self.plan.meta.append(_RequestMeta(where, side, auto))
        return len(self.plan.requests) - 1

    def _requests_for_sides(
        self,
        sides: tuple[Side, ...],
        where: str,
        position: Position,
        posture: Posture,
        collars: dict[Side, CollarPosture],
        orientation: HandOrientation,
        entry: LexemeAnimation,
        *,
        raise_m: float = 0.0,
        after: AfterStrokePose = ZERO_OFFSET,
    ) -> dict[Side, int]:
        out = {
            s: self._request(
                f"{where} ({'LH' if s == 'left' else 'RH'})", s, position, posture, collars[s],
                orientation, raise_m=raise_m, after=after,
            )
            for s in sides
        }  # fmt: skip
        if len(sides) == 2:
            self.plan.pairs.append(
                (out["left"], out["right"], position.hand_separation, entry.hands_touch)
            )
        return out

    # ---- keys -------------------------------------------------------------------------------

    def _keys(self, side: Side) -> list[_ArmKey]:
        return self.plan.arm_keys[side]

    def _hold(self, side: Side, time_s: float) -> None:
        keys = self._keys(side)
        if time_s > keys[-1].time_s + 1e-6:
            keys.append(keys[-1].held(time_s))

    def _arrive(
        self,
        side: Side,
        start_s: float,
        end_s: float,
        pose: int,
        transition: Transition,
        shortened_s: float,
        progressive: int | None = None,
    ) -> None:
        """A movement from the current pose to `pose` over [start_s, end_s]; with §6.6's
        shortening it arrives after `shortened_s` and pauses until `end_s`."""
        self._hold(side, start_s)
        arrive_s = min(end_s, start_s + shortened_s)
        self._keys(side).append(_ArmKey(arrive_s, pose, None, transition, progressive))
        exact = self.plan.requests[pose].elbow_offset_rad == 0.0
        self.plan.arrivals.append((arrive_s, pose, exact))
        if arrive_s < end_s - 1e-6:
            self._keys(side).append(_ArmKey(end_s, pose, None, EASE_IN_OUT))

    def _fingers(self, side: Side, time_s: float, angles: FloatArray | None) -> None:
        self.plan.finger_keys[side].append((time_s, angles))

    # ---- gestures ---------------------------------------------------------------------------

    def gesture(self, g: Gesture, gt: GestureTiming) -> None:
        entry = self.lexicon.get(g.lexeme)
        sides = _sides(g.handedness)
        variant = entry.choose_posture(self.rng)
        if g.handedness is Handedness.LH:
            variant = variant.mirrored()
        posture = self.c.default_posture + variant
        collars = {
            s: self.c.default_posture.collar
            + variant.collar.for_side(g.handedness is Handedness.BOTH or s in sides)
            for s in SIDES
        }
        where = gt.where
        prep_s = gt.arrival_s - gt.prep_start_s
        has_prep = g.phase_structure.has_preparation and prep_s >= MIN_PREP_S
        stroke_d = g.stroke.duration if g.stroke is not None else 0.0
        prep_short = self.timing.prep_duration(prep_s, stroke_d)
        shape = self.hands.angles(g.handshape)

        if g.stroke is None:
            assert g.hold is not None and g.hold.position is not None
            reqs = self._requests_for_sides(
                sides, f"{where} hold", g.hold.position, posture, collars,
                entry.end_orientation, entry,
            )  # fmt: skip
            # an independent hold needs its prep, however short the scripted time for it
            arrival = max(gt.arrival_s, gt.prep_start_s + MIN_PREP_S)
            for s in sides:
                self._arrive(s, gt.prep_start_s, arrival, reqs[s], EASE_IN_OUT,
                             max(prep_short, MIN_PREP_S))  # fmt: skip
        else:
            self._stroke_gesture(g, gt, entry, sides, posture, collars, has_prep, prep_short)

        finger_time = gt.arrival_s if has_prep else (gt.stroke_ends_s or (gt.end_s,))[0]
        for s in sides:
            self._fingers(s, gt.prep_start_s, None)
            self._fingers(s, finger_time, shape)
        self.plan.posture_keys.append((gt.prep_start_s, None))
        self.plan.posture_keys.append((finger_time, posture))
        dofs = [i for s in sides for i in self._arm_and_hand_dofs(s)]
        # §6.6 / Table VI: preparation and holds at the working tension, strokes at the lexicon's
        self.plan.tension.append(
            TensionSpan(gt.prep_start_s, gt.end_s, tuple(dofs), Tension.MEDIUM)
        )
        if gt.stroke_start_s is not None and gt.stroke_ends_s:
            self.plan.tension.append(
                TensionSpan(gt.stroke_start_s, gt.stroke_ends_s[-1], tuple(dofs), entry.tension)
            )
        for i, t in enumerate(gt.stroke_ends_s):
            kind = "stroke-end" if i == 0 else "after-stroke-end"
            self.plan.markers.append(Marker(time_s=t, label=g.lexeme, kind=kind))

    def _stroke_gesture(
        self,
        g: Gesture,
        gt: GestureTiming,
        entry: LexemeAnimation,
        sides: tuple[Side, ...],
        posture: Posture,
        collars: dict[Side, CollarPosture],
        has_prep: bool,
        prep_short: float,
    ) -> None:
        stroke = g.stroke
        assert stroke is not None and gt.stroke_start_s is not None
        where = gt.where
        downbeat = DOWNBEAT_M if same_location(stroke.start_position, stroke.end_position) else 0.0
        start = self._requests_for_sides(
            sides, f"{where} stroke start", stroke.start_position, posture, collars,
            entry.start_orientation, entry, raise_m=downbeat,
        )  # fmt: skip
        end = self._requests_for_sides(
            sides, f"{where} stroke end", stroke.end_position, posture, collars,
            entry.end_orientation, entry,
        )  # fmt: skip
        t0 = gt.stroke_start_s
        ends = gt.stroke_ends_s
        progressive = entry.progressive is not None
        for s in sides:
            circle_start = t0
            if has_prep:
                self._arrive(s, gt.prep_start_s, t0, start[s], EASE_IN_OUT, prep_short)
            elif progressive:
                # no prep: the first part of the stroke carries the hand onto the circle
                circle_start = t0 + min(NO_PREP_CIRCLE_ENTRY_S, 0.25 * (ends[-1] - t0))
                self._arrive(s, t0, circle_start, start[s], EASE_IN_OUT, circle_start - t0)
            else:
                self._hold(s, t0)
            if progressive:
                self._keys(s)[-1].progressive = len(self.plan.progressives)
                self.plan.inexact.update((start[s], end[s]))
                self.plan.progressives.append(
                    _Progressive(s, circle_start, ends[-1], start[s], end[s], len(ends), entry)
                )
                self._keys(s).append(
                    _ArmKey(ends[-1], end[s], None, EASE_IN_OUT, len(self.plan.progressives) - 1)
                )
                continue
            before = self._keys(s)[-1]
            warp = entry.stroke_warp_exponent
            d_s = ends[0] - t0
            self._arrive(
                s, t0, ends[0], end[s], warped_ease(warp), self.timing.stroke_duration(d_s)
            )
            if g.stroke.trajectory.value == "curved":  # type: ignore[union-attr]
                self.plan.curves.append(
                    _Curve(s, t0, min(ends[0], t0 + self.timing.stroke_duration(d_s)),
                           before, end[s], warp)
                )  # fmt: skip
        if progressive or len(ends) == 1:
            return
        # after-strokes (§6.5): copies of the main stroke's end key plus the lexicon's offsets
        form = entry.after_stroke
        times = after_stroke_times(t0, ends, form.timing)
        for i, at in enumerate(times):
            prep_pose = form.prep
            stroke_pose = form.stroke
            if self.timing.limit_after_stroke_velocity:
                prep_pose = limit_after_stroke(
                    prep_pose, ZERO_OFFSET, at.prep_end_s - at.hold_end_s
                )
                stroke_pose = limit_after_stroke(stroke_pose, prep_pose,
                                                 at.stroke_end_s - at.prep_end_s)  # fmt: skip
            label = f"{where} after-stroke {i + 1}"
            prep_req = self._requests_for_sides(
                sides, f"{label} prep", stroke.end_position, posture, collars,
                entry.end_orientation, entry, after=prep_pose,
            )  # fmt: skip
            stroke_req = (
                end
                if stroke_pose.is_zero
                else self._requests_for_sides(
                    sides, f"{label} stroke", stroke.end_position, posture, collars,
                    entry.end_orientation, entry, after=stroke_pose,
                )
            )  # fmt: skip
            d_p = at.prep_end_s - at.hold_end_s
            d_s = at.stroke_end_s - at.prep_end_s
            for s in sides:
                self._arrive(s, at.hold_end_s, at.prep_end_s, prep_req[s], EASE_IN_OUT,
                             self.timing.prep_duration(d_p, d_s))  # fmt: skip
                self._arrive(s, at.prep_end_s, at.stroke_end_s, stroke_req[s],
                             warped_ease(entry.stroke_warp_exponent),
                             self.timing.stroke_duration(d_s))  # fmt: skip

    def retraction(self, start_s: float, end_s: float, pose: RestPose) -> None:
        if end_s - start_s < MIN_RETRACTION_S:
            return
        for s in SIDES:
            self._hold(s, start_s)
            self._keys(s).append(_ArmKey(end_s, None, pose))
            self._fingers(s, start_s, None)
            self._fingers(s, end_s, self.hands.relaxed_rad)
        self.plan.posture_keys.append((start_s, None))
        self.plan.posture_keys.append((end_s, self.c.default_posture))
        self.plan.retractions.append(RetractionSpan(start_s, end_s, pose))

    def _arm_and_hand_dofs(self, side: Side) -> tuple[int, ...]:
        return self.arm_hand_dofs[side]


# ---- solving and emitting ------------------------------------------------------------------


def _solve(planner: _Planner) -> ArmPoses | None:
    plan = planner.plan
    if not plan.requests:
        return None
    c = planner.c
    torso = request_torso(c, plan.requests)
    after = after_offsets_w(plan.requests, torso)
    targets = request_targets(c, plan.requests, torso) - after
    mirror = np.array([1.0, -1.0, 1.0])
    # hand separation and conflicts act on the gesture's positions; after-stroke offsets are
    # added afterwards so that, e.g., a clap's hands can part between claps
    for li, ri, separation, touch in plan.pairs:
        # 2H hands in the world frame: the right request is solved mirrored
        left, right = separate_hands(
            targets[li], targets[ri] * mirror, separation, planner.shoulder_width_m, touch
        )
        targets[li] = left
        targets[ri] = right * mirror
    return solve_arm_poses(c, plan.requests, targets + after, torso)


@dataclass
class _Tracks:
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


def _rest_values(c: Character, pose: RestPose) -> tuple[FloatArray, FloatArray]:
    """The nine angles of a rest pose and its shoulder quaternion (left arm)."""
    angles = c.rest_poses[pose]
    joint = c.skeleton.joints[c.skeleton.joint_index("leftUpperArm")]
    axes = np.array([d.axis for d in joint.dofs])
    q = quat.from_matrix(hinge_chain(axes, angles[_UPPER]))
    return angles, q


def _emit_arm(planner: _Planner, tracks: _Tracks, side: Side, poses: ArmPoses | None) -> None:
    c = planner.c
    plan = planner.plan
    keys = plan.arm_keys[side]
    names = [side + n for n in ARM_DOFS]
    qtrack = tracks.upper_arms.setdefault(side, QuaternionTrack(f"{side}UpperArm"))
    mirror = QUATERNION_MIRROR if side == "right" else np.ones(4)

    rest = {pose: _rest_values(c, pose) for pose in RestPose}
    rest_lists = {pose: (a.tolist(), q * mirror) for pose, (a, q) in rest.items()}
    # plain Python floats: each key below is a handful of scalar appends
    solved_angles: list[list[float]] = [] if poses is None else poses.angles_rad.tolist()
    solved_q = None if poses is None else poses.upper_arm_local * mirror
    arm_tracks = [{n: tracks.dof(names[n]) for n in _SCALAR_ARM},
              {n: tracks.offset("collar_auto", names[n]) for n in (0, 1)}]  # fmt: skip

    def values(key: _ArmKey) -> tuple[list[float], FloatArray, tuple[float, float]]:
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
    planner: _Planner,
    tracks: _Tracks,
    curve: _Curve,
    poses: ArmPoses,
    rest: dict[RestPose, tuple[FloatArray, FloatArray]],
    elbow_name: str,
) -> None:
    """§6.4.1: an elbow-bend offset 0 -> peak -> 0 over the stroke, bowing the path outward."""
    c = planner.c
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
    limits = c.arm_limits_rad()[5]
    path = float(np.linalg.norm(w1 - w0))
    peak = curve_peak_rad(path, lengths.fore_m, float(a0[5]), float(a1[5]),
                          (limits[0], limits[1]), sign)  # fmt: skip
    track = tracks.offset("curve", elbow_name)
    if len(track) == 0:
        track.key(curve.start_s, 0.0)
    else:
        track.hold(curve.start_s)
    track.key(curve_peak_time(curve.start_s, curve.end_s, curve.warp), peak)
    track.key(curve.end_s, 0.0)


def _wrist_of(planner: _Planner, key: _ArmKey, poses: ArmPoses) -> FloatArray:
    if key.pose is not None:
        return np.asarray(poses.wrist_w[key.pose], dtype=np.float64)
    # a rest pose's wrist: forward kinematics of the default torso with the rest angles
    c = planner.c
    assert key.rest is not None
    angles = np.zeros(c.dof_limits_rad.shape[0])
    angles[list(c.arm_dof_indices("left"))] = c.rest_poses[key.rest]
    sp, ch = c.default_posture.spine.joint_angles(c.spine_lower_share)
    for k, dof in enumerate(("axial", "flexion", "lateral")):
        angles[c.dof_index(f"spine.{dof}")] = sp[k]
        angles[c.dof_index(f"chest.{dof}")] = ch[k]
    root = np.array(c.skeleton.rest_positions_w[0])
    root[2] -= c.pelvis_drop_m
    pos, _ = c.skeleton.forward_kinematics(c.skeleton.local_rotations(angles), root)
    return np.asarray(pos[c.skeleton.joint_index("leftHand")], dtype=np.float64)


def _emit_progressive(
    planner: _Planner,
    tracks: _Tracks,
    side: Side,
    block: _Progressive,
    start_key: _ArmKey,
    keys: list[_ArmKey],
    end_index: int,
    poses: ArmPoses,
) -> None:
    c = planner.c
    names = [side + n for n in ARM_DOFS]
    a0, a1 = poses.angles_rad[block.start_pose], poses.angles_rad[block.end_pose]
    q0, q1 = poses.upper_arm_local[block.start_pose], poses.upper_arm_local[block.end_pose]
    auto0 = planner.plan.meta[block.start_pose].collar_auto
    auto1 = planner.plan.meta[block.end_pose].collar_auto
    form = block.entry.progressive
    assert form is not None
    span = float(np.linalg.norm(poses.target_w[block.end_pose] - poses.target_w[block.start_pose]))
    alpha = amplitude_rad(
        span, planner.lengths.fore_m, block.cycles, c.progressive_multiplier,
        form.forearm_scale * planner.timing.progressive_span_gain,
    )  # fmt: skip
    pk = progressive_keys(
        start_key.time_s, block.end_s, q0, q1, float(a0[5]), float(a1[5]), float(a0[7]),
        float(a1[7]), block.cycles, alpha, form.wrist_scale, form.direction,
    )  # fmt: skip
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


def _emit_fingers(planner: _Planner, tracks: _Tracks, side: Side) -> None:
    track = tracks.vector(f"{side}Fingers", tuple(side + n for n in planner.hands.dof_names))
    current = planner.hands.relaxed_rad
    for t, angles in planner.plan.finger_keys[side]:
        if angles is not None:
            current = angles
        track.key(t, current)


def _emit_posture(planner: _Planner, tracks: _Tracks) -> None:
    c = planner.c
    current = c.default_posture
    track = tracks.vector("spine", SPINE_CHANNELS)
    for t, posture in planner.plan.posture_keys:
        if posture is not None:
            current = posture
        spine, chest = current.spine.joint_angles(c.spine_lower_share)
        track.key(t, np.concatenate((spine, chest)))
        tracks.balance.key(t, np.array(current.weight_shift_m))


def _key_after(track: ScalarTrack, time_s: float, value: float) -> None:
    """Key at `time_s`, or right after the track's last key when that is later (overlaps)."""
    track.key(max(time_s, track.last_time_s), value)


def _emit_body_rotations(planner: _Planner, tracks: _Tracks, script: GestureScript) -> None:
    c = planner.c
    moves = rotation_timing(script.body_rotations, BODY_ROTATION_S, planner.rng)
    pelvis = tracks.pelvis
    spine_axial = tracks.offset("body_rotation", "spine.axial")
    spine_lateral = tracks.offset("body_rotation", "spine.lateral")
    chest_axial = tracks.offset("body_rotation", "chest.axial")
    for tr in (spine_axial, spine_lateral, chest_axial):
        tr.key(0.0, 0.0)
    current = c.body_rotations[RotationDirection.FRONT]
    kb = c.knee_bend

    def pelvis_pose(r: BodyRotation) -> FloatArray:
        # §6.3.2: the pelvic twist with an opposing knee bend (roll and drop, see KneeBend)
        yaw = r.pelvis_rad
        return np.array((yaw, kb.pelvis_roll_per_yaw * yaw, kb.pelvis_drop_m_per_rad * abs(yaw)))

    for move in moves:
        if move.duration_s < 1e-3:
            continue
        target = c.body_rotations[move.event.direction]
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


def _emit_gaze(planner: _Planner, tracks: _Tracks, script: GestureScript) -> None:
    c = planner.c
    moves = rotation_timing(script.head_rotations, HEAD_MOVE_S, planner.rng)

    def target(direction: RotationDirection) -> FloatArray:
        return gaze_target_w(c, c.gaze.azimuth_rad[direction], c.gaze.elevation_rad[direction])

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


def _succession(c: Character, name: str) -> float:
    s = c.succession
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


def _all_tracks(tracks: _Tracks) -> Iterable[ScalarTrack | VectorTrack | QuaternionTrack]:
    yield from tracks.main.values()
    yield from tracks.vectors.values()
    yield from tracks.offsets.values()
    yield from tracks.upper_arms.values()
    yield from (tracks.pelvis, tracks.balance, tracks.gaze)


def _diagnostics(planner: _Planner, poses: ArmPoses | None) -> tuple[PlanDiagnostic, ...]:
    if poses is None:
        return ()
    out: list[PlanDiagnostic] = []
    for i, meta in enumerate(planner.plan.meta):
        if poses.out_of_reach[i]:
            err = float(np.linalg.norm(poses.wrist_w[i] - poses.target_w[i]))
            out.append(PlanDiagnostic(meta.where, f"wrist target out of reach by {err:.3f} m; "
                                      "placed at the nearest reachable point"))  # fmt: skip
        if poses.orientation_limited[i]:
            out.append(PlanDiagnostic(meta.where, "palm orientation limited by forearm or wrist "
                                      "joint limits"))  # fmt: skip
    return tuple(out)


def _key_poses(planner: _Planner, poses: ArmPoses | None, lead_s: float) -> tuple[KeyPose, ...]:
    if poses is None:
        return ()
    plan = planner.plan
    mirror = np.array([1.0, -1.0, 1.0])
    out = []
    for t, i, exact in plan.arrivals:
        meta = plan.meta[i]
        m = mirror if meta.side == "right" else np.ones(3)
        out.append(
            KeyPose(
                time_s=t - lead_s,
                side=meta.side,
                where=meta.where,
                target_w=poses.target_w[i] * m,
                wrist_w=poses.wrist_w[i] * m,
                out_of_reach=bool(poses.out_of_reach[i]),
                exact=exact and i not in plan.inexact,
            )
        )
    return tuple(out)


def plan_tracks(
    script: GestureScript,
    character: Character,
    *,
    seed: int,
    timing: TimingAdjust = KINEMATIC_TIMING,
) -> MotionTracks:
    """Plan the motion of `character` for `script` (paper §6.2-6.5; §6.6 via `timing`).

    Random choices (posture variants, head and body move durations) draw from one generator
    seeded with `seed`. Raises ScriptRealizationError subclasses for scripts the animator cannot
    animate (unanimated lexeme, unknown handshape, contradictory times).
    """
    lexicon = load_animation_lexicon(character.lexicon_layers)
    hands = load_hand_table()
    validate_for_animation(script, lexicon, hands)
    rng = np.random.default_rng(seed)
    units = complete_unit_timing(script)
    planner = _Planner(character, lexicon, hands, timing, rng)
    plan = planner.plan
    for s in SIDES:
        plan.arm_keys[s] = [_ArmKey(0.0, None, character.initial_rest)]
        plan.finger_keys[s] = [(0.0, hands.relaxed_rad)]
    plan.posture_keys.append((0.0, character.default_posture))

    for u, unit in enumerate(script.units):
        ut = units[u]
        for g, gt in zip(unit.gestures, ut.gestures, strict=True):
            planner.gesture(g, gt)
        planner.retraction(ut.retraction_start_s, ut.retraction_end_s, unit.retraction.pose)

    poses = _solve(planner)
    tracks = _Tracks()
    tracks.pelvis.key(0.0, np.zeros(3))
    for s in SIDES:
        _emit_arm(planner, tracks, s, poses)
        _emit_fingers(planner, tracks, s)
    _emit_posture(planner, tracks)
    _emit_body_rotations(planner, tracks, script)
    _emit_gaze(planner, tracks, script)

    for name, track in tracks.main.items():
        track.lead_motion_starts(_succession(character, name))
    for name, vtrack in tracks.vectors.items():
        vtrack.lead_motion_starts(_succession(character, name))
    for (layer, name), track in tracks.offsets.items():
        if layer != "body_rotation":  # body rotations stagger their parts themselves (§6.3.2)
            track.lead_motion_starts(_succession(character, name))
    for side, qtrack in tracks.upper_arms.items():
        qtrack.lead_motion_starts(_succession(character, f"{side}UpperArm"))
    last_key_s = max(track.last_time_s for track in _all_tracks(tracks))
    if timing.pose_lead_s > 0.0:
        for any_track in _all_tracks(tracks):
            for k in range(len(any_track.times_s)):
                any_track.times_s[k] -= timing.pose_lead_s

    lead_s = timing.pose_lead_s  # tension and relaxation move with the poses
    skeleton = character.skeleton
    offset_keys = list(tracks.offsets)
    main = PackedScalarTracks.pack([*tracks.main.values(), *tracks.vectors.values()])
    return MotionTracks(
        character=character,
        duration_s=max(script.duration, last_key_s),
        main=main,
        main_dofs=np.array([character.dof_index(n) for n in main.names], dtype=np.int64),
        offsets=PackedScalarTracks.pack([tracks.offsets[k] for k in offset_keys]),
        offset_dofs=np.array([character.dof_index(k[1]) for k in offset_keys], dtype=np.int64),
        offset_layers=tuple(k[0] for k in offset_keys),
        upper_arms=PackedQuaternionTracks.pack([tracks.upper_arms[s] for s in SIDES]),
        upper_arm_joints=(
            skeleton.joint_index("leftUpperArm"),
            skeleton.joint_index("rightUpperArm"),
        ),
        root=PackedScalarTracks.pack([tracks.pelvis, tracks.balance]),
        gaze=PackedScalarTracks.pack([tracks.gaze]),
        tension_spans=tuple(
            replace(t, start_s=t.start_s - lead_s, end_s=t.end_s - lead_s) for t in plan.tension
        ),
        retractions=tuple(
            replace(r, start_s=r.start_s - lead_s, end_s=r.end_s - lead_s) for r in plan.retractions
        ),
        markers=tuple(sorted(plan.markers, key=lambda m: m.time_s)),
        diagnostics=_diagnostics(planner, poses),
        key_poses=_key_poses(planner, poses, timing.pose_lead_s),
    )
