"""Step the MuJoCo model through a control schedule, and refuse to hide a blow-up.

Integration: `implicitfast` at `mjcf.TIMESTEP_S` = 5 ms (see there). Solver: PGS. With 12 weld
rows and a handful of active joint limits the dual PGS solver costs ~2 µs a step where Newton's
primal Hessian factorization over 89 DOFs costs ~25 µs, for the same physics (both converge;
the constraint set is small and well conditioned).

Speed: the Python loop runs once per control interval (`steps_per_control` physics steps, one
`mj_step(m, d, nstep=k)` call in C), writes the interval's set points, kp and kv into the model
(`position` actuators: gainprm[0] = kp, biasprm[1] = -kp, biasprm[2] = -kv), and copies qpos
out. All targets are computed beforehand, vectorized (`animator.sim.schedule`).

Guards, after every control interval (DESIGN.md §5 "Physics never fails silently"):

* MuJoCo's warning counters (`mjWARN_BADQACC`, `BADQPOS`, `BADQVEL`, `BADCTRL`, `INERTIA`,
  `CNSTRFULL`, `CONTACTFULL`). On bad accelerations MuJoCo resets `mjData` and carries on, which
  a NaN check would never see; the counter (and its `lastinfo`, the DOF) does;
* a reset of the simulated time (the same automatic reset seen another way);
* NaN or infinite qpos;
* the energy guard: kinetic energy ½ q̇ᵀ M q̇ above `GuardLimits.kinetic_energy_j`, or any hinge
  faster than `hinge_speed_rad_s` — far above anything a gesturing person does.

Any of these raises `DynamicSimulationError(time_s, joint, detail)`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Final

import mujoco
import numpy as np

from animator.quaternion import FloatArray
from animator.sim.errors import DynamicSimulationError, TrackShapeError
from animator.sim.gain_table import GainTable
from animator.sim.model import SimModel
from animator.sim.schedule import ControlSchedule, build_schedule
from animator.sim.targets import ControlTargets
from service_common.cancellation import raise_if_cancelled

WATCHED_WARNINGS: Final = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADCTRL,
    mujoco.mjtWarning.mjWARN_INERTIA,
    mujoco.mjtWarning.mjWARN_CNSTRFULL,
    mujoco.mjtWarning.mjWARN_CONTACTFULL,
)
STEPS_PER_CONTROL: Final = 4
"""Physics steps per control interval: set points, kp and kv are updated every 20 ms (50 Hz,
the rate at which the planner's tracks are sampled), fine against gesture phases of 0.1 s and
more and against arms whose natural frequency is below 3 Hz; few enough Python round trips
(and control rows to precompute) to keep the whole simulation within 1.2x of bare stepping.
The physics timestep stays `mjcf.TIMESTEP_S` (5 ms) at every tension."""

CHECK_EVERY_CONTROLS: Final = 50
"""NaN, speed, energy and reset checks run over blocks of this many control intervals (1 s; the
block's checks cost ~0.2 ms, as much as a third of an interval's stepping); the warning counters
are read after every interval, and the speed and NaN checks name the first bad row of a block."""
_DOF_WARNINGS: Final = {
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
}


@dataclass(frozen=True)
class GuardLimits:
    """Thresholds of the energy guard."""

    kinetic_energy_j: float = 500.0
    """A 75 kg body moving as a whole at 3.6 m/s; gesturing stays below ~20 J."""
    hinge_speed_rad_s: float = 100.0
    """~5700 °/s; the fastest finger flicks are a few hundred °/s."""


@dataclass(frozen=True)
class InitialState:
    """Where the simulation starts: at rest in `qpos`, feet anchored where they are."""

    qpos: FloatArray = field(repr=False)
    """(nq,)"""
    anchor_position_w: FloatArray = field(repr=False)
    """(2, 3) world positions of the foot anchors (left, right)."""
    anchor_quat: FloatArray = field(repr=False)
    """(2, 4) world orientations of the foot anchors."""
    qvel: FloatArray | None = field(default=None, repr=False)
    """(nv,) initial velocities; None = at rest."""


@dataclass(frozen=True)
class Trajectory:
    """States at the control boundaries: row k is the state at k · control period."""

    control_period_s: float
    qpos: FloatArray = field(repr=False)
    """(N + 1, nq)"""

    @property
    def times_s(self) -> FloatArray:
        return np.arange(self.qpos.shape[0], dtype=np.float64) * self.control_period_s


def _dof_joint_name(model: SimModel, mujoco_dof: int) -> str:
    """Name of the skeleton DOF (`joint.dof`) at a MuJoCo dof address; the root's is `hips`."""
    matches = np.flatnonzero(model.dof_adr == mujoco_dof)
    if matches.size:
        return model.skeleton.dofs[int(matches[0])].full_name
    return model.skeleton.joints[0].name


def _qpos_joint_name(model: SimModel, qpos_index: int) -> str:
    matches = np.flatnonzero(model.qpos_adr == qpos_index)
    if matches.size:
        return model.skeleton.dofs[int(matches[0])].full_name
    return model.skeleton.joints[0].name


def initial_state_at(model: SimModel, qpos: FloatArray) -> InitialState:
    """An InitialState at rest in `qpos` with the foot anchors where its feet are."""
    m = model.fresh_model()
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    feet = model.body_id[model.foot_joint_index]
    return InitialState(
        qpos=np.array(qpos, dtype=np.float64),
        anchor_position_w=np.array(d.xpos[feet]),
        anchor_quat=np.array(d.xquat[feet]),
    )


def simulate(
    model: SimModel,
    schedule: ControlSchedule,
    initial: InitialState,
    *,
    limits: GuardLimits | None = None,
) -> Trajectory:
    """Run the schedule from `initial`; raises DynamicSimulationError on divergence."""
    guard = limits if limits is not None else GuardLimits()
    m = model.fresh_model()
    if schedule.setpoint_rad.shape[1] != model.dof_count:
        raise TrackShapeError(
            f"schedule has {schedule.setpoint_rad.shape[1]} DOFs, model has {model.dof_count}"
        )
    m.opt.solver = mujoco.mjtSolver.mjSOL_PGS
    d = mujoco.MjData(m)
    d.qpos[:] = initial.qpos
    if initial.qvel is not None:
        d.qvel[:] = initial.qvel
    if model.anchor_mocap_id.size:
        d.mocap_pos[model.anchor_mocap_id] = initial.anchor_position_w
        d.mocap_quat[model.anchor_mocap_id] = initial.anchor_quat

    # actuator order -> skeleton order, once, so that each interval is a plain row copy
    order = np.argsort(model.actuator_id)
    setpoint = np.ascontiguousarray(schedule.setpoint_rad[:, order])
    kp = np.ascontiguousarray(schedule.stiffness_nm[:, order])
    neg_kp = -kp
    neg_kv = np.ascontiguousarray(-schedule.damping_nms[:, order])
    gain_kp = m.actuator_gainprm[:, 0]
    bias_kp = m.actuator_biasprm[:, 1]
    bias_kv = m.actuator_biasprm[:, 2]
    gain_kp[:] = kp[0]
    bias_kp[:] = neg_kp[0]
    bias_kv[:] = neg_kv[0]
    d.ctrl[:] = setpoint[0]
    mujoco.mj_forward(m, d)

    steps = schedule.steps_per_control
    period_s = steps * float(m.opt.timestep)
    count = schedule.control_count
    qpos_out = np.empty((count + 1, m.nq))
    qpos_out[0] = d.qpos
    warning_counts = d.warning.number  # a live view of MuJoCo's counters
    count_nonzero = np.count_nonzero  # ~1 µs against ~6 µs of ndarray.any on the strided view
    if count_nonzero(warning_counts):
        _raise_first_warning(model, m, d, 0.0)
    # gains change only where tension changes (lexicon tension, relaxed hands)
    gains_change = np.zeros(count, dtype=bool)
    gains_change[1:] = np.any(kp[1:] != kp[:-1], axis=1) | np.any(neg_kv[1:] != neg_kv[:-1], axis=1)
    change_list = gains_change.tolist()
    ctrl = d.ctrl  # live views into mjData
    qpos = d.qpos
    step = mujoco.mj_step
    copy = np.copyto
    # row views made once: indexing a 2-D array per interval costs as much as the copy
    setpoint_rows = list(setpoint)
    record_rows = list(qpos_out[1:])
    block_start = 0
    for k in range(count):
        copy(ctrl, setpoint_rows[k])
        if change_list[k]:
            gain_kp[:] = kp[k]
            bias_kp[:] = neg_kp[k]
            bias_kv[:] = neg_kv[k]
        step(m, d, steps)
        copy(record_rows[k], qpos)
        if count_nonzero(warning_counts):
            _raise_first_warning(model, m, d, (k + 1) * period_s)
        if k + 1 - block_start >= CHECK_EVERY_CONTROLS or k + 1 == count:
            if abs(d.time - (k + 1) * period_s) > 0.5 * period_s:
                raise DynamicSimulationError(
                    (k + 1) * period_s, model.skeleton.joints[0].name, "MuJoCo reset the simulation"
                )
            _check_block(model, qpos_out, block_start, k + 1, period_s, guard)
            _check_energy(model, m, d, guard, (k + 1) * period_s)
            block_start = k + 1
            # Between blocks: stop if nobody waits for this clip any more.
            raise_if_cancelled()
    return Trajectory(control_period_s=period_s, qpos=qpos_out)


def _check_block(
    model: SimModel,
    qpos: FloatArray,
    start: int,
    end: int,
    period_s: float,
    guard: GuardLimits,
) -> None:
    """NaN and hinge-speed guard over the recorded states start..end (inclusive)."""
    block = qpos[start : end + 1]
    finite = np.isfinite(block)
    if not finite.all():
        row, col = (int(x[0]) for x in np.nonzero(~finite))
        raise DynamicSimulationError(
            (start + row) * period_s, _qpos_joint_name(model, col), "a joint angle became NaN"
        )
    speed = np.abs(np.diff(block[:, model.qpos_adr], axis=0)) / period_s  # (rows, D)
    if speed.size and speed.max() > guard.hinge_speed_rad_s:
        fast_row, fast_col = (
            int(i) for i in np.unravel_index(int(np.argmax(speed > guard.hinge_speed_rad_s)),
                                             speed.shape)
        )  # fmt: skip
        raise DynamicSimulationError(
            (start + fast_row + 1) * period_s,
            model.skeleton.dofs[fast_col].full_name,
            f"hinge speed {speed[fast_row, fast_col]:.1f} rad/s exceeds the guard "
            f"{guard.hinge_speed_rad_s:g} rad/s",
        )


def _raise_first_warning(
    model: SimModel, m: mujoco.MjModel, d: mujoco.MjData, time_s: float
) -> None:
    for warning in WATCHED_WARNINGS:
        if d.warning[warning].number:
            _raise_warning(model, m, d, warning, time_s)
    raise DynamicSimulationError(
        time_s, model.skeleton.joints[0].name, f"MuJoCo warnings {d.warning.number.tolist()}"
    )


def _raise_warning(
    model: SimModel, m: mujoco.MjModel, d: mujoco.MjData, warning: int, time_s: float
) -> None:
    info = int(d.warning[warning].lastinfo)
    name = mujoco.mjtWarning(warning).name
    if warning in _DOF_WARNINGS and 0 <= info < m.nv:
        joint = _dof_joint_name(model, info)
    else:
        joint = model.skeleton.joints[0].name
    raise DynamicSimulationError(time_s, joint, f"MuJoCo warning {name} (info {info})")


def _check_energy(
    model: SimModel, m: mujoco.MjModel, d: mujoco.MjData, guard: GuardLimits, time_s: float
) -> None:
    """Kinetic energy ½ q̇ᵀ M q̇ (M of the last step) against the guard."""
    momentum = np.empty(m.nv)
    mujoco.mj_mulM(m, d, momentum, d.qvel)
    energy = 0.5 * float(np.dot(d.qvel, momentum))
    if not energy <= guard.kinetic_energy_j:
        share = d.qvel * momentum
        raise DynamicSimulationError(
            time_s,
            _dof_joint_name(model, int(np.argmax(share))),
            f"kinetic energy {energy:.1f} J exceeds the guard {guard.kinetic_energy_j:g} J",
        )


def control_times_s(
    duration_s: float, timestep_s: float, steps_per_control: int = STEPS_PER_CONTROL
) -> FloatArray:
    """(N,) the midpoints of the control intervals that cover [0, duration_s].

    Targets are sampled at the midpoints, so the piecewise-constant set point is centred on
    the curve it follows rather than half an interval late.
    """
    period = timestep_s * steps_per_control
    count = max(1, int(np.ceil(duration_s / period - 1e-9)))
    return (np.arange(count, dtype=np.float64) + 0.5) * period


def simulate_targets(
    model: SimModel,
    gains: GainTable,
    targets: ControlTargets,
    *,
    steps_per_control: int = STEPS_PER_CONTROL,
    limits: GuardLimits | None = None,
) -> Trajectory:
    """Schedule and simulate `targets` (sampled at `control_times_s`) from rest in their first
    desired pose, the feet anchored where that pose puts them."""
    schedule = build_schedule(model, gains, targets, steps_per_control)
    qpos = model.qpos_from(targets.desired_rad[0], targets.root_position_w[0], targets.root_quat[0])
    return simulate(model, schedule, initial_state_at(model, qpos), limits=limits)
