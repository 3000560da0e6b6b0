"""Gain tables: tension (kp) and damping (kd) per DOF, and their inertia-weighted first guess.

§6.6: "The inertia weighting technique presented by Zordan and Hodgins [2002] provides a good
initial estimate for joint gains. We augmented this by an automatic sampling procedure ...
This yields tables of tension and damping values ... done once per character". The sampling
procedure is `gesture_tools.sim.tuning`; its output ships as `data/gains/<character>.json` and is
loaded here.

Inertia weighting: each DOF's stiffness is proportional to the inertia it moves,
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

The authored spec (`data/gains/spec.json`) names body parts by joint pattern: a name without its
side prefix (`LowerArm` for leftLowerArm and rightLowerArm, `spine`), or a prefix ending in `*`.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any, Final

import mujoco
import numpy as np
from numpy.typing import NDArray

from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray
from animator.sim.errors import GainTableError
from animator.sim.gravity import pose_frames, subtree_matrix
from animator.sim.mjcf import FOOT_JOINTS, GRAVITY_M_S2, DofDynamics, MjcfOptions, build_mjcf
from animator.sim.model import compile_model

SPEC_FILE: Final = "data/gains/spec.json"
TABLE_DIR: Final = "data/gains"
TENSION_LEVELS: Final = ("low", "medium", "high")
LAG_PARTS: Final = ("shoulder", "elbow")
"""The parts whose PD lag sets the dynamic pose lead: they carry the wrist along a stroke."""
"""The lexicon's tension levels (§4.1.3 animation lexicon, §6.6 'tension')."""


def sideless(joint_name: str) -> str:
    """`leftLowerArm` -> `LowerArm`; centre joints keep their name."""
    for side in ("left", "right"):
        if joint_name.startswith(side) and joint_name[len(side) : len(side) + 1].isupper():
            return joint_name[len(side) :]
    return joint_name


@dataclass(frozen=True)
class PartSpec:
    """Gain parameters and the prototypical tuning movement of one body part."""

    name: str
    joints: tuple[str, ...]
    natural_frequency_rad_s: float
    damping_ratio: float
    """ζ of the first guess, and the final value when `tune` is false."""
    armature_kg_m2: float
    passive_damping_ratio: float
    """Joint (tissue) damping as a ratio of the first-guess kp and inertia: c = 2 ζ_p √(kp I);
    it stays when the actuator relaxes."""
    tune: bool
    overshoot_deg: float
    """Target overshoot of the prototypical movement (§6.6: 'e.g. a two-degree overshoot in
    elbow angle at the end of the transition')."""
    amplitude_deg: float
    duration_s: float

    def matches(self, joint_name: str) -> bool:
        base = sideless(joint_name)
        return any(base.startswith(p[:-1]) if p.endswith("*") else base == p for p in self.joints)


@dataclass(frozen=True)
class RelaxedHandSpec:
    """How the hands relax during retractions (§6.6, after Neff and Seidel [2006])."""

    tension_scale: float
    """Multiplier on the finger tension while relaxed."""
    gravity_compensation: bool
    """False: gravity shapes the relaxed fingers (Table X)."""
    blend_s: float
    """Time to relax or re-tense, seconds."""


@dataclass(frozen=True)
class GainSpec:
    """The authored inputs of inertia weighting and tuning (data/gains/spec.json)."""

    parts: tuple[PartSpec, ...]
    tension_scale: dict[str, float]
    """Lexicon tension level -> multiplier on kp (kd scales with its square root)."""
    relaxed_hand: RelaxedHandSpec
    damping_ratio_bracket: tuple[float, float]
    bisection_iterations: int
    tuning_passes: int
    repetitions: int
    settle_s: float
    seed: int
    base_pose_deg: dict[str, float]
    """The reference pose (arms in gesture space): inertia is weighted and tuning movements
    start here. DOF (left or centre side) -> degrees, mirrored to the right; others 0."""
    gravity_stiffness_margin: float
    """kp >= this times gravity's stiffness M g d⊥ (see `inertia_weighted_table`)."""
    lever_pose_samples: int
    """Random poses over the joint ranges in which gravity's largest lever is sought."""

    def part_of(self, joint_name: str) -> PartSpec:
        for part in self.parts:
            if part.matches(joint_name):
                return part
        raise GainTableError(
            f"{SPEC_FILE}: joint {joint_name!r} belongs to no body part; parts: "
            + ", ".join(p.name for p in self.parts)
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "parts": [
                {
                    "name": p.name,
                    "joints": list(p.joints),
                    "natural_frequency_rad_s": p.natural_frequency_rad_s,
                    "damping_ratio": p.damping_ratio,
                    "armature_kg_m2": p.armature_kg_m2,
                    "passive_damping_ratio": p.passive_damping_ratio,
                    "tune": p.tune,
                    "overshoot_deg": p.overshoot_deg,
                    "amplitude_deg": p.amplitude_deg,
                    "duration_s": p.duration_s,
                }
                for p in self.parts
            ],
            "tension_scale": dict(self.tension_scale),
            "relaxed_hand": {
                "tension_scale": self.relaxed_hand.tension_scale,
                "gravity_compensation": self.relaxed_hand.gravity_compensation,
                "blend_s": self.relaxed_hand.blend_s,
            },
            "damping_ratio_bracket": list(self.damping_ratio_bracket),
            "bisection_iterations": self.bisection_iterations,
            "tuning_passes": self.tuning_passes,
            "repetitions": self.repetitions,
            "settle_s": self.settle_s,
            "seed": self.seed,
            "base_pose_deg": dict(self.base_pose_deg),
            "gravity_stiffness_margin": self.gravity_stiffness_margin,
            "lever_pose_samples": self.lever_pose_samples,
        }


def _positive(where: str, name: str, value: Any, *, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise GainTableError(f"{where}: {name} must be a number, got {value!r}")
    number = float(value)
    if not np.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise GainTableError(f"{where}: {name} must be finite and {bound}, got {value!r}")
    return number


def parse_spec(raw: dict[str, Any], where: str = SPEC_FILE) -> GainSpec:
    """Validate a spec document; errors name the file and the entry."""
    try:
        parts = []
        for i, p in enumerate(raw["parts"]):
            at = f"{where}: parts[{i}] ({p.get('name', '?')})"
            parts.append(
                PartSpec(
                    name=str(p["name"]),
                    joints=tuple(str(j) for j in p["joints"]),
                    natural_frequency_rad_s=_positive(at, "natural_frequency_rad_s",
                                                      p["natural_frequency_rad_s"]),
                    damping_ratio=_positive(at, "damping_ratio", p["damping_ratio"]),
                    armature_kg_m2=_positive(at, "armature_kg_m2", p["armature_kg_m2"],
                                             allow_zero=True),
                    passive_damping_ratio=_positive(at, "passive_damping_ratio",
                                                    p["passive_damping_ratio"], allow_zero=True),
                    tune=bool(p["tune"]),
                    overshoot_deg=_positive(at, "overshoot_deg", p["overshoot_deg"]),
                    amplitude_deg=_positive(at, "amplitude_deg", p["amplitude_deg"]),
                    duration_s=_positive(at, "duration_s", p["duration_s"]),
                )
            )  # fmt: skip
        scale = {str(k): _positive(f"{where}: tension_scale", k, v)
                 for k, v in raw["tension_scale"].items()}  # fmt: skip
        if set(scale) != set(TENSION_LEVELS):
            raise GainTableError(
                f"{where}: tension_scale must name exactly {', '.join(TENSION_LEVELS)}, "
                f"got {', '.join(sorted(scale))}"
            )
        rh = raw["relaxed_hand"]
        relaxed = RelaxedHandSpec(
            tension_scale=_positive(f"{where}: relaxed_hand", "tension_scale", rh["tension_scale"]),
            gravity_compensation=bool(rh["gravity_compensation"]),
            blend_s=_positive(f"{where}: relaxed_hand", "blend_s", rh["blend_s"]),
        )
        lo, hi = (float(x) for x in raw["damping_ratio_bracket"])
        if not 0 < lo < hi:
            raise GainTableError(f"{where}: damping_ratio_bracket must be 0 < lo < hi")
        return GainSpec(
            parts=tuple(parts),
            tension_scale=scale,
            relaxed_hand=relaxed,
            damping_ratio_bracket=(lo, hi),
            bisection_iterations=int(raw["bisection_iterations"]),
            tuning_passes=int(raw["tuning_passes"]),
            repetitions=int(raw["repetitions"]),
            settle_s=_positive(where, "settle_s", raw["settle_s"]),
            seed=int(raw["seed"]),
            base_pose_deg={str(k): float(v) for k, v in raw["base_pose_deg"].items()},
            gravity_stiffness_margin=_positive(
                where, "gravity_stiffness_margin", raw["gravity_stiffness_margin"]
            ),
            lever_pose_samples=int(raw["lever_pose_samples"]),
        )
    except KeyError as exc:
        raise GainTableError(f"{where}: missing field {exc}") from exc


@cache
def load_spec() -> GainSpec:
    """The shipped gain spec (parsed once per process)."""
    text = resources.files("animator").joinpath(SPEC_FILE).read_text("utf-8")
    return parse_spec(json.loads(text))


@dataclass(frozen=True)
class GainTable:
    """Per-DOF gains of one character at medium tension. Arrays (D,), skeleton DOF order."""

    character: str
    dof_names: tuple[str, ...]
    parts: tuple[str, ...]
    stiffness_nm: FloatArray
    """kp = T at medium tension, N·m/rad."""
    damping_nms: FloatArray
    """Actuator kd at medium tension, N·m·s/rad."""
    armature_kg_m2: FloatArray
    passive_damping_nms: FloatArray
    effective_inertia_kg_m2: FloatArray
    damping_ratio: FloatArray
    overshoot_deg: FloatArray
    """Overshoot the tuning measured with these gains (NaN where not tuned)."""
    tuned: tuple[bool, ...]
    spec: GainSpec
    provenance: dict[str, str]

    def dynamics(self) -> list[DofDynamics]:
        """The per-hinge MJCF parameters (medium tension)."""
        return [
            DofDynamics(float(a), float(c), float(k), float(d))
            for a, c, k, d in zip(
                self.armature_kg_m2,
                self.passive_damping_nms,
                self.stiffness_nm,
                self.damping_nms,
                strict=True,
            )
        ]

    def tracking_lag_s(self, parts: Sequence[str] = LAG_PARTS) -> float:
        """Median over the DOFs of `parts` of (k_d + passive damping) / k_p, seconds.

        How far a DOF at medium tension trails a set point moving at constant speed (the
        steady state of I θ̈ = k_p (θ* − θ) − k_d θ̇ with θ* = v t is θ = θ* − v k_d / k_p);
        `animator.planning.timing_adjust.lag_matched_timing` leads the poses by it.
        """
        mask = np.isin(np.array(self.parts), list(parts))
        if not mask.any():
            raise GainTableError(f"no DOF of parts {list(parts)}; parts: {sorted(set(self.parts))}")
        lag = (self.damping_nms + self.passive_damping_nms) / self.stiffness_nm
        return float(np.median(lag[mask]))

    def to_json(self) -> dict[str, Any]:
        return {
            "_comment": (
                "Tension (kp) and damping (kd) per DOF at medium tension, Neff et al. 2008 §6.6: "
                "inertia weighting refined by the overshoot-targeting sampling procedure. "
                "Generated by `" + self.provenance.get("command", "") + "`; do not edit by hand."
            ),
            "character": self.character,
            "provenance": dict(self.provenance),
            "spec": self.spec.to_json(),
            "dofs": [
                {
                    "dof": name,
                    "part": part,
                    "stiffness_nm": _round(k),
                    "damping_nms": _round(d),
                    "armature_kg_m2": _round(a),
                    "passive_damping_nms": _round(c),
                    "effective_inertia_kg_m2": _round(i),
                    "damping_ratio": _round(z),
                    "overshoot_deg": None if not np.isfinite(o) else _round(o),
                    "tuned": t,
                }
                for name, part, k, d, a, c, i, z, o, t in zip(
                    self.dof_names,
                    self.parts,
                    self.stiffness_nm,
                    self.damping_nms,
                    self.armature_kg_m2,
                    self.passive_damping_nms,
                    self.effective_inertia_kg_m2,
                    self.damping_ratio,
                    self.overshoot_deg,
                    self.tuned,
                    strict=True,
                )
            ],
        }


def _round(x: float) -> float:
    """Six significant digits: reviewable diffs, still reproducible to the tolerance tests use."""
    return float(f"{float(x):.6g}")


def parse_table(raw: dict[str, Any], skeleton: Skeleton, where: str) -> GainTable:
    """Validate a gain table against the skeleton; errors name the file and entry."""
    try:
        entries = raw["dofs"]
        expected = [d.full_name for d in skeleton.dofs]
        names = [str(e["dof"]) for e in entries]
        if names != expected:
            missing = sorted(set(expected) - set(names))
            extra = sorted(set(names) - set(expected))
            raise GainTableError(
                f"{where}: DOFs do not match the skeleton (missing: {missing or 'none'}, "
                f"unknown: {extra or 'none'}; the order must be the skeleton's)"
            )

        def column(key: str, allow_zero: bool = False) -> FloatArray:
            return np.array(
                [_positive(f"{where}: dofs[{e['dof']}]", key, e[key], allow_zero=allow_zero)
                 for e in entries]
            )  # fmt: skip

        overshoot = np.array(
            [np.nan if e["overshoot_deg"] is None else float(e["overshoot_deg"]) for e in entries]
        )
        return GainTable(
            character=str(raw["character"]),
            dof_names=tuple(names),
            parts=tuple(str(e["part"]) for e in entries),
            stiffness_nm=column("stiffness_nm"),
            damping_nms=column("damping_nms", allow_zero=True),
            armature_kg_m2=column("armature_kg_m2", allow_zero=True),
            passive_damping_nms=column("passive_damping_nms", allow_zero=True),
            effective_inertia_kg_m2=column("effective_inertia_kg_m2"),
            damping_ratio=column("damping_ratio", allow_zero=True),
            overshoot_deg=overshoot,
            tuned=tuple(bool(e["tuned"]) for e in entries),
            spec=parse_spec(raw["spec"], where=f"{where}: spec"),
            provenance={str(k): str(v) for k, v in raw["provenance"].items()},
        )
    except KeyError as exc:
        raise GainTableError(f"{where}: missing field {exc}") from exc


def shipped_tables() -> tuple[str, ...]:
    """Characters with a shipped gain table."""
    folder = resources.files("animator").joinpath(TABLE_DIR)
    return tuple(
        sorted(
            p.name.removesuffix(".json")
            for p in folder.iterdir()
            if p.name.endswith(".json") and p.name != "spec.json"
        )
    )


@cache
def _table_document(character: str) -> dict[str, Any]:
    valid = shipped_tables()
    if character not in valid:
        raise GainTableError(
            f"no gain table for character {character!r}; tables: {', '.join(valid)} "
            "(compute one with `python -m gesture_tools.sim.tuning --character ID -o FILE`)"
        )
    text = resources.files("animator").joinpath(f"{TABLE_DIR}/{character}.json").read_text("utf-8")
    document: dict[str, Any] = json.loads(text)
    return document


def load_gain_table(character: str, skeleton: Skeleton) -> GainTable:
    """The shipped table of a character, validated against its skeleton (file read once)."""
    return parse_table(_table_document(character), skeleton, f"{TABLE_DIR}/{character}.json")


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
