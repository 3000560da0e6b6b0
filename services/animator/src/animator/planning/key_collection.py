"""Collecting keys (paper §6.2-6.5): a script's gestures and retractions as arm, finger and
posture keys, and the pose requests that the batch solver turns into joint angles.

`KeyCollector` walks the script once: timing is completed (§6.2.1), every gesture's lexicon entry
adds hand orientation, a posture variant, after-stroke form and transition warps (§6.2.3), the
spatial buckets become pose requests (§6.2.2); `solve_key_poses` solves them in one batch with
the 2H separation and conflict offsets (§6.3.1). Emitting tracks from the keys is
`animator.planning.track_emission`'s.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Final, Literal, NamedTuple

import numpy as np

from animator.character.character import Character
from animator.character.hands import HandTable
from animator.character.posture import CollarPosture, Posture
from animator.lexicon.animation_lexicon import (
    AfterStrokePose,
    AnimationLexicon,
    HandOrientation,
    LexemeAnimation,
    Tension,
)
from animator.motion.motion_tracks import RetractionSpan, TensionSpan
from animator.motion.sampled import Marker
from animator.motion.transition import EASE_IN_OUT, Transition, warped_ease
from animator.planning.after_strokes import ZERO_OFFSET, after_stroke_times, limit_after_stroke
from animator.planning.collar_offsets import collar_elevation_offset_rad
from animator.planning.errors import HandshapeUnavailableError, LexemeNotAnimatedError
from animator.planning.spatial_conflicts import DOWNBEAT_M, same_location, separate_hands
from animator.planning.timing import GestureTiming
from animator.planning.timing_adjust import TimingAdjust
from animator.poses.arm_ik import ArmLengths
from animator.poses.arm_pose import (
    ArmPoseRequest,
    ArmPoses,
    after_offsets_w,
    request_targets,
    request_torso,
    solve_arm_poses,
)
from animator.quaternion import FloatArray
from gesture_schemas.enums import Handedness, RestPose
from gesture_schemas.position import Position
from gesture_schemas.script import Gesture, GestureScript

Side = Literal["left", "right"]
SIDES: Final[tuple[Side, Side]] = ("left", "right")

MIN_PREP_S: Final = 0.05
"""A prep shorter than this is no prep: the stroke starts from the previous pose."""
MIN_RETRACTION_S: Final = 1e-3
NO_PREP_CIRCLE_ENTRY_S: Final = 0.2
"""A progressive without a prep moves onto its circle during the stroke's first 0.2 s."""


@dataclass
class ArmKey:
    """A key of one arm: a solved pose (request index) or a rest pose, and how to arrive."""

    time_s: float
    pose: int | None
    rest: RestPose | None
    transition: Transition = EASE_IN_OUT
    progressive: int | None = None
    """Index of the progressive block this key starts or ends."""

    def held(self, time_s: float) -> ArmKey:
        return replace(self, time_s=time_s, transition=EASE_IN_OUT, progressive=None)


@dataclass(frozen=True)
class RequestMeta:
    where: str
    side: Side
    collar_auto: tuple[float, float]


@dataclass(frozen=True)
class CurveSpec:
    side: Side
    start_s: float
    end_s: float
    start_key: ArmKey
    end_pose: int
    warp: float


@dataclass(frozen=True)
class ProgressiveSpec:
    side: Side
    start_s: float
    end_s: float
    start_pose: int
    end_pose: int
    cycles: int
    entry: LexemeAnimation


class HandPair(NamedTuple):
    """The two requests of a 2H gesture's key, solved together (separation §4.1.2, §6.2.2)."""

    left_request: int
    right_request: int
    separation: float | None
    """The script's normalized hand separation, or None for the lexicon's."""
    touch: bool
    """The lexeme's hands touch (a clap): they meet instead of keeping apart."""


class Arrival(NamedTuple):
    """When a solved pose's key is reached; `exact` if no after-stroke offset moves it."""

    time_s: float
    request: int
    exact: bool


class FingerKey(NamedTuple):
    """A key of one hand's fingers: angles (F,) in radians, or None to hold the current ones."""

    time_s: float
    angles_rad: FloatArray | None


class PostureKey(NamedTuple):
    """A key of the spine and collar posture, or None to hold the current one."""

    time_s: float
    posture: Posture | None


@dataclass
class KeyPlan:
    """Everything collected before the poses are solved."""

    requests: list[ArmPoseRequest] = field(default_factory=list)
    meta: list[RequestMeta] = field(default_factory=list)
    pairs: list[HandPair] = field(default_factory=list)
    arm_keys: dict[Side, list[ArmKey]] = field(default_factory=dict)
    finger_keys: dict[Side, list[FingerKey]] = field(default_factory=dict)
    posture_keys: list[PostureKey] = field(default_factory=list)
    curves: list[CurveSpec] = field(default_factory=list)
    progressives: list[ProgressiveSpec] = field(default_factory=list)
    arrivals: list[Arrival] = field(default_factory=list)
    """When each solved pose's key is reached."""
    tension: list[TensionSpan] = field(default_factory=list)
    retractions: list[RetractionSpan] = field(default_factory=list)
    markers: list[Marker] = field(default_factory=list)
    inexact: set[int] = field(default_factory=set)
    """Requests whose keys get offsets after solving (a progressive's ends)."""


def sides_of(handedness: Handedness) -> tuple[Side, ...]:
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


class KeyCollector:
    def __init__(
        self,
        character: Character,
        lexicon: AnimationLexicon,
        hands: HandTable,
        timing: TimingAdjust,
        rng: np.random.Generator,
    ) -> None:
        self.character = character
        self.lexicon = lexicon
        self.hands = hands
        self.timing = timing
        self.rng = rng
        self.plan = KeyPlan()
        self.skeleton = character.skeleton
        self.lengths = ArmLengths.of(self.skeleton)
        self.arm_hand_dofs = {s: character.arm_dof_indices(s) + hands.dof_indices(s) for s in SIDES}
        self._wrists: dict[int, FloatArray] = {}
        self._rest_wrists: dict[RestPose, FloatArray] = {}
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
        auto = (collar_elevation_offset_rad(position.height, self.character.collarbone_gain), 0.0)
        total = collar.angles() + np.array(auto)
        request = ArmPoseRequest(
            spine=posture.spine if side == "left" else posture.spine.mirrored(),
            collar_rad=(float(total[0]), float(total[1])),
            height=position.height,
            distance=position.distance,
            radial=position.radial,
            swivel_rad=self.character.space.swivel_rad[position.inclination],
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
        self.plan.meta.append(RequestMeta(where, side, auto))
        return len(self.plan.requests) - 1

    def _requests_forsides_of(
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
                f"{where} ({'LH' if s == 'left' else 'RH'})",
                s,
                position,
                posture,
                collars[s],
                orientation,
                raise_m=raise_m,
                after=after,
            )
            for s in sides
        }
        if len(sides) == 2:
            self.plan.pairs.append(
                HandPair(out["left"], out["right"], position.hand_separation, entry.hands_touch)
            )
        return out

    # ---- keys -------------------------------------------------------------------------------

    def _keys(self, side: Side) -> list[ArmKey]:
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
        self._keys(side).append(ArmKey(arrive_s, pose, None, transition, progressive))
        exact = self.plan.requests[pose].elbow_offset_rad == 0.0
        self.plan.arrivals.append(Arrival(arrive_s, pose, exact))
        if arrive_s < end_s - 1e-6:
            self._keys(side).append(ArmKey(end_s, pose, None, EASE_IN_OUT))

    def _travel_m(self, side: Side, to_request: int) -> float | None:
        """How far the wrist travels from the side's last key to a request's target (canonical
        frame, before 2H separation), for §6.6's shortening where a phase cannot reach its pose;
        None when the timing does not ask (no `reach` model)."""
        if self.timing.reach is None:
            return None
        last = self._keys(side)[-1]
        start = (
            self._request_wrist(last.pose)
            if last.pose is not None
            else self._rest_wrist(last.rest or self.character.initial_rest)
        )
        return float(np.linalg.norm(self._request_wrist(to_request) - start))

    def _request_wrist(self, index: int) -> FloatArray:
        if index not in self._wrists:
            request = [self.plan.requests[index]]
            torso = request_torso(self.character, request)
            self._wrists[index] = request_targets(self.character, request, torso)[0]
        return self._wrists[index]

    def _rest_wrist(self, pose: RestPose) -> FloatArray:
        """A rest pose's wrist: forward kinematics of the default torso with the rest angles
        (left arm, the canonical frame of the requests)."""
        if pose not in self._rest_wrists:
            character = self.character
            angles = np.zeros(character.dof_limits_rad.shape[0])
            angles[list(character.arm_dof_indices("left"))] = character.rest_poses[pose]
            sp, ch = character.default_posture.spine.joint_angles(character.spine_lower_share)
            for k, dof in enumerate(("axial", "flexion", "lateral")):
                angles[character.dof_index(f"spine.{dof}")] = sp[k]
                angles[character.dof_index(f"chest.{dof}")] = ch[k]
            root = np.array(character.skeleton.rest_positions_w[0])
            root[2] -= character.pelvis_drop_m
            skeleton = character.skeleton
            pos, _ = skeleton.forward_kinematics(skeleton.local_rotations(angles), root)
            self._rest_wrists[pose] = np.asarray(pos[skeleton.joint_index("leftHand")])
        return self._rest_wrists[pose]

    def _fingers(self, side: Side, time_s: float, angles: FloatArray | None) -> None:
        self.plan.finger_keys[side].append(FingerKey(time_s, angles))

    # ---- gestures ---------------------------------------------------------------------------

    def gesture(self, g: Gesture, gt: GestureTiming) -> None:
        entry = self.lexicon.get(g.lexeme)
        sides = sides_of(g.handedness)
        variant = entry.choose_posture(self.rng)
        if g.handedness is Handedness.LH:
            variant = variant.mirrored()
        posture = self.character.default_posture + variant
        collars = {
            s: self.character.default_posture.collar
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
            reqs = self._requests_forsides_of(
                sides,
                f"{where} hold",
                g.hold.position,
                posture,
                collars,
                entry.end_orientation,
                entry,
            )
            # an independent hold needs its prep, however short the scripted time for it
            arrival = max(gt.arrival_s, gt.prep_start_s + MIN_PREP_S)
            for s in sides:
                self._arrive(
                    s, gt.prep_start_s, arrival, reqs[s], EASE_IN_OUT, max(prep_short, MIN_PREP_S)
                )
        else:
            self._stroke_gesture(g, gt, entry, sides, posture, collars, has_prep, prep_short)

        finger_time = gt.arrival_s if has_prep else (gt.stroke_ends_s or (gt.end_s,))[0]
        for s in sides:
            self._fingers(s, gt.prep_start_s, None)
            self._fingers(s, finger_time, shape)
        self.plan.posture_keys.append(PostureKey(gt.prep_start_s, None))
        self.plan.posture_keys.append(PostureKey(finger_time, posture))
        dofs = [i for s in sides for i in self._arm_and_hand_dofs(s)]
        # §6.6 / Table VI: preparation and holds at the working tension, strokes at the lexicon's
        self.plan.tension.append(
            TensionSpan(gt.prep_start_s, gt.end_s, tuple(dofs), Tension.MEDIUM)
        )
        if gt.stroke_start_s is not None and gt.stroke_ends_s:
            self.plan.tension.append(
                TensionSpan(
                    gt.stroke_start_s,
                    gt.stroke_ends_s[-1],
                    tuple(dofs),
                    entry.tension,
                    tuple(gt.stroke_ends_s[:-1]),
                )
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
        start = self._requests_forsides_of(
            sides,
            f"{where} stroke start",
            stroke.start_position,
            posture,
            collars,
            entry.start_orientation,
            entry,
            raise_m=downbeat,
        )
        end = self._requests_forsides_of(
            sides,
            f"{where} stroke end",
            stroke.end_position,
            posture,
            collars,
            entry.end_orientation,
            entry,
        )
        t0 = gt.stroke_start_s
        ends = gt.stroke_ends_s
        progressive = entry.progressive is not None
        for s in sides:
            circle_start = t0
            if has_prep:
                short = prep_short
                travel = self._travel_m(s, start[s])
                if travel is not None:
                    short = self.timing.prep_duration(gt.arrival_s - gt.prep_start_s,
                                                      ends[0] - t0, travel)  # fmt: skip
                self._arrive(s, gt.prep_start_s, t0, start[s], EASE_IN_OUT, short)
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
                    ProgressiveSpec(s, circle_start, ends[-1], start[s], end[s], len(ends), entry)
                )
                self._keys(s).append(
                    ArmKey(ends[-1], end[s], None, EASE_IN_OUT, len(self.plan.progressives) - 1)
                )
                continue
            before = self._keys(s)[-1]
            warp = entry.stroke_warp_exponent
            d_s = ends[0] - t0
            stroke_s = self.timing.stroke_duration(d_s)
            self._arrive(s, t0, ends[0], end[s], warped_ease(warp), stroke_s)
            if g.stroke.trajectory.value == "curved":  # type: ignore[union-attr]
                self.plan.curves.append(
                    CurveSpec(
                        s,
                        t0,
                        min(ends[0], t0 + stroke_s),
                        before,
                        end[s],
                        warp,
                    )
                )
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
                stroke_pose = limit_after_stroke(
                    stroke_pose, prep_pose, at.stroke_end_s - at.prep_end_s
                )
            label = f"{where} after-stroke {i + 1}"
            prep_req = self._requests_forsides_of(
                sides,
                f"{label} prep",
                stroke.end_position,
                posture,
                collars,
                entry.end_orientation,
                entry,
                after=prep_pose,
            )
            stroke_req = (
                end
                if stroke_pose.is_zero
                else self._requests_forsides_of(
                    sides,
                    f"{label} stroke",
                    stroke.end_position,
                    posture,
                    collars,
                    entry.end_orientation,
                    entry,
                    after=stroke_pose,
                )
            )
            d_p = at.prep_end_s - at.hold_end_s
            d_s = at.stroke_end_s - at.prep_end_s
            for s in sides:
                self._arrive(
                    s,
                    at.hold_end_s,
                    at.prep_end_s,
                    prep_req[s],
                    EASE_IN_OUT,
                    self.timing.prep_duration(d_p, d_s, self._travel_m(s, prep_req[s])),
                )
                self._arrive(
                    s,
                    at.prep_end_s,
                    at.stroke_end_s,
                    stroke_req[s],
                    warped_ease(entry.stroke_warp_exponent),
                    self.timing.stroke_duration(d_s),
                )

    def retraction(self, start_s: float, end_s: float, pose: RestPose) -> None:
        if end_s - start_s < MIN_RETRACTION_S:
            return
        for s in SIDES:
            self._hold(s, start_s)
            self._keys(s).append(ArmKey(end_s, None, pose))
            self._fingers(s, start_s, None)
            self._fingers(s, end_s, self.hands.relaxed_rad)
        self.plan.posture_keys.append(PostureKey(start_s, None))
        self.plan.posture_keys.append(PostureKey(end_s, self.character.default_posture))
        self.plan.retractions.append(RetractionSpan(start_s, end_s, pose))

    def _arm_and_hand_dofs(self, side: Side) -> tuple[int, ...]:
        return self.arm_hand_dofs[side]


# ---- solving and emitting ------------------------------------------------------------------


def solve_key_poses(planner: KeyCollector) -> ArmPoses | None:
    plan = planner.plan
    if not plan.requests:
        return None
    character = planner.character
    torso = request_torso(character, plan.requests)
    after = after_offsets_w(plan.requests, torso)
    targets = request_targets(character, plan.requests, torso) - after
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
    return solve_arm_poses(character, plan.requests, targets + after, torso)
