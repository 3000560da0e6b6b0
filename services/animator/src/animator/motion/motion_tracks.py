"""The planned motion (paper §6.1): DOF tracks, offset layers, ball-joint and non-DOF tracks.

Every keyed DOF has a main track; offset layers (body rotation, automatic collar offsets,
curved-path and progressive offsets) are summed onto it. The shoulders' ball joints are
quaternion tracks. Non-DOF tracks drive the real-time processes: the gaze target (look-at IK,
§6.3) and the pelvis / balance point (lower-body IK keeping the feet planted, §6.3.1). Sampling
evaluates every track at every frame at once, then runs the two processes vectorized.

For the dynamic path (§6.6, Table IX) `desired_angles` gives the main-track and offset-layer
parts of every hinge DOF separately, `tension` the per-DOF tension over time, and
`retractions` the spans in which the hands relax.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.character.character import Character
from animator.lexicon.animation_lexicon import Tension
from animator.motion.local_rotations import local_rotations
from animator.motion.packed import PackedQuaternionTracks, PackedScalarTracks
from animator.motion.sampled import Marker, SampledMotion
from animator.poses.gaze import look_at
from animator.poses.leg_ik import solve_leg
from animator.quaternion import FloatArray
from animator.rotations import axis_angle, decompose, hinge_chain, wrap_near
from gesture_schemas.enums import RestPose

ROOT_TRACKS: Final = ("yaw", "roll", "drop", "shift_x", "shift_y")
"""Non-DOF pelvis tracks: yaw and roll (rad), drop below the default height and the balance
point's horizontal shift (m)."""
GAZE_TRACKS: Final = ("x", "y", "z")
"""The look-at target in world coordinates (m)."""


@dataclass(frozen=True)
class TensionSpan:
    """From `start_s` to `end_s` the listed DOFs have `tension` (later spans win)."""

    start_s: float
    end_s: float
    dof_indices: tuple[int, ...]
    tension: Tension
    inner_stroke_ends_s: tuple[float, ...] = ()
    """A stroke span's stroke ends before its last (the main stroke's end and every
    after-stroke's end but the last, §6.5): each repetition's end, where the dynamic mode's
    lead warp puts an anchor of its own (`animator.sim.lead_warp`)."""


@dataclass(frozen=True)
class RetractionSpan:
    """A retraction to a rest pose (§3, rule 6); the hands relax during it (§6.6)."""

    start_s: float
    end_s: float
    pose: RestPose


@dataclass(frozen=True)
class PlanDiagnostic:
    """Something the planner had to adapt, e.g. a target out of reach."""

    where: str
    """Which gesture and key, e.g. `units[0].gestures[1] stroke end (RH)`."""
    what: str


@dataclass(frozen=True)
class KeyPose:
    """A solved arm pose and the time its key is reached (for inspection and tests)."""

    time_s: float
    side: str
    where: str
    target_w: FloatArray
    """(3,) wrist target in the body frame: world coordinates with the body unrotated."""
    wrist_w: FloatArray
    """(3,) wrist position the arm IK reached (same frame)."""
    out_of_reach: bool
    exact: bool
    """False where later offsets move the wrist off the IK solution (after-stroke elbow bends,
    the circle of a progressive)."""


@dataclass(frozen=True)
class DesiredAngles:
    """Desired hinge angles over time split into main track and offsets (Table IX)."""

    times_s: FloatArray
    """(T,)"""
    main_rad: FloatArray
    """(T, D) main-track values (and the values of the real-time processes: legs, gaze)."""
    offset_rad: FloatArray
    """(T, D) sum of the offset layers; main + offset is the desired angle."""
    root_position_w: FloatArray
    """(T, 3) pelvis position the lower-body IK assumed."""
    root_rotation_w: FloatArray
    """(T, 4) pelvis orientation."""


@dataclass(frozen=True)
class MotionTracks:
    """Keyed motion of one character, ready to sample at any frame rate."""

    character: Character
    duration_s: float
    main: PackedScalarTracks
    main_dofs: NDArray[np.int64]
    """(M,) hinge-DOF index of each main track."""
    offsets: PackedScalarTracks | None
    offset_dofs: NDArray[np.int64]
    """(O,) hinge-DOF index of each offset track (several layers may target one DOF)."""
    offset_layers: tuple[str, ...]
    """Layer name of each offset track."""
    upper_arms: PackedQuaternionTracks
    upper_arm_joints: tuple[int, int]
    """Joint indices of the left and right `UpperArm` (ball joints)."""
    root: PackedScalarTracks
    """ROOT_TRACKS."""
    gaze: PackedScalarTracks
    """GAZE_TRACKS."""
    tension_spans: tuple[TensionSpan, ...]
    retractions: tuple[RetractionSpan, ...]
    markers: tuple[Marker, ...]
    diagnostics: tuple[PlanDiagnostic, ...]
    key_poses: tuple[KeyPose, ...] = ()

    # ---- frames ---------------------------------------------------------------------------

    def frame_times(self, fps: int) -> FloatArray:
        """(T,) frame times k / fps covering the clip."""
        if fps < 1:
            raise ValueError(f"fps must be >= 1, got {fps}")
        count = int(np.floor(self.duration_s * fps + 1e-9)) + 1
        return np.arange(count, dtype=np.float64) / fps

    # ---- sampling -------------------------------------------------------------------------

    def _evaluate(self, times: FloatArray, shoulder_hinges: bool = True) -> _Evaluated:
        skeleton = self.character.skeleton
        n_dof = self.character.dof_limits_rad.shape[0]
        t = times.shape[0]
        main = np.zeros((t, n_dof))
        main[:, self.main_dofs] = self.main.sample(times).T
        offset = np.zeros((t, n_dof))
        if self.offsets is not None:
            _sum_layers(offset, self.offset_dofs, self.offsets.sample(times))
        total = main + offset

        yaw, roll, drop, shift_x, shift_y = self.root.sample(times)
        root_rot = axis_angle(np.array([0.0, 0.0, 1.0]), yaw) @ axis_angle(
            np.array([1.0, 0.0, 0.0]), roll
        )
        root_pos = np.broadcast_to(skeleton.rest_positions_w[0], (t, 3)).copy()
        root_pos[:, 0] += shift_x
        root_pos[:, 1] += shift_y
        root_pos[:, 2] -= self.character.pelvis_drop_m + drop

        arms = self.upper_arms.sample(times)  # (2, T, 4)

        # look-at (§6.3): chest frame from the pelvis and the spine's summed tracks
        spine = skeleton.joints[skeleton.joint_index("spine")]
        chest = skeleton.joints[skeleton.joint_index("chest")]
        neck = skeleton.joints[skeleton.joint_index("neck")]
        slices = skeleton.dof_slices()
        r_spine = root_rot @ hinge_chain(
            np.array([d.axis for d in spine.dofs]), total[:, slices["spine"]]
        )
        r_chest = r_spine @ hinge_chain(
            np.array([d.axis for d in chest.dofs]), total[:, slices["chest"]]
        )
        neck_w = (
            root_pos
            + root_rot @ np.array(spine.offset_m)
            + r_spine @ np.array(chest.offset_m)
            + r_chest @ np.array(neck.offset_m)
        )
        gaze_target = self.gaze.sample(times).T
        gaze = look_at(self.character, r_chest, neck_w, gaze_target)
        for name, value in (
            ("neck.axial", gaze.neck_axial_rad),
            ("head.axial", gaze.head_axial_rad),
            ("head.flexion", gaze.head_flexion_rad),
        ):
            k = self.character.dof_index(name)
            main[:, k] = value - offset[:, k]
            total[:, k] = value

        # balance (§6.3.1): legs solved so the feet stay where they stand
        worst = 0.0
        for side in ("left", "right"):
            ankle, foot_rot = self._foot(side)
            leg = solve_leg(skeleton, side, root_rot, root_pos, ankle, foot_rot)
            for joint, values in (
                (f"{side}UpperLeg", leg.hip_rad),
                (f"{side}LowerLeg", leg.knee_rad[:, None]),
                (f"{side}Foot", leg.ankle_rad),
            ):
                sl = slices[joint]
                main[:, sl] = values - offset[:, sl]
                total[:, sl] = values
            worst = max(worst, float(leg.overreach_m.max(initial=0.0)))

        # shoulder ball joints: hinge angles of the quaternions (for limits and the dynamic path;
        # sampling a clip uses the quaternions themselves)
        limits = self.character.dof_limits_rad
        for a, j in enumerate(self.upper_arm_joints if shoulder_hinges else ()):
            ball = skeleton.joints[j]
            sl = slices[ball.name]
            axes = np.array([d.axis for d in ball.dofs])
            angles = decompose(quat.to_matrix(arms[a]), axes)
            angles = wrap_near(angles, limits[sl].mean(axis=1))
            main[:, sl] = angles - offset[:, sl]
            total[:, sl] = angles
        return _Evaluated(
            main, offset, total, root_pos, quat.from_matrix(root_rot), arms, worst, gaze_target
        )

    def _foot(self, side: str) -> tuple[FloatArray, FloatArray]:
        skeleton = self.character.skeleton
        ankle = np.array(skeleton.rest_positions_w[skeleton.joint_index(f"{side}Foot")])
        return ankle, np.eye(3)

    def pose_at(self, times_s: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Local rotations (T, J, 4) and root positions (T, 3) at arbitrary times."""
        local, ev = self._pose(np.asarray(times_s, dtype=np.float64))
        return local, ev.root_position

    def _pose(self, times: FloatArray) -> tuple[FloatArray, _Evaluated]:
        ev = self._evaluate(times, shoulder_hinges=False)
        local = local_rotations(self.character.skeleton, ev.total)
        local[:, 0] = ev.root_rotation
        for a, j in enumerate(self.upper_arm_joints):
            local[:, j] = ev.upper_arms[a]
        return local, ev

    def sample(self, fps: int) -> SampledMotion:
        """The motion at `fps` frames per second (all frames at once)."""
        local, ev = self._pose(self.frame_times(fps))
        return SampledMotion(
            skeleton=self.character.skeleton,
            fps=fps,
            local_rotations=local,
            root_position_w=ev.root_position,
            markers=self.markers,
            gaze_target_w=np.ascontiguousarray(ev.gaze_target_w),
        )

    def desired_angles(self, fps: int) -> DesiredAngles:
        """Main-track and offset parts of every hinge DOF at `fps` (for Table IX's gains)."""
        times = self.frame_times(fps)
        ev = self._evaluate(times)
        return DesiredAngles(times, ev.main, ev.offset, ev.root_position, ev.root_rotation)

    def tension(self, fps: int) -> NDArray[np.int8]:
        """(T, D) Tension per hinge DOF over time (MEDIUM where no span says otherwise)."""
        times = self.frame_times(fps)
        n_dof = self.character.dof_limits_rad.shape[0]
        out = np.full((times.shape[0], n_dof), int(Tension.MEDIUM), dtype=np.int8)
        for span in self.tension_spans:
            rows = (times >= span.start_s) & (times < span.end_s)
            out[np.ix_(rows, np.array(span.dof_indices))] = int(span.tension)
        return out

    def retraction_mask(self, fps: int) -> NDArray[np.bool_]:
        """(T,) True during retractions."""
        times = self.frame_times(fps)
        mask = np.zeros(times.shape[0], dtype=bool)
        for span in self.retractions:
            mask |= (times >= span.start_s) & (times < span.end_s)
        return mask


@dataclass(frozen=True)
class _Evaluated:
    main: FloatArray
    offset: FloatArray
    total: FloatArray
    root_position: FloatArray
    root_rotation: FloatArray
    upper_arms: FloatArray
    leg_overreach_m: float
    gaze_target_w: FloatArray
    """(T, 3) the look-at target (sampled once, for the IK and the clip)."""


def _sum_layers(out: FloatArray, dofs: NDArray[np.int64], values: FloatArray) -> None:
    """out[:, d] += every layer row of `values` that targets DOF d, in row order.

    out: (T, D); dofs: (O,); values: (O, T). The sums of `np.add.at(out.T, dofs, values)`
    (same order, same bits), as one fancy-indexed add per rank of repetition (the first layer
    of every DOF, then the second, ...) instead of numpy's slow unbuffered loop.
    """
    remaining = np.arange(dofs.shape[0])
    while remaining.size:
        _, first = np.unique(dofs[remaining], return_index=True)
        rows = remaining[first]
        out[:, dofs[rows]] += values[rows].T
        remaining = np.delete(remaining, first)
