"""The character's skeleton: VRM-named joints, 89 hinge DOFs and batched forward kinematics.

Conventions (DESIGN.md §5): Z up, the character faces +X, its left is +Y; metres and radians;
quaternions (w, x, y, z). The rest pose (all DOF angles zero, identity local rotations) is VRM's
T-pose, so the glTF bind pose needs no correction. A joint's k DOFs are hinges about local axes
applied in order: local_rotation = R(a_1, θ_1) ⊗ … ⊗ R(a_k, θ_k) (intrinsic), exactly the
kinematics MuJoCo gives several hinges declared in one body. The root (`hips`) has a free
6-DOF joint: translation and a quaternion.

The skeleton is authored once in `data/skeleton.json`; the right side is mirrored from the left.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Annotated

import numpy as np
from numpy.typing import NDArray
from pydantic import ConfigDict, Field

from animator import quaternion as quat
from animator.quaternion import FloatArray
from animator.rotations import decompose
from service_common.authored_data import AuthoredModel, parse_authored

ROOT_DOF_COUNT = 6
"""Root translation (3) and rotation (3) of the free joint (paper §1)."""


class SkeletonError(ValueError):
    """The skeleton definition is inconsistent."""


@dataclass(frozen=True)
class Dof:
    """One hinge degree of freedom of a joint."""

    joint: str
    name: str
    axis: tuple[float, float, float]
    """Unit axis in the joint's local frame."""
    lower_rad: float
    upper_rad: float

    @property
    def full_name(self) -> str:
        """`joint.name`, e.g. `leftLowerArm.flexion`; unique across the skeleton."""
        return f"{self.joint}.{self.name}"


@dataclass(frozen=True)
class Joint:
    """A joint (bone) of the skeleton."""

    name: str
    index: int
    parent: int
    """Index of the parent joint, -1 for the root."""
    offset_m: tuple[float, float, float]
    """Offset from the parent joint in the rest pose, metres, parent frame (= world axes)."""
    dofs: tuple[Dof, ...]
    tip_m: tuple[float, float, float] | None
    """For leaf joints: the segment's end relative to the joint (head top, fingertip, toe)."""
    radius_m: float
    mass_kg: float


def _mirror_name(name: str) -> str:
    if not name.startswith("left"):
        return name
    return "right" + name[len("left") :]


def _mirror_vector(v: list[float]) -> tuple[float, float, float]:
    return (float(v[0]), -float(v[1]), float(v[2]))


def _mirror_axis(v: list[float]) -> tuple[float, float, float]:
    # An axis is a pseudovector: reflecting y -> -y maps (x, y, z) to (-x, y, -z), which keeps
    # the anatomical meaning and sign of each DOF on the mirrored side.
    return (-float(v[0]), float(v[1]), -float(v[2]))


@dataclass(frozen=True)
class Skeleton:
    """The skeleton with precomputed arrays for vectorized kinematics."""

    joints: tuple[Joint, ...]
    parents: NDArray[np.int64] = field(repr=False)
    """(J,) int parent indices, -1 for the root; parents precede children."""
    offsets_m: FloatArray = field(repr=False)
    """(J, 3) rest offsets from the parent, metres."""
    rest_positions_w: FloatArray = field(repr=False)
    """(J, 3) world joint positions in the rest pose (T-pose), metres."""

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def dofs(self) -> tuple[Dof, ...]:
        """The hinge DOFs of all joints in joint order (the root's free joint excluded)."""
        return tuple(d for j in self.joints for d in j.dofs)

    @property
    def dof_count(self) -> int:
        """All DOFs including the root's six: 89 for the shipped skeleton."""
        return ROOT_DOF_COUNT + len(self.dofs)

    @property
    def dof_limits_rad(self) -> FloatArray:
        """(D, 2) lower and upper limits of the hinge DOFs, radians."""
        return np.array([(d.lower_rad, d.upper_rad) for d in self.dofs], dtype=np.float64)

    def joint_index(self, name: str) -> int:
        for joint in self.joints:
            if joint.name == name:
                return joint.index
        raise KeyError(f"unknown joint {name!r}; joints: {', '.join(self.joint_names)}")

    def dof_index(self, full_name: str) -> int:
        """Index of a hinge DOF (`joint.dof`) in `dofs`."""
        for i, dof in enumerate(self.dofs):
            if dof.full_name == full_name:
                return i
        raise KeyError(
            f"unknown DOF {full_name!r}; DOFs: {', '.join(d.full_name for d in self.dofs)}"
        )

    def dof_slices(self) -> dict[str, slice]:
        """Joint name -> slice of its DOFs in the hinge-angle vector."""
        out: dict[str, slice] = {}
        start = 0
        for joint in self.joints:
            out[joint.name] = slice(start, start + len(joint.dofs))
            start += len(joint.dofs)
        return out

    # ---- hinge angles <-> local rotations -------------------------------------------------

    def local_rotations(self, angles_rad: FloatArray) -> FloatArray:
        """Local joint rotations from hinge angles.

        angles_rad: (..., D) hinge angles in `dofs` order -> (..., J, 4); the root's rotation
        is identity here (it comes from the free joint).
        """
        angles = np.asarray(angles_rad, dtype=np.float64)
        batch = angles.shape[:-1]
        out = np.broadcast_to(quat.IDENTITY, (*batch, len(self.joints), 4)).copy()
        k = 0
        for joint in self.joints:
            q = out[..., joint.index, :]
            for dof in joint.dofs:
                q = quat.multiply(q, quat.from_axis_angle(np.array(dof.axis), angles[..., k]))
                k += 1
            out[..., joint.index, :] = q
        return out

    def hinge_angles(self, local_rotations: FloatArray) -> FloatArray:
        """Hinge angles that best reproduce local rotations (exact for reachable rotations).

        local_rotations: (..., J, 4) -> (..., D). A joint with fewer than three DOFs keeps the
        projection of its rotation onto its hinges (the remaining component is dropped).
        Angles are not clipped to the limits: callers check limits explicitly.
        """
        rots = np.asarray(local_rotations, dtype=np.float64)
        batch = rots.shape[:-2]
        out = np.zeros((*batch, len(self.dofs)))
        k = 0
        for joint in self.joints:
            n = len(joint.dofs)
            if n == 0:
                continue
            axes = np.array([d.axis for d in joint.dofs])
            out[..., k : k + n] = _decompose(rots[..., joint.index, :], axes)
            k += n
        # Each angle is defined modulo 2π: take the representative nearest the middle of its
        # range, so a limit such as [-60°, 180°] is not crossed by wrapping at ±180°.
        limits = self.dof_limits_rad
        middle = 0.5 * (limits[:, 0] + limits[:, 1])
        return np.asarray(middle + (out - middle + np.pi) % (2 * np.pi) - np.pi, dtype=np.float64)

    # ---- forward kinematics ---------------------------------------------------------------

    def forward_kinematics(
        self, local_rotations: FloatArray, root_position_w: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """World joint positions and orientations.

        local_rotations: (..., J, 4), the root's entry being its world orientation;
        root_position_w: (..., 3) world position of the root joint (metres).
        Returns positions_w (..., J, 3) and rotations_w (..., J, 4).
        """
        local = np.asarray(local_rotations, dtype=np.float64)
        root = np.asarray(root_position_w, dtype=np.float64)
        positions = np.empty((*local.shape[:-1], 3))
        rotations = np.empty_like(local)
        for joint in self.joints:
            i = joint.index
            if joint.parent < 0:
                rotations[..., i, :] = local[..., i, :]
                positions[..., i, :] = root
                continue
            p = joint.parent
            rotations[..., i, :] = quat.multiply(rotations[..., p, :], local[..., i, :])
            positions[..., i, :] = positions[..., p, :] + quat.rotate(
                rotations[..., p, :], self.offsets_m[i]
            )
        return positions, rotations

    def tip_positions_w(self, positions_w: FloatArray, rotations_w: FloatArray) -> FloatArray:
        """World positions of leaf tips (head top, fingertips, toes) in joint order.

        positions_w: (..., J, 3), rotations_w: (..., J, 4) -> (..., L, 3) for the L joints with
        a `tip_m`.
        """
        leaves = [j for j in self.joints if j.tip_m is not None]
        idx = np.array([j.index for j in leaves])
        tips = np.array([j.tip_m for j in leaves])
        return np.asarray(
            positions_w[..., idx, :] + quat.rotate(rotations_w[..., idx, :], tips),
            dtype=np.float64,
        )


def _decompose(q: FloatArray, axes: FloatArray) -> FloatArray:
    """Intrinsic angles θ with q = R(a_1, θ_1) ⊗ … for 1-3 orthonormal axes. q: (..., 4)."""
    if axes.shape[0] == 1:
        # a single hinge: the twist of q about its axis (swing-twist decomposition)
        proj = np.einsum("...i,i->...", q[..., 1:], axes[0])
        angle = 2.0 * np.arctan2(proj, q[..., 0])
        return np.asarray(((angle + np.pi) % (2 * np.pi) - np.pi)[..., None], dtype=np.float64)
    return decompose(quat.to_matrix(q), axes)


Vector3 = tuple[float, float, float]
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]


class DofEntry(AuthoredModel):
    """One hinge of a joint in `data/skeleton.json`: its local axis and its range in degrees."""

    name: str = Field(min_length=1)
    axis: Vector3
    range_deg: tuple[float, float]


class SegmentEntry(AuthoredModel):
    """The capsule of the body part from a joint to its child (or its tip)."""

    radius_m: PositiveFloat
    mass_kg: PositiveFloat


class JointEntry(AuthoredModel):
    """One joint of `data/skeleton.json`; offsets from the parent in the rest pose, metres."""

    name: str = Field(min_length=1)
    parent: str | None
    offset_m: Vector3
    root: bool = False
    dofs: tuple[DofEntry, ...]
    segment: SegmentEntry
    tip_m: Vector3 | None = None

    def mirrored(self) -> JointEntry:
        """The right-side twin of a left-side joint (y -> -y; axes (x, y, z) -> (-x, y, -z))."""
        return self.model_copy(
            update={
                "name": _mirror_name(self.name),
                "parent": None if self.parent is None else _mirror_name(self.parent),
                "offset_m": _mirror_vector(list(self.offset_m)),
                "tip_m": None if self.tip_m is None else _mirror_vector(list(self.tip_m)),
                "dofs": tuple(
                    dof.model_copy(update={"axis": _mirror_axis(list(dof.axis))})
                    for dof in self.dofs
                ),
            }
        )


class SkeletonFile(AuthoredModel):
    """`data/skeleton.json`: the centre joints and the left ones (the right side is mirrored)."""

    model_config = ConfigDict(populate_by_name=True)

    comment: tuple[str, ...] = Field(default=(), alias="_comment")
    center: tuple[JointEntry, ...] = Field(min_length=1)
    left: tuple[JointEntry, ...]


SKELETON_FILE = "data/skeleton.json"


def _skeleton_error(file: str, field_name: str, problem: str) -> SkeletonError:
    return SkeletonError(f"{file}: {field_name}: {problem}")


def parse_skeleton(text: str, where: str = f"animator/{SKELETON_FILE}") -> Skeleton:
    """The skeleton authored in `text`.

    Raises:
        SkeletonError: a wrong type, an unknown key or a missing field (named with the file), or
            an inconsistent skeleton (a joint twice, a parent after its child, a DOF axis that is
            not a unit vector, an empty range, DOF axes of one joint not orthonormal).
    """
    return _build(parse_authored(SkeletonFile, text, where, _skeleton_error))


def _build(document: SkeletonFile) -> Skeleton:
    entries = [*document.center, *document.left, *(e.mirrored() for e in document.left)]
    index: dict[str, int] = {}
    joints: list[Joint] = []
    for i, e in enumerate(entries):
        name = e.name
        if name in index:
            raise SkeletonError(f"joint {name!r} is defined twice")
        if e.parent is None:
            parent = -1
        elif e.parent not in index:
            raise SkeletonError(f"joint {name!r}: parent {e.parent!r} must be defined before it")
        else:
            parent = index[e.parent]
        dofs = []
        for d in e.dofs:
            norm = float(np.linalg.norm(np.asarray(d.axis, dtype=np.float64)))
            if abs(norm - 1.0) > 1e-9:
                raise SkeletonError(f"{name}.{d.name}: axis {list(d.axis)} is not a unit vector")
            lo, hi = d.range_deg
            if not lo < hi:
                raise SkeletonError(f"{name}.{d.name}: range_deg {list(d.range_deg)} is empty")
            dofs.append(Dof(name, d.name, d.axis, float(np.radians(lo)), float(np.radians(hi))))
        axes = np.array([d.axis for d in dofs]).reshape(-1, 3)
        if len(dofs) > 1 and not np.allclose(axes @ axes.T, np.eye(len(dofs)), atol=1e-9):
            raise SkeletonError(f"joint {name!r}: DOF axes must be orthonormal")
        joints.append(
            Joint(
                name=name,
                index=i,
                parent=parent,
                offset_m=e.offset_m,
                dofs=tuple(dofs),
                tip_m=e.tip_m,
                radius_m=e.segment.radius_m,
                mass_kg=e.segment.mass_kg,
            )
        )
        index[name] = i
    parents = np.array([j.parent for j in joints], dtype=np.int64)
    offsets = np.array([j.offset_m for j in joints], dtype=np.float64)
    rest = np.zeros_like(offsets)
    for j in joints:
        rest[j.index] = offsets[j.index] if j.parent < 0 else rest[j.parent] + offsets[j.index]
    return Skeleton(tuple(joints), parents, offsets, rest)


@cache
def load_skeleton() -> Skeleton:
    """The shipped skeleton (parsed and validated once per process)."""
    text = resources.files("animator").joinpath(SKELETON_FILE).read_text("utf-8")
    return parse_skeleton(text)
