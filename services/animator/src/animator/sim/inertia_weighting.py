"""Inertia weighting: the first guess of every DOF's gains (Zordan and Hodgins 2002, §6.6).

§6.6: "The inertia weighting technique presented by Zordan and Hodgins [2002] provides a good
initial estimate for joint gains." Each DOF's stiffness is proportional to the inertia it moves,
kp = ω₀² · I, where I is the effective inertia of the subtree about the hinge axis (the diagonal
of MuJoCo's joint-space mass matrix, armature included) and ω₀ the body part's natural frequency
from the spec; then kd = 2 ζ √(kp · I). Three departures from a plain reading, each needed:

* one ω₀ per body part rather than one for the whole body: gravity torque scales with m·l but
  inertia with m·l², so small segments (fingers) need a higher ω₀ to hold their shape at all;
* I is taken in the spec's reference pose (arms in gesture space, elbows bent), not the T-pose:
  in the T-pose the upper-arm twist moves almost nothing, with a bent elbow it moves the forearm;
  and kp is never below `gravity_stiffness_margin` times gravity's lever M g d⊥, or the pose
  would be statically unstable;
* the leg DOFs lie on the closed chain hips-legs-welded feet: turning one moves the body above
  it, not its hips-rooted subtree, so their I is the complement's inertia.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray
from animator.sim.errors import GainTableError
from animator.sim.gain_spec import SPEC_FILE, GainSpec
from animator.sim.gain_table import GainTable
from animator.sim.gravity import pose_frames, subtree_matrix
from animator.sim.mjcf import FOOT_JOINTS, GRAVITY_M_S2, DofDynamics, MjcfOptions, build_mjcf
from animator.sim.model import compile_model


def reference_pose_rad(skeleton: Skeleton, spec: GainSpec) -> FloatArray:
    """(D,) the spec's `base_pose_deg`, mirrored to the right side; unnamed DOFs at 0."""
    pose = np.zeros(len(skeleton.dofs))
    for name, value_deg in spec.base_pose_deg.items():
        names = [name]
        if name.startswith("left"):
            names.append("right" + name[len("left") :])
        for full_name in names:
            try:
                pose[skeleton.dof_index(full_name)] = np.radians(value_deg)
            except KeyError as exc:
                raise GainTableError(f"{SPEC_FILE}: base_pose_deg: {exc.args[0]}") from exc
    return pose


@dataclass(frozen=True)
class MovedInertia:
    """What each hinge moves in the reference pose. Arrays (D,)."""

    inertia_kg_m2: FloatArray
    """Effective inertia about the hinge axis, armature included."""
    gravity_stiffness_nm: FloatArray
    """Upper bound of gravity's (de)stabilizing stiffness, M g d⊥ (moved mass times gravity
    times the distance of its centre of mass from the axis)."""


def moved_inertia(
    skeleton: Skeleton,
    armature_kg_m2: FloatArray,
    pose_rad: FloatArray,
    lever_poses_rad: FloatArray | None = None,
) -> MovedInertia:
    """Effective inertia of each hinge in `pose_rad` and gravity's largest lever on it.

    Open-chain DOFs move their subtree: the diagonal of MuJoCo's joint-space mass matrix.
    Closed-chain DOFs (the legs between the hips and the welded feet) move everything *but*
    their subtree, since the foot stays put: the complement's inertia about the hinge axis.
    The gravity stiffness bound M g d⊥ is the largest over `pose_rad` and `lever_poses_rad`
    ((K, D), e.g. poses drawn across the joint ranges): a palm-up forearm puts the hand
    above the supination axis, which the reference pose does not show.
    """
    placeholder = [DofDynamics(float(a), 0.0, 1.0, 0.0) for a in armature_kg_m2]
    sim = compile_model(skeleton, build_mjcf(skeleton, placeholder, model_name="inertia",
                                             options=MjcfOptions()))  # fmt: skip
    m = sim.model
    data = mujoco.MjData(m)
    data.qpos[sim.qpos_adr] = pose_rad
    mujoco.mj_forward(m, data)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, data, full)
    inertia = np.array(full[sim.dof_adr, sim.dof_adr], dtype=np.float64)
    bodies = sim.body_id
    com_w = np.array(data.xipos[bodies])  # (J, 3)
    rot = np.array(data.ximat[bodies]).reshape(-1, 3, 3)
    tensor_w = np.einsum("bij,bj,bkj->bik", rot, np.array(m.body_inertia[bodies]), rot)
    mass = np.array(m.body_mass[bodies])
    joint_ids = [int(m.dof_jntid[a]) for a in sim.dof_adr]
    axes = np.array(data.xaxis)[joint_ids]  # (D, 3)
    anchors = np.array(data.xanchor)[joint_ids]
    subtree = subtree_matrix(skeleton.parents) > 0
    in_subtree = subtree[[skeleton.joint_index(d.joint) for d in skeleton.dofs]]  # (D, J)
    closed = closed_chain_dofs(skeleton)
    moved = np.where(closed[:, None], ~in_subtree, in_subtree)  # (D, J)
    lever = np.cross(axes[:, None, :], com_w[None, :, :] - anchors[:, None, :])  # (D, J, 3)
    about_axis = mass * np.einsum("dbi,dbi->db", lever, lever) + np.einsum(
        "di,bij,dj->db", axes, tensor_w, axes
    )
    inertia = np.where(closed, (about_axis * moved).sum(axis=1) + armature_kg_m2, inertia)
    moved_mass = (moved * mass).sum(axis=1)
    poses = pose_rad[None, :]
    if lever_poses_rad is not None:
        poses = np.concatenate((poses, lever_poses_rad), axis=0)
    rest = np.broadcast_to(skeleton.rest_positions_w[0], (poses.shape[0], 3))
    identity = np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), (poses.shape[0], 4))
    frames = pose_frames(sim, poses, rest, identity)
    coms = frames.positions_w + np.einsum(
        "kjab,jb->kja", frames.rotations_w, np.array(m.body_ipos[bodies])
    )  # (K, J, 3)
    moved_com = np.einsum("db,kbi->kdi", moved * mass, coms) / moved_mass[None, :, None]
    pivots = frames.positions_w[:, [skeleton.joint_index(d.joint) for d in skeleton.dofs]]
    off_axis = np.linalg.norm(np.cross(frames.axes_w, moved_com - pivots), axis=-1).max(axis=0)
    return MovedInertia(
        inertia_kg_m2=np.asarray(inertia, dtype=np.float64),
        gravity_stiffness_nm=np.asarray(moved_mass * GRAVITY_M_S2 * off_axis, dtype=np.float64),
    )


def _mirror_max(skeleton: Skeleton, values: FloatArray) -> FloatArray:
    """(D,) each left/right pair set to the larger of the two."""
    out = np.array(values, dtype=np.float64)
    for i, dof in enumerate(skeleton.dofs):
        if dof.full_name.startswith("left"):
            j = skeleton.dof_index("right" + dof.full_name[len("left") :])
            out[i] = out[j] = max(out[i], out[j])
    return out


def lever_poses_rad(skeleton: Skeleton, spec: GainSpec) -> FloatArray:
    """(K, D) `spec.lever_pose_samples` poses drawn uniformly across the joint ranges (seeded)."""
    limits = skeleton.dof_limits_rad
    generator = np.random.default_rng([spec.seed, 1])
    return np.asarray(
        generator.uniform(limits[:, 0], limits[:, 1], (spec.lever_pose_samples, limits.shape[0])),
        dtype=np.float64,
    )


def inertia_weighted_table(
    character: str, skeleton: Skeleton, spec: GainSpec, provenance: dict[str, str]
) -> GainTable:
    """The first guess (Zordan and Hodgins 2002): kp = ω₀² I, kd = 2 ζ √(kp I).

    kp is raised to `spec.gravity_stiffness_margin` times gravity's stiffness where inertia
    alone would give less: a spring weaker than gravity's lever cannot hold a pose stably
    (e.g. the upper-arm twist, which moves little inertia but carries a bent forearm).
    """
    parts = [spec.part_of(d.joint) for d in skeleton.dofs]
    armature = np.array([p.armature_kg_m2 for p in parts])
    moved = moved_inertia(
        skeleton, armature, reference_pose_rad(skeleton, spec), lever_poses_rad(skeleton, spec)
    )
    inertia = moved.inertia_kg_m2
    omega = np.array([p.natural_frequency_rad_s for p in parts])
    zeta = np.array([p.damping_ratio for p in parts])
    lever = _mirror_max(skeleton, moved.gravity_stiffness_nm)  # random poses are not symmetric
    stiffness = np.maximum(omega**2 * inertia, spec.gravity_stiffness_margin * lever)
    return GainTable(
        character=character,
        dof_names=tuple(d.full_name for d in skeleton.dofs),
        parts=tuple(p.name for p in parts),
        stiffness_nm=stiffness,
        damping_nms=damping_for_ratio(zeta, stiffness, inertia),
        armature_kg_m2=armature,
        passive_damping_nms=damping_for_ratio(
            np.array([p.passive_damping_ratio for p in parts]), stiffness, inertia
        ),
        effective_inertia_kg_m2=inertia,
        damping_ratio=zeta,
        overshoot_deg=np.full(len(parts), np.nan),
        tuned=tuple(False for _ in parts),
        spec=spec,
        provenance=provenance,
    )


def closed_chain_dofs(skeleton: Skeleton) -> NDArray[np.bool_]:
    """(D,) True for the DOFs on the paths from the hips to the welded feet."""
    on_path: set[int] = set()
    for foot in FOOT_JOINTS:
        j = skeleton.joint_index(foot)
        while j > 0:
            on_path.add(j)
            j = skeleton.joints[j].parent
    return np.array([skeleton.joint_index(d.joint) in on_path for d in skeleton.dofs])


def damping_for_ratio(
    zeta: FloatArray, stiffness_nm: FloatArray, inertia_kg_m2: FloatArray
) -> FloatArray:
    """kd = 2 ζ √(kp · I), N·m·s/rad."""
    return np.asarray(2.0 * zeta * np.sqrt(stiffness_nm * inertia_kg_m2), dtype=np.float64)
