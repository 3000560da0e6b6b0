"""The effects Table X credits to simulation, on synthetic minimum-jerk targets."""

from __future__ import annotations

import numpy as np
import pytest

from animator import quaternion as quat
from animator.character.character import ARM_DOFS, load_character
from animator.motion.sampled import SampledMotion
from animator.quaternion import FloatArray
from animator.sim.characters import CharacterSim
from animator.sim.dynamic import resample
from animator.sim.simulate import Trajectory, control_times_s, simulate_targets
from animator.sim.targets import ControlTargets, Move, minimum_jerk_targets
from gesture_schemas.enums import RestPose
from gesture_tools.sim.report import foot_drift_m, pendular_overshoot_m

FPS = 100


def _motions(sim: CharacterSim, targets: ControlTargets, trajectory: Trajectory,
             duration_s: float) -> tuple[SampledMotion, SampledMotion]:  # fmt: skip
    """(dynamic, kinematic) clips: the simulation and the targets themselves."""
    skeleton = sim.model.skeleton
    frames = np.arange(int(duration_s * FPS) + 1) / FPS
    angles, root_pos, root_quat = resample(sim.model, trajectory, frames)
    local = skeleton.local_rotations(angles)
    local[:, 0] = root_quat
    dynamic = SampledMotion(skeleton, FPS, local, root_pos)
    index = np.clip(np.searchsorted(targets.times_s, frames), 0, targets.times_s.shape[0] - 1)
    wanted = skeleton.local_rotations(targets.desired_rad[index])
    wanted[:, 0] = targets.root_quat[index]
    kinematic = SampledMotion(skeleton, FPS, wanted, targets.root_position_w[index])
    return dynamic, kinematic


def _at_side(pose: FloatArray, sim: CharacterSim, side: str) -> dict[int, float]:
    rest = load_character("default").rest_poses[RestPose.AT_SIDE]
    skeleton = sim.model.skeleton
    return {skeleton.dof_index(side + n): float(v) for n, v in zip(ARM_DOFS, rest, strict=True)}


def test_an_arm_dropped_to_the_side_swings_past_rest_like_a_pendulum(
    sim: CharacterSim, reference_pose: FloatArray
) -> None:
    """Table X: 'most obvious when a character drops his arm to his side, producing pendular
    motion'. The wrist passes its resting position and swings back; the kinematic clip,
    which eases in, never passes it."""
    duration = 3.5
    times = control_times_s(duration, sim.model.timestep_s)
    drop = Move(0.5, 0.75, _at_side(reference_pose, sim, "left"))
    targets = minimum_jerk_targets(times, reference_pose, [drop], tension_scale=0.5)
    trajectory = simulate_targets(sim.model, sim.gains, targets)
    dynamic, kinematic = _motions(sim, targets, trajectory, duration)
    swing = pendular_overshoot_m(dynamic, "left", after_s=0.5)
    assert swing > 0.01  # more than a centimetre past rest
    assert pendular_overshoot_m(kinematic, "left", after_s=0.5) < 1e-6
    # ...and it does come back: the wrist ends at rest
    wrist = dynamic.world_positions()[:, dynamic.skeleton.joint_index("leftHand")]
    rest = kinematic.world_positions()[-1, dynamic.skeleton.joint_index("leftHand")]
    assert np.linalg.norm(wrist[-1] - rest) < 0.01


def test_fast_arm_movements_deform_the_torso_slightly_and_the_feet_stay(
    sim: CharacterSim, reference_pose: FloatArray
) -> None:
    """Table X: 'Arm movements cause some force transference into the torso'. The spine's
    targets are constant, yet it moves a little while both arms swing; nothing falls."""
    duration = 2.0
    times = control_times_s(duration, sim.model.timestep_s)
    skeleton = sim.model.skeleton
    moves = []
    for k, t in enumerate((0.3, 0.6, 0.9, 1.2)):
        sign = 1.0 if k % 2 == 0 else -1.0
        angles = {}
        for side in ("left", "right"):
            dof = skeleton.dof_index(f"{side}UpperArm.swing_down_forward")
            angles[dof] = reference_pose[dof] - sign * 0.8
            elbow = skeleton.dof_index(f"{side}LowerArm.flexion")
            angles[elbow] = reference_pose[elbow] + sign * 0.5
        moves.append(Move(t, t + 0.25, angles))
    targets = minimum_jerk_targets(times, reference_pose, moves)
    trajectory = simulate_targets(sim.model, sim.gains, targets)
    dynamic, _ = _motions(sim, targets, trajectory, duration)
    spine = [skeleton.dof_index(n) for n in ("spine.flexion", "chest.flexion", "chest.axial")]
    spine_rad = sim.model.hinge_angles(trajectory.qpos)[:, spine]
    sway_deg = np.degrees(np.abs(spine_rad - reference_pose[spine]).max())
    assert 0.1 < sway_deg < 5.0
    assert foot_drift_m(dynamic) < 0.01
    hips = dynamic.root_position_w[:, 2]
    assert hips.max() - hips.min() < 0.02


def _finger_sag_deg(sim: CharacterSim, pose: FloatArray, relaxed: bool) -> float:
    """Mean flexion of the left fingers below their target at the end of a 1.2 s hold, degrees."""
    times = control_times_s(1.2, sim.model.timestep_s)
    spans = [(0.0, 10.0)] if relaxed else []
    targets = minimum_jerk_targets(
        times,
        pose,
        [],
        relaxed_spans_s=spans,
        relax_blend_s=0.2,
        relaxed_dofs=sim.model.finger_dof_mask,
    )
    trajectory = simulate_targets(sim.model, sim.gains, targets)
    skeleton = sim.model.skeleton
    flex = [i for i, d in enumerate(skeleton.dofs)
            if d.joint.startswith("left") and d.name == "flexion" and sim.model.finger_dof_mask[i]
            and "Thumb" not in d.joint]  # fmt: skip
    final = sim.model.hinge_angles(trajectory.qpos[-1])
    return float(np.degrees(np.mean(final[flex] - pose[flex])))


def test_gravity_shapes_relaxed_hands_by_the_palms_orientation(
    sim: CharacterSim, reference_pose: FloatArray
) -> None:
    """Table X: 'Gravity will vary the relaxed hand-shape based on the orientation of the
    palm whereas kinematic hands remain stiff.' With the arm horizontal, relaxed fingers curl
    under a palm facing down and open up over a palm facing up; tense hands hold."""
    skeleton = sim.model.skeleton
    pose = reference_pose.copy()
    for name in ("leftUpperArm.swing_down_forward", "leftLowerArm.flexion"):
        pose[skeleton.dof_index(name)] = 0.0  # the T-pose arm: horizontal
    sag = {}
    for palm, (twist_deg, supination_deg) in {"down": (0.0, 0.0), "up": (-90.0, 90.0)}.items():
        p = pose.copy()
        p[skeleton.dof_index("leftUpperArm.twist")] = np.radians(twist_deg)
        p[skeleton.dof_index("leftLowerArm.supination")] = np.radians(supination_deg)
        local = skeleton.local_rotations(p)
        _, rotations = skeleton.forward_kinematics(local, skeleton.rest_positions_w[0])
        normal = quat.rotate(rotations[skeleton.joint_index("leftHand")], np.array([0, 0, -1.0]))
        assert normal[2] == pytest.approx(-1.0 if palm == "down" else 1.0, abs=1e-6)
        sag[palm] = (_finger_sag_deg(sim, p, relaxed=True), _finger_sag_deg(sim, p, relaxed=False))
    (relaxed_down, tense_down), (relaxed_up, tense_up) = sag["down"], sag["up"]
    assert abs(tense_down) < 0.5 and abs(tense_up) < 0.5
    assert np.sign(relaxed_down) == -np.sign(relaxed_up)
    assert min(abs(relaxed_down), abs(relaxed_up)) > 2.0
