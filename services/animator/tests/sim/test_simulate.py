"""Stepping: gravity-compensated poses hold still, blow-ups are errors, runs are repeatable."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.sim.characters import CharacterSim
from animator.sim.errors import DynamicSimulationError
from animator.sim.schedule import ControlSchedule, build_schedule
from animator.sim.simulate import (
    STEPS_PER_CONTROL,
    control_times_s,
    initial_state_at,
    simulate,
    simulate_targets,
)
from animator.sim.targets import Move, minimum_jerk_targets
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, ANIMATOR_PROBLEMS).status


STEADY_ERROR_LIMIT_DEG = 0.5


def _hold(sim: CharacterSim, pose: np.ndarray, duration_s: float, **kw: object) -> np.ndarray:
    times = control_times_s(duration_s, sim.model.timestep_s)
    targets = minimum_jerk_targets(times, pose, [], **kw)  # type: ignore[arg-type]
    trajectory = simulate_targets(sim.model, sim.gains, targets)
    return sim.model.hinge_angles(trajectory.qpos)


def test_a_static_pose_is_held_with_under_half_a_degree_of_error(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    """Gravity compensation (the paper's C): steady state lands on the desired pose."""
    angles = _hold(sim, reference_pose, 2.0)
    error_deg = np.degrees(np.abs(angles[-25:] - reference_pose))  # the last 0.25 s
    worst = int(np.argmax(error_deg.max(axis=0)))
    assert error_deg.max() < STEADY_ERROR_LIMIT_DEG, sim.model.skeleton.dofs[worst].full_name


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_poses_across_the_ranges_are_held_too(sim: CharacterSim, seed: int) -> None:
    """No pose is statically unstable (e.g. a palm-up hand above the supination axis): every
    DOF's spring is stiffer than gravity's lever on it."""
    skeleton = sim.model.skeleton
    limits = skeleton.dof_limits_rad
    generator = np.random.default_rng(seed)
    middle, half = limits.mean(axis=1), 0.5 * (limits[:, 1] - limits[:, 0])
    pose = middle + 0.8 * half * generator.uniform(-1.0, 1.0, middle.shape)
    legs = np.array([p == "legs" for p in sim.model.dof_body_part])
    pose[legs] = np.clip(0.0, limits[legs, 0], limits[legs, 1])  # stand on the welded feet
    angles = _hold(sim, pose, 2.0)
    error_deg = np.degrees(np.abs(angles[-25:] - pose))
    worst = int(np.argmax(error_deg.max(axis=0)))
    assert error_deg.max() < STEADY_ERROR_LIMIT_DEG, skeleton.dofs[worst].full_name


def test_without_compensation_gravity_would_pull_the_pose_away(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    """The same springs without the feed-forward sag by degrees: the test above can fail."""
    times = control_times_s(1.0, sim.model.timestep_s)
    targets = minimum_jerk_targets(times, reference_pose, [])
    schedule = build_schedule(sim.model, sim.gains, targets, STEPS_PER_CONTROL)
    uncompensated = ControlSchedule(
        STEPS_PER_CONTROL,
        np.broadcast_to(reference_pose, schedule.setpoint_rad.shape).copy(),
        schedule.stiffness_nm,
        schedule.damping_nms,
    )
    qpos = sim.model.qpos_from(reference_pose, targets.root_position_w[0], targets.root_quat[0])
    trajectory = simulate(sim.model, uncompensated, initial_state_at(sim.model, qpos))
    error_deg = np.degrees(np.abs(sim.model.hinge_angles(trajectory.qpos[-1]) - reference_pose))
    assert error_deg.max() > 5 * STEADY_ERROR_LIMIT_DEG


def test_an_absurd_gain_is_reported_with_time_and_joint(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    times = control_times_s(1.0, sim.model.timestep_s)
    targets = minimum_jerk_targets(times, reference_pose, [])
    schedule = build_schedule(sim.model, sim.gains, targets, STEPS_PER_CONTROL)
    dof = sim.model.skeleton.dof_index("leftIndexDistal.flexion")
    stiffness = schedule.stiffness_nm.copy()
    stiffness[25:, dof] = 1e6  # explicit spring far past the timestep's stability limit
    broken = ControlSchedule(STEPS_PER_CONTROL, schedule.setpoint_rad, stiffness,
                             schedule.damping_nms)  # fmt: skip
    qpos = sim.model.qpos_from(reference_pose, targets.root_position_w[0], targets.root_quat[0])
    with pytest.raises(DynamicSimulationError) as caught:
        simulate(sim.model, broken, initial_state_at(sim.model, qpos))
    error = caught.value
    period = STEPS_PER_CONTROL * sim.model.timestep_s
    assert 25 * period <= error.time_s <= 1.0
    # the finger, or a joint of its chain that the blow-up reached within the control interval
    skeleton = sim.model.skeleton
    chain, j = [], skeleton.joint_index("leftIndexDistal")
    while j > 0:
        chain.append(skeleton.joints[j].name)
        j = skeleton.joints[j].parent
    assert error.joint.split(".")[0] in chain
    assert http_status(error) == 422
    assert error.extensions["joint"] == error.joint
    assert f"{error.time_s:.3f}" in error.detail


def test_an_impulse_is_caught_even_when_mujoco_resets_the_state(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    """A huge initial velocity makes MuJoCo flag bad accelerations and silently reset mjData;
    the warning counters (not a NaN check) catch it, naming the DOF."""
    times = control_times_s(0.5, sim.model.timestep_s)
    targets = minimum_jerk_targets(times, reference_pose, [])
    schedule = build_schedule(sim.model, sim.gains, targets, STEPS_PER_CONTROL)
    qpos = sim.model.qpos_from(reference_pose, targets.root_position_w[0], targets.root_quat[0])
    start = initial_state_at(sim.model, qpos)
    qvel = np.zeros(sim.model.model.nv)
    dof = sim.model.skeleton.dof_index("rightLowerArm.flexion")
    qvel[sim.model.dof_adr[dof]] = 1e160
    kicked = replace(start, qvel=qvel)
    with pytest.raises(DynamicSimulationError) as caught:
        simulate(sim.model, schedule, kicked)
    assert "mjWARN_BAD" in caught.value.reason
    assert caught.value.time_s <= 0.05


def test_a_runaway_velocity_trips_the_energy_guard(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    times = control_times_s(0.5, sim.model.timestep_s)
    targets = minimum_jerk_targets(times, reference_pose, [])
    schedule = build_schedule(sim.model, sim.gains, targets, STEPS_PER_CONTROL)
    qpos = sim.model.qpos_from(reference_pose, targets.root_position_w[0], targets.root_quat[0])
    start = initial_state_at(sim.model, qpos)
    qvel = np.zeros(sim.model.model.nv)
    dof = sim.model.skeleton.dof_index("head.axial")
    qvel[sim.model.dof_adr[dof]] = 400.0  # finite, but ~23 000 °/s
    kicked = replace(start, qvel=qvel)
    with pytest.raises(DynamicSimulationError) as caught:
        simulate(sim.model, schedule, kicked)
    assert caught.value.joint.startswith(("head", "neck"))


def test_the_same_targets_give_the_same_bytes(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    dof = sim.model.skeleton.dof_index("leftLowerArm.flexion")
    times = control_times_s(1.0, sim.model.timestep_s)
    move = Move(0.2, 0.5, {dof: reference_pose[dof] + 0.6})
    runs = [
        simulate_targets(sim.model, sim.gains,
                         minimum_jerk_targets(times, reference_pose, [move])).qpos.tobytes()
        for _ in range(2)
    ]  # fmt: skip
    assert runs[0] == runs[1]
