"""Eq. 10, its position-actuator form, the compensating gains C and Table IX (§6.6)."""

from __future__ import annotations

import mujoco
import numpy as np

from animator.sim.characters import CharacterSim
from animator.sim.control import (
    SpringGains,
    antagonistic_torque,
    compensating_gains,
    equilibrium_rad,
    table_ix_gains,
)
from animator.sim.gravity import holding_torques
from animator.sim.schedule import build_schedule, track_gains
from animator.sim.targets import ControlTargets

SEED = 3


def _random_gains(generator: np.random.Generator, n: int) -> SpringGains:
    return SpringGains(k_high=generator.uniform(-5, 20, n), k_low=generator.uniform(0.5, 20, n))


def test_eq10_is_a_spring_of_stiffness_tension_around_the_equilibrium() -> None:
    generator = np.random.default_rng(SEED)
    n = 500
    gains = _random_gains(generator, n)
    low = generator.uniform(-2, 0, n)
    high = low + generator.uniform(0.2, 3, n)
    angle = generator.uniform(-3, 3, n)
    velocity = generator.uniform(-5, 5, n)
    damping = generator.uniform(0, 3, n)
    eq10 = antagonistic_torque(gains, damping, low, high, angle, velocity)
    position_form = gains.tension * (equilibrium_rad(gains, low, high) - angle) - damping * velocity
    np.testing.assert_allclose(eq10, position_form, rtol=1e-10, atol=1e-10)


def test_mujoco_position_actuators_produce_eq10(sim: CharacterSim) -> None:
    """kp = T, kv = k_d, ctrl = θ_eq in the model gives eq. 10's torque at any state."""
    model = sim.model
    m = model.fresh_model()
    d = mujoco.MjData(m)
    generator = np.random.default_rng(SEED)
    limits = model.skeleton.dof_limits_rad
    n = model.dof_count
    gains = SpringGains(k_high=generator.uniform(0.5, 30, n), k_low=generator.uniform(0.5, 30, n))
    damping = generator.uniform(0, 2, n)
    angle = generator.uniform(limits[:, 0], limits[:, 1])
    velocity = generator.uniform(-3, 3, n)
    ids = model.actuator_id
    m.actuator_gainprm[ids, 0] = gains.tension
    m.actuator_biasprm[ids, 1] = -gains.tension
    m.actuator_biasprm[ids, 2] = -damping
    d.ctrl[ids] = equilibrium_rad(gains, limits[:, 0], limits[:, 1])
    d.qpos[model.qpos_adr] = angle
    d.qvel[model.dof_adr] = velocity
    mujoco.mj_forward(m, d)
    expected = antagonistic_torque(gains, damping, limits[:, 0], limits[:, 1], angle, velocity)
    np.testing.assert_allclose(d.actuator_force[ids], expected, rtol=1e-9, atol=1e-9)


def test_compensating_gains_balance_the_holding_torque_at_the_desired_angle() -> None:
    generator = np.random.default_rng(SEED)
    n = 300
    low = generator.uniform(-2, 0, n)
    high = low + generator.uniform(0.2, 3, n)
    desired = generator.uniform(low, high)
    tension = generator.uniform(0.01, 50, n)
    hold = generator.normal(size=n) * 5
    gains = compensating_gains(desired, tension, hold, low, high)
    np.testing.assert_allclose(gains.tension, tension, rtol=1e-12)
    # at rest on the desired angle the springs deliver exactly the holding torque
    torque = antagonistic_torque(gains, np.zeros(n), low, high, desired, np.zeros(n))
    np.testing.assert_allclose(torque, hold, rtol=1e-9, atol=1e-9)
    # and without gravity the equilibrium is the desired angle itself
    free = compensating_gains(desired, tension, np.zeros(n), low, high)
    np.testing.assert_allclose(equilibrium_rad(free, low, high), desired, atol=1e-12)


def test_table_ix_tracks_sum_to_the_desired_angle_under_gravity(
    sim: CharacterSim, reference_pose: np.ndarray
) -> None:
    """Main track = C(θ_main), offset = C(θ_main + θ_offset) − C(θ_main): the summed gains hold
    the summed pose against gravity, the main gains alone hold the main pose, and the offset
    layer adds no tension (§6.6: 'we add the gains')."""
    model = sim.model
    generator = np.random.default_rng(SEED)
    n_frames = 6
    limits = model.skeleton.dof_limits_rad
    times = np.arange(n_frames, dtype=np.float64) * 0.05 + 0.005  # gravity is sampled every 50 ms
    main = reference_pose + generator.uniform(-0.1, 0.1, (n_frames, model.dof_count))
    offset = generator.uniform(-0.15, 0.15, (n_frames, model.dof_count))
    main = np.clip(main, limits[:, 0] + 0.2, limits[:, 1] - 0.2)
    targets = ControlTargets(
        times_s=times,
        main_rad=main,
        offset_rad=offset,
        tension_scale=generator.uniform(0.5, 1.8, main.shape),
        relaxed=np.zeros(main.shape),
        root_position_w=np.tile(model.skeleton.rest_positions_w[0], (n_frames, 1)),
        root_quat=np.tile([1.0, 0.0, 0.0, 0.0], (n_frames, 1)),
    )
    split = track_gains(model, sim.gains, targets)
    low, high = limits[:, 0], limits[:, 1]
    zeros = np.zeros_like(main)
    hold_full = holding_torques(model, main + offset, targets.root_position_w, targets.root_quat)
    hold_main = holding_torques(model, main, targets.root_position_w, targets.root_quat)
    total = antagonistic_torque(split.total, zeros, low, high, main + offset, zeros)
    np.testing.assert_allclose(total, hold_full, rtol=1e-9, atol=1e-9)
    main_only = antagonistic_torque(split.main, zeros, low, high, main, zeros)
    np.testing.assert_allclose(main_only, hold_main, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(split.offset.tension, 0.0, atol=1e-9)
    # the simulator drives the DOFs with exactly the summed gains
    schedule = build_schedule(model, sim.gains, targets, 2)
    np.testing.assert_allclose(schedule.stiffness_nm, split.total.tension, rtol=1e-12)
    np.testing.assert_allclose(schedule.setpoint_rad, equilibrium_rad(split.total, low, high),
                               rtol=1e-9, atol=1e-6)  # fmt: skip


def test_table_ix_rule_matches_the_papers_start_and_end_forms() -> None:
    """Table IX, written out: initial gains use θ − θ_offset for the main track, end gains
    θ_main; both splits are the same function of (main part, summed angle)."""
    generator = np.random.default_rng(SEED)
    n = 50
    low, high = -np.ones(n), np.ones(n) * 2
    theta = generator.uniform(-0.5, 1.5, n)
    theta_offset = generator.uniform(-0.3, 0.3, n)
    tension = generator.uniform(1, 10, n)
    g = generator.normal(size=n)
    initial = table_ix_gains(theta - theta_offset, theta_offset, tension, g, g, low, high)
    c_theta = compensating_gains(theta, tension, g, low, high)
    c_main = compensating_gains(theta - theta_offset, tension, g, low, high)
    np.testing.assert_allclose(initial.main.k_high, c_main.k_high)
    np.testing.assert_allclose(initial.offset.k_high, c_theta.k_high - c_main.k_high)
    np.testing.assert_allclose(initial.offset.k_low, c_theta.k_low - c_main.k_low)
