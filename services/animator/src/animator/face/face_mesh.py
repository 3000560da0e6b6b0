"""The face geometry of the head and its morph targets (ARKit blendshape names).

`face_parts` builds the lips, the mouth's dark interior, the brows and the eyelids that
`animator.character.mesh` adds to the head (skinned to the head joint like the rest of it);
`face_morph_targets` computes, from the assembled body mesh, each target's vertex offsets as the
terms of `data/face/face_rig.json` say (rotations, translations, scales under smooth masks).
Only vertices that some target moves are stored (sparse), as glTF's sparse accessors do.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh
from numpy.typing import NDArray

from animator.face.face_rig_data import FaceRigData, TargetTerm, face_rig_data
from animator.face.face_shapes import face_shapes
from animator.quaternion import FloatArray

_MIRROR = np.array([1.0, -1.0, 1.0])


@dataclass(frozen=True)
class FacePart:
    """One face part in the rest pose, world (internal) frame."""

    name: str
    vertices_m: FloatArray
    """(n, 3)"""
    faces: NDArray[np.int64]
    """(m, 3) counter-clockwise seen from outside."""
    colors: FloatArray
    """(n, 3) linear RGB."""


def _smoothstep(x: FloatArray) -> FloatArray:
    t = np.clip(x, 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t), dtype=np.float64)


def _surface_x(rel: FloatArray, semi_axes: FloatArray) -> FloatArray:
    """x of the head ellipsoid's front surface at each (y, z). rel: (n, 3) -> (n,)."""
    inside = 1.0 - (rel[:, 1] / semi_axes[1]) ** 2 - (rel[:, 2] / semi_axes[2]) ** 2
    return np.asarray(semi_axes[0] * np.sqrt(np.clip(inside, 0.0, None)), dtype=np.float64)


def _mirror_name(name: str) -> str:
    if name.startswith("left"):
        return "right" + name[len("left") :]
    if name.startswith("right"):
        return "left" + name[len("right") :]
    return name


def face_parts(
    head_centre_w: FloatArray, head_semi_axes_m: FloatArray, rig: FaceRigData | None = None
) -> list[FacePart]:
    """The face parts of a head ellipsoid at `head_centre_w` (3,) with `head_semi_axes_m` (3,)."""
    rig = rig or face_rig_data()
    parts = []
    for spec in rig.parts:
        sphere = trimesh.creation.icosphere(subdivisions=spec.subdivisions, radius=1.0)
        centre = np.asarray(spec.centre_m)
        rel = np.asarray(sphere.vertices, dtype=np.float64) * np.asarray(spec.semi_axes_m) + centre
        if spec.conform:
            shift = _surface_x(rel, head_semi_axes_m) - _surface_x(centre[None], head_semi_axes_m)
            rel[:, 0] += shift
        faces = np.asarray(sphere.faces, dtype=np.int64)
        colors = np.broadcast_to(np.asarray(rig.colors[spec.color]), rel.shape).copy()
        parts.append(FacePart(spec.mesh_name, rel + head_centre_w, faces, colors))
        if spec.side == "left":
            parts.append(
                FacePart(
                    _mirror_name(spec.mesh_name),
                    rel * _MIRROR + head_centre_w,
                    faces[:, ::-1].copy(),
                    colors.copy(),
                )
            )
    return parts


@dataclass(frozen=True)
class MorphTargets:
    """Sparse vertex offsets of the morph targets, internal frame, metres."""

    names: tuple[str, ...]
    vertex_indices: NDArray[np.int64] = field(repr=False)
    """(M,) increasing indices of the body-mesh vertices any target moves."""
    offsets_m: FloatArray = field(repr=False)
    """(K, M, 3) offset of each moved vertex at weight 1."""
    vertex_count: int = 0

    def dense(self) -> FloatArray:
        """(K, V, 3) offsets of every vertex."""
        out = np.zeros((len(self.names), self.vertex_count, 3))
        out[:, self.vertex_indices] = self.offsets_m
        return out

    def offsets_at(self, weights: FloatArray) -> FloatArray:
        """(..., K) weights -> (..., M, 3) offsets of the moved vertices."""
        return np.asarray(np.einsum("...k,kma->...ma", weights, self.offsets_m), dtype=np.float64)


def _rotation_matrix(axis: FloatArray, angle: float) -> FloatArray:
    a = axis / np.linalg.norm(axis)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.asarray(np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * k @ k)


class _TargetBuilder:
    def __init__(
        self,
        vertices_rel: FloatArray,
        part_of_vertex: NDArray[np.int64],
        part_names: tuple[str, ...],
        rig: FaceRigData,
    ) -> None:
        self.rel = vertices_rel
        self.owner = part_of_vertex
        self.part_names = part_names
        self.rig = rig
        self.centres: dict[str, FloatArray] = {"head": np.zeros(3)}
        self.half_width: dict[str, float] = {"head": 1.0}
        for spec in rig.parts:
            centre = np.asarray(spec.centre_m)
            self.centres[spec.mesh_name] = centre
            self.centres[_mirror_name(spec.mesh_name)] = centre * _MIRROR
            self.half_width[spec.mesh_name] = spec.semi_axes_m[1]
            self.half_width[_mirror_name(spec.mesh_name)] = spec.semi_axes_m[1]
        self.cache: dict[tuple[str, bool], FloatArray] = {}

    def vertices_of(self, part: str) -> NDArray[np.int64]:
        return np.flatnonzero(self.owner == self.part_names.index(part))

    def mask(self, term: TargetTerm, p: FloatArray, part: str, mirrored: bool) -> FloatArray:
        m = np.ones(len(p))
        y = -p[:, 1] if mirrored else p[:, 1]
        if term.below_z_m is not None:
            m *= _smoothstep((term.below_z_m - p[:, 2]) / term.over_m + 0.5)
        if term.above_z_m is not None:
            m *= _smoothstep((p[:, 2] - term.above_z_m) / term.over_m + 0.5)
        if term.front_x_m is not None:
            m *= _smoothstep((p[:, 0] - term.front_x_m) / term.front_over_m)
        if term.inner_y_m is not None:
            m *= _smoothstep((term.inner_y_m - np.abs(y)) / term.over_m + 0.5)
        if term.outer_y_m is not None:
            m *= _smoothstep((np.abs(y) - term.outer_y_m) / term.over_m + 0.5)
        if term.side is not None:
            sign = 1.0 if term.side == "left" else -1.0
            m *= _smoothstep(sign * y / term.side_over_m + 0.5)
        if term.corner_power is not None:
            m *= np.clip(np.abs(y) / self.half_width[part], 0.0, 1.0) ** term.corner_power
        return m

    def term_offsets(self, term: TargetTerm, mirrored: bool) -> FloatArray:
        """(V, 3) offsets of one term; `mirrored` evaluates the right-side twin."""
        out = np.zeros_like(self.rel)
        flip = _MIRROR if mirrored else np.ones(3)
        for authored in term.parts:
            part = _mirror_name(authored) if mirrored else authored
            idx = self.vertices_of(part)
            p = self.rel[idx]
            if term.cancel is not None:
                out[idx] = -self.target(term.cancel, mirrored)[idx]
                continue
            m = self.mask(term, p, part, mirrored)[:, None]
            if term.translate_m is not None:
                delta = np.asarray(term.translate_m) * flip * np.ones_like(p)
            elif term.rotate is not None:
                pivot = np.asarray(term.rotate.pivot_m) * flip
                axis = np.asarray(term.rotate.axis) * flip
                angle = -term.rotate.angle_rad if mirrored else term.rotate.angle_rad
                r = _rotation_matrix(axis, angle)
                delta = (p - pivot) @ r.T + pivot - p
            else:
                assert term.scale is not None
                about = (
                    self.centres[part]
                    if term.scale.about_m is None
                    else np.asarray(term.scale.about_m) * flip
                )
                delta = (p - about) * np.asarray(term.scale.factors) + about - p
            out[idx] += m * delta
        return out

    def target(self, name: str, mirrored: bool) -> FloatArray:
        key = (name, mirrored)
        if key not in self.cache:
            self.cache[key] = sum(
                (self.term_offsets(t, mirrored) for t in self.rig.targets[name]),
                np.zeros_like(self.rel),
            )
        return self.cache[key]


def build_morph_targets(
    vertices_m: FloatArray,
    part_of_vertex: NDArray[np.int64],
    part_names: tuple[str, ...],
    rig: FaceRigData | None = None,
) -> MorphTargets:
    """The targets of `face_shapes.json`'s list, in its order, for a body mesh's vertices."""
    rig = rig or face_rig_data()
    head = vertices_m[part_of_vertex == part_names.index("head")]
    centre = 0.5 * (head.min(axis=0) + head.max(axis=0))
    builder = _TargetBuilder(vertices_m - centre, part_of_vertex, part_names, rig)
    mirrored_of = {right: left for left, right in rig.mirror.items()}
    names = face_shapes().targets
    dense = []
    for name in names:
        if name in rig.targets:
            dense.append(builder.target(name, mirrored=False))
        elif name in mirrored_of:
            dense.append(builder.target(mirrored_of[name], mirrored=True))
        else:
            raise ValueError(f"morph target {name!r} has no terms in data/face/face_rig.json")
    stacked = np.stack(dense)
    moved = np.flatnonzero(np.any(np.abs(stacked) > 1e-9, axis=(0, 2)))
    return MorphTargets(names, moved.astype(np.int64), stacked[:, moved], len(vertices_m))
