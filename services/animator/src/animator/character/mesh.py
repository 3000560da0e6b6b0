"""The character's skinned body mesh, built from the skeleton and `data/body_mesh.json`.

One body of smooth parts in the rest pose (VRM T-pose), internal frame (Z up, facing +X, left +Y,
metres): a lofted torso, lofted limbs with rounded caps that overlap at the joints, capsule
fingers, feet, and an ellipsoid head with eyes, nose and ears, and a face (lips, mouth,
brows, eyelids: `animator.face.face_mesh`) that the morph targets move. Every part is a closed
surface with outward (counter-clockwise) faces.

Skin weights: a vertex belongs to its part's bone; within `blend_m` of the part's joint it
blends with the parent bone, within `blend_m` of the part's end with the end joint (a smoothstep,
0.5 / 0.5 exactly at the joint, so the two parts meeting at a joint bend alike there). The torso
blends hips / spine / chest by height and hands its shoulders and hip sides partly to the
clavicles and thighs. At most four influences per vertex, normalized.

`body_mesh()` builds the mesh once per process; the same inputs give the same arrays, bit for bit.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Any

import numpy as np
import trimesh
from numpy.typing import NDArray

from animator.character.body_mesh_file import BodyMeshFile
from animator.character.skeleton import Skeleton, load_skeleton
from animator.face.face_mesh import MorphTargets, build_morph_targets, face_parts
from animator.quaternion import FloatArray
from service_common.authored_data import parse_authored

MAX_INFLUENCES = 4
"""Joints per vertex: glTF's JOINTS_0 / WEIGHTS_0 carry four."""

_DATA_FILE = "data/body_mesh.json"


class BodyMeshError(ValueError):
    """`data/body_mesh.json` is inconsistent with itself or with the skeleton."""


@dataclass(frozen=True)
class BodyMesh:
    """A triangle mesh with linear-blend skin weights, in the rest pose, internal frame."""

    vertices_m: FloatArray = field(repr=False)
    """(V, 3) rest positions, metres."""
    normals: FloatArray = field(repr=False)
    """(V, 3) unit outward vertex normals."""
    faces: NDArray[np.int64] = field(repr=False)
    """(F, 3) vertex indices, counter-clockwise seen from outside."""
    colors: FloatArray = field(repr=False)
    """(V, 3) linear RGB base colours in [0, 1]."""
    joints: NDArray[np.int64] = field(repr=False)
    """(V, 4) skeleton joint indices; unused slots are 0 with weight 0."""
    weights: FloatArray = field(repr=False)
    """(V, 4) skin weights, non-negative, summing to 1, in decreasing order."""
    part_names: tuple[str, ...]
    """Name of each part (e.g. `leftForearm`, `torso`)."""
    part_of_vertex: NDArray[np.int64] = field(repr=False)
    """(V,) index into `part_names`."""

    @property
    def vertex_count(self) -> int:
        return int(self.vertices_m.shape[0])

    def part_vertices(self, name: str) -> NDArray[np.int64]:
        """Indices of the vertices of the part called `name`."""
        if name not in self.part_names:
            raise KeyError(f"unknown part {name!r}; parts: {', '.join(self.part_names)}")
        return np.flatnonzero(self.part_of_vertex == self.part_names.index(name))

    def dense_weights(self, joint_count: int) -> FloatArray:
        """(V, J) skin weights with a column per joint."""
        out = np.zeros((self.vertex_count, joint_count))
        np.add.at(out, (np.arange(self.vertex_count)[:, None], self.joints), self.weights)
        return out


@dataclass(frozen=True)
class _Part:
    name: str
    vertices: FloatArray
    faces: NDArray[np.int64]
    weights: FloatArray
    """(n, J) dense weights before the top-4 selection."""
    colors: FloatArray


# ---- geometry primitives --------------------------------------------------------------------


def _smoothstep(x: FloatArray) -> FloatArray:
    t = np.clip(x, 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t), dtype=np.float64)


def _ramp_down(x: FloatArray) -> FloatArray:
    """1 for x <= -1, 0.5 at x = 0, 0 for x >= 1, smooth in between."""
    return _smoothstep((1.0 - np.asarray(x, dtype=np.float64)) / 2.0)


def _loft(
    centres: FloatArray,
    semi_u: FloatArray,
    semi_v: FloatArray,
    axis: FloatArray,
    u: FloatArray,
    around: int,
    caps_m: tuple[float, float],
    cap_rings: int,
) -> tuple[FloatArray, NDArray[np.int64]]:
    """A closed tube through elliptic rings, capped with half-ellipsoids at both ends.

    centres: (K, 3) ring centres along `axis`; semi_u, semi_v: (K,) ring semi-axes along u and
    v = axis x u. Returns vertices (n, 3) and outward faces (m, 3).
    """
    v = np.cross(axis, u)
    theta = 2.0 * np.pi * np.arange(around) / around
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    # Cap rings: on a quarter ellipse from the end ring towards a pole, φ = k·90°/(n+1).
    phis = np.pi / 2 * np.arange(1, cap_rings + 1) / (cap_rings + 1)
    start = [
        (centres[0] - caps_m[0] * np.sin(p) * axis, semi_u[0] * np.cos(p), semi_v[0] * np.cos(p))
        for p in phis[::-1]
    ]
    end = [
        (centres[-1] + caps_m[1] * np.sin(p) * axis, semi_u[-1] * np.cos(p), semi_v[-1] * np.cos(p))
        for p in phis
    ]
    ring_centres = [np.array([c for c, _, _ in start]), centres, np.array([c for c, _, _ in end])]
    ring_su = [np.array([a for _, a, _ in start]), semi_u, np.array([a for _, a, _ in end])]
    ring_sv = [np.array([b for _, _, b in start]), semi_v, np.array([b for _, _, b in end])]
    c_all = np.concatenate(ring_centres)
    su_all = np.concatenate(ring_su)
    sv_all = np.concatenate(ring_sv)
    rings = (
        c_all[:, None, :]
        + (su_all[:, None] * cos_t[None, :])[..., None] * u
        + (sv_all[:, None] * sin_t[None, :])[..., None] * v
    )
    k = rings.shape[0]
    pole_start = centres[0] - caps_m[0] * axis
    pole_end = centres[-1] + caps_m[1] * axis
    vertices = np.concatenate((rings.reshape(-1, 3), pole_start[None], pole_end[None]))
    idx = np.arange(k * around).reshape(k, around)
    nxt = np.roll(idx, -1, axis=1)
    a, b, c, d = idx[:-1], nxt[:-1], nxt[1:], idx[1:]
    # Along +axis and counter-clockwise about it (u -> v), (a, b, c) faces outward.
    side = np.concatenate(
        (np.stack((a, b, c), -1).reshape(-1, 3), np.stack((a, c, d), -1).reshape(-1, 3))
    )
    ps, pe = k * around, k * around + 1
    first, last = idx[0], idx[-1]
    cap_s = np.stack((np.full(around, ps), np.roll(first, -1), first), -1)
    cap_e = np.stack((np.full(around, pe), last, np.roll(last, -1)), -1)
    faces = np.concatenate((side, cap_s, cap_e)).astype(np.int64)
    return vertices, faces


def _ellipsoid(
    centre: FloatArray, semi_axes: FloatArray, subdivisions: int
) -> tuple[FloatArray, NDArray[np.int64]]:
    sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    vertices = np.asarray(sphere.vertices, dtype=np.float64) * semi_axes + centre
    return vertices, np.asarray(sphere.faces, dtype=np.int64)


def _default_u(axis: FloatArray) -> FloatArray:
    x = np.array([1.0, 0.0, 0.0])
    if abs(float(axis @ x)) > 0.9:
        x = np.array([0.0, 1.0, 0.0])
    u = x - (x @ axis) * axis
    return np.asarray(u / np.linalg.norm(u), dtype=np.float64)


def _resample(rings: FloatArray, spacing: float) -> FloatArray:
    """Insert rings (linear interpolation of every column) so that consecutive values of
    column 0 are at most `spacing` apart: enough rings for a smooth bend at the joints.
    rings: (K, C) with column 0 increasing -> (K', C)."""
    keys = rings[:, 0]
    samples = [keys[:1]]
    for a, b in itertools.pairwise(keys):
        n = max(1, int(np.ceil((b - a) / spacing - 1e-9)))
        samples.append(a + (b - a) * np.arange(1, n + 1) / n)
    t = np.concatenate(samples)
    return np.stack([np.interp(t, keys, rings[:, c]) for c in range(rings.shape[1])], axis=-1)


# ---- the body -------------------------------------------------------------------------------


def _mirror_name(name: str) -> str:
    return "right" + name[len("left") :] if name.startswith("left") else name


def _swap_side(name: str) -> str:
    if name.startswith("right"):
        return "left" + name[len("right") :]
    return _mirror_name(name)


def _entry_error(entry: str, message: str) -> BodyMeshError:
    return BodyMeshError(f"{_DATA_FILE}: {entry}: {message}")


class _Builder:
    """Builds the parts from the authored data; one instance per build."""

    def __init__(self, skeleton: Skeleton, data: dict[str, Any]) -> None:
        self.skeleton = skeleton
        self.data = data
        self.colors: dict[str, FloatArray] = {
            name: np.asarray(rgb, dtype=np.float64) for name, rgb in data["colors"].items()
        }
        self.cap_rings = int(data["cap_rings"])
        self.children: dict[int, list[int]] = {j.index: [] for j in skeleton.joints}
        for j in skeleton.joints:
            if j.parent >= 0:
                self.children[j.parent].append(j.index)

    # -- lookups that name the entry when they fail
    def joint(self, name: str, entry: str) -> int:
        try:
            return self.skeleton.joint_index(name)
        except KeyError:
            raise _entry_error(entry, f"unknown joint {name!r}") from None

    def color(self, name: str, entry: str) -> FloatArray:
        if name not in self.colors:
            raise _entry_error(entry, f"unknown color {name!r}; colors: {sorted(self.colors)}")
        return self.colors[name]

    def rest(self, index: int) -> FloatArray:
        return np.asarray(self.skeleton.rest_positions_w[index], dtype=np.float64)

    def one_hot(self, n: int, joint: int) -> FloatArray:
        w = np.zeros((n, len(self.skeleton.joints)))
        w[:, joint] = 1.0
        return w

    # -- parts
    def torso(self) -> _Part:
        spec = self.data["torso"]
        entry = "torso"
        hips = self.joint("hips", entry)
        spine = self.joint("spine", entry)
        chest = self.joint("chest", entry)
        rings = np.asarray(spec["rings"], dtype=np.float64)
        if rings.ndim != 2 or rings.shape[1] != 4 or np.any(rings[:, 1:3] <= 0):
            raise _entry_error(entry, "rings must be [dz_m, half_depth > 0, half_width > 0, dx]")
        if np.any(np.diff(rings[:, 0]) <= 0):
            raise _entry_error(entry, "ring heights must increase")
        rings = _resample(rings, float(spec["ring_spacing_m"]))
        base = self.rest(hips)
        centres = base + np.stack((rings[:, 3], np.zeros(len(rings)), rings[:, 0]), axis=-1)
        vertices, faces = _loft(
            centres,
            rings[:, 1],
            rings[:, 2],
            np.array([0.0, 0.0, 1.0]),
            np.array([1.0, 0.0, 0.0]),
            int(spec["around"]),
            (float(spec["caps_m"][0]), float(spec["caps_m"][1])),
            self.cap_rings,
        )
        z = vertices[:, 2]
        blend = float(spec["blend_m"])
        above_spine = 1.0 - _ramp_down((z - self.rest(spine)[2]) / blend)
        above_chest = 1.0 - _ramp_down((z - self.rest(chest)[2]) / blend)
        w = np.zeros((len(vertices), len(self.skeleton.joints)))
        w[:, hips] = 1.0 - above_spine
        w[:, spine] = above_spine - above_chest
        w[:, chest] = above_chest
        abs_y = np.abs(vertices[:, 1])
        left = vertices[:, 1] >= 0
        sh = spec["shoulder_blend"]
        share = _smoothstep((abs_y - sh["from_abs_y_m"]) / sh["over_y_m"]) * _smoothstep(
            (z - base[2] - sh["from_dz_m"]) / sh["over_z_m"]
        )
        left_sh = self.joint(sh["joint"], entry + ".shoulder_blend")
        right_sh = self.joint(_mirror_name(sh["joint"]), entry + ".shoulder_blend")
        moved = share * w[:, chest]
        w[:, chest] -= moved
        w[:, left_sh] += np.where(left, moved, 0.0)
        w[:, right_sh] += np.where(left, 0.0, moved)
        leg = spec["leg_blend"]
        share = (
            leg["share"]
            * _smoothstep((base[2] + leg["below_dz_m"] - z) / leg["over_z_m"])
            * _smoothstep((abs_y - leg["from_abs_y_m"]) / leg["over_y_m"])
        )
        left_leg = self.joint(leg["joint"], entry + ".leg_blend")
        right_leg = self.joint(_mirror_name(leg["joint"]), entry + ".leg_blend")
        moved = share * w[:, hips]
        w[:, hips] -= moved
        w[:, left_leg] += np.where(left, moved, 0.0)
        w[:, right_leg] += np.where(left, 0.0, moved)
        colors = np.broadcast_to(self.color(spec["color"], entry), vertices.shape).copy()
        return _Part("torso", vertices, faces, w, colors)

    def head(self) -> list[_Part]:
        spec = self.data["head"]
        entry = "head"
        head = self.joint("head", entry)
        centre = self.rest(head) + np.asarray(spec["centre_m"], dtype=np.float64)
        vertices, faces = _ellipsoid(
            centre, np.asarray(spec["semi_axes_m"], dtype=np.float64), int(spec["subdivisions"])
        )
        rel = vertices - centre
        hair = spec["hair"]
        is_hair = (rel[:, 2] > hair["above_z_m"]) | (
            (rel[:, 0] < hair["behind_x_m"]) & (rel[:, 2] > hair["behind_above_z_m"])
        )
        colors = np.where(
            is_hair[:, None],
            self.color(spec["hair_color"], entry),
            self.color(spec["color"], entry),
        )
        parts = [_Part("head", vertices, faces, self.one_hot(len(vertices), head), colors)]
        for feature in spec["features"]:
            where = f"head.features[{feature['name']}]"
            v, f = _ellipsoid(
                centre + np.asarray(feature["centre_m"], dtype=np.float64),
                np.asarray(feature["semi_axes_m"], dtype=np.float64),
                int(feature["subdivisions"]),
            )
            color = np.broadcast_to(self.color(feature["color"], where), v.shape).copy()
            part = _Part(feature["name"], v, f, self.one_hot(len(v), head), color)
            if feature["side"] == "left":
                left_part = _renamed(part, "left" + feature["name"].title())
                parts += [left_part, self.mirrored(left_part)]
            elif feature["side"] == "centre":
                parts.append(part)
            else:
                raise _entry_error(where, f"side {feature['side']!r} must be 'left' or 'centre'")
        # The face (lips, mouth, brows, eyelids) that the morph targets move: animator.face.
        for face_part in face_parts(centre, np.asarray(spec["semi_axes_m"], dtype=np.float64)):
            n = len(face_part.vertices_m)
            parts.append(
                _Part(face_part.name, face_part.vertices_m, face_part.faces,
                      self.one_hot(n, head), face_part.colors)
            )  # fmt: skip
        return parts

    def limb(self, spec: dict[str, Any]) -> _Part:
        entry = f"parts[{spec['name']}]"
        bone = self.joint(spec["bone"], entry)
        origin = self.rest(bone)
        end = self.joint(spec["end"], entry) if "end" in spec else None
        if "axis" in spec:
            axis = np.asarray(spec["axis"], dtype=np.float64)
            length = float(spec["length_m"])
        elif end is not None:
            span = self.rest(end) - origin
            length = float(np.linalg.norm(span))
            axis = span / length
        else:
            raise _entry_error(entry, "needs 'end' or 'axis' and 'length_m'")
        if abs(float(np.linalg.norm(axis)) - 1.0) > 1e-9 or length <= 0:
            raise _entry_error(entry, "axis must be a unit vector and length_m > 0")
        u = np.asarray(spec["u"], dtype=np.float64) if "u" in spec else _default_u(axis)
        rings = np.asarray(spec["rings"], dtype=np.float64)
        if rings.ndim != 2 or rings.shape[1] != 5 or np.any(rings[:, 1:3] <= 0):
            raise _entry_error(entry, "rings must be [t, semi_u > 0, semi_v > 0, off_u, off_v]")
        if np.any(np.diff(rings[:, 0]) <= 0):
            raise _entry_error(entry, "ring positions t must increase")
        rings = _resample(rings, float(self.data["ring_spacing_m"]) / length)
        v_axis = np.cross(axis, u)
        centres = (
            origin
            + (rings[:, 0] * length)[:, None] * axis
            + rings[:, 3:4] * u
            + rings[:, 4:5] * v_axis
        )
        vertices, faces = _loft(
            centres,
            rings[:, 1],
            rings[:, 2],
            axis,
            u,
            int(spec["around"]),
            (float(spec["caps_m"][0]), float(spec["caps_m"][1])),
            self.cap_rings,
        )
        weights = self.bone_weights(vertices, bone, axis, end, float(spec["blend_m"]))
        colors = np.broadcast_to(self.color(spec["color"], entry), vertices.shape).copy()
        return _Part(_part_name(spec["bone"], spec["name"]), vertices, faces, weights, colors)

    def bone_weights(
        self,
        vertices: FloatArray,
        bone: int,
        axis: FloatArray,
        end: int | None,
        blend_m: float,
        parent_blend_m: float | None = None,
    ) -> FloatArray:
        """Dense weights of a part along `axis` from joint `bone`, blended at both ends."""
        w = np.zeros((len(vertices), len(self.skeleton.joints)))
        s = (vertices - self.rest(bone)) @ axis
        parent = self.skeleton.joints[bone].parent
        w_parent = _ramp_down(s / (parent_blend_m or blend_m)) if parent >= 0 else np.zeros(len(s))
        if end is not None:
            reach = float((self.rest(end) - self.rest(bone)) @ axis)
            w_end = _ramp_down((reach - s) / blend_m)
        else:
            w_end = np.zeros(len(s))
        # Where both blends overlap (a short part), share what is left so no weight < 0.
        total = w_parent + w_end
        scale = np.where(total > 1.0, 1.0 / np.maximum(total, 1e-12), 1.0)
        w_parent, w_end = w_parent * scale, w_end * scale
        if parent >= 0:
            w[:, parent] += w_parent
        if end is not None:
            w[:, end] += w_end
        w[:, bone] += 1.0 - w_parent - w_end
        return w

    def fingers(self) -> list[_Part]:
        spec = self.data["fingers"]
        color = self.color(spec["color"], "fingers")
        parts = []
        for joint in self.skeleton.joints:
            if not joint.name.startswith("left") or not any(
                key in joint.name for key in spec["joints_containing"]
            ):
                continue
            kids = self.children[joint.index]
            origin = self.rest(joint.index)
            end: int | None
            if joint.tip_m is not None:
                span = np.asarray(joint.tip_m, dtype=np.float64)
                end_radius = joint.radius_m * float(spec["tip_radius_scale"])
                end = None
            elif len(kids) == 1:
                span = self.rest(kids[0]) - origin
                end_radius = self.skeleton.joints[kids[0]].radius_m
                end = kids[0]
            else:
                raise _entry_error(f"fingers[{joint.name}]", "a finger joint needs one child")
            length = float(np.linalg.norm(span))
            axis = span / length
            profile = _resample(
                np.array([[0.0, joint.radius_m], [length, end_radius]]),
                float(spec["ring_spacing_m"]),
            )
            centres = origin + profile[:, :1] * axis
            vertices, faces = _loft(
                centres,
                profile[:, 1],
                profile[:, 1],
                axis,
                _default_u(axis),
                int(spec["around"]),
                (joint.radius_m, end_radius),
                self.cap_rings,
            )
            from_hand = self.skeleton.joints[joint.parent].name.endswith("Hand")
            blend_start = float(
                spec["blend_from_hand_m"] if from_hand else spec["blend_between_phalanges_m"]
            )
            weights = self.bone_weights(
                vertices,
                joint.index,
                axis,
                end,
                float(spec["blend_between_phalanges_m"]),
                parent_blend_m=blend_start,
            )
            colors = np.broadcast_to(color, vertices.shape).copy()
            parts.append(_Part(joint.name, vertices, faces, weights, colors))
        return parts

    def mirrored(self, part: _Part) -> _Part:
        """The right-side twin of a left-side part: y -> -y, faces reversed, joints renamed."""
        vertices = part.vertices * np.array([1.0, -1.0, 1.0])
        faces = part.faces[:, ::-1].copy()
        names = self.skeleton.joint_names
        column = np.array([names.index(_swap_side(n)) for n in names])
        weights = np.zeros_like(part.weights)
        weights[:, column] = part.weights
        return _Part(_mirror_name(part.name), vertices, faces, weights, part.colors.copy())

    def build(self) -> list[_Part]:
        parts = [self.torso(), *self.head()]
        sided: list[_Part] = []
        for spec in self.data["parts"]:
            part = self.limb(spec)
            (sided if spec["bone"].startswith("left") else parts).append(part)
        sided += self.fingers()
        for part in sided:
            parts += [part, self.mirrored(part)]
        return parts


def _renamed(part: _Part, name: str) -> _Part:
    return _Part(name, part.vertices, part.faces, part.weights, part.colors)


def _part_name(bone: str, name: str) -> str:
    if bone.startswith("left"):
        return "left" + "".join(w.title() for w in name.split("_"))
    return name


def _top_influences(dense: FloatArray) -> tuple[NDArray[np.int64], FloatArray]:
    """The four largest weights per vertex, renormalized, in decreasing order."""
    order = np.argsort(-dense, axis=1, kind="stable")[:, :MAX_INFLUENCES]
    weights = np.take_along_axis(dense, order, axis=1)
    weights = np.where(weights > 1e-6, weights, 0.0)
    weights /= weights.sum(axis=1, keepdims=True)
    joints = np.where(weights > 0.0, order, 0)
    return joints.astype(np.int64), weights


def _assemble(parts: list[_Part]) -> BodyMesh:
    vertices, faces, normals, weights, colors, owner = [], [], [], [], [], []
    offset = 0
    for i, part in enumerate(parts):
        tm = trimesh.Trimesh(part.vertices, part.faces, process=False)
        vertices.append(part.vertices)
        faces.append(part.faces + offset)
        normals.append(np.asarray(tm.vertex_normals, dtype=np.float64))
        weights.append(part.weights)
        colors.append(part.colors)
        owner.append(np.full(len(part.vertices), i))
        offset += len(part.vertices)
    joints, top = _top_influences(np.concatenate(weights))
    n = np.concatenate(normals)
    return BodyMesh(
        vertices_m=np.concatenate(vertices),
        normals=n / np.linalg.norm(n, axis=1, keepdims=True),
        faces=np.concatenate(faces),
        colors=np.concatenate(colors),
        joints=joints,
        weights=top,
        part_names=tuple(p.name for p in parts),
        part_of_vertex=np.concatenate(owner).astype(np.int64),
    )


def build_body_mesh(skeleton: Skeleton, data: dict[str, Any]) -> BodyMesh:
    """The body of `skeleton` shaped by `data` (the parsed `body_mesh.json`)."""
    try:
        parts = _Builder(skeleton, data).build()
    except KeyError as error:
        raise BodyMeshError(f"{_DATA_FILE}: missing entry {error}") from None
    return _assemble(parts)


def parse_body_mesh_file(text: str, where: str = _DATA_FILE) -> BodyMeshFile:
    """`text` validated as the body mesh file.

    Raises:
        BodyMeshError: a wrong type, an unknown key or a missing field, named with the file.
    """
    return parse_authored(BodyMeshFile, text, where, _body_mesh_error)


def _body_mesh_error(file: str, field_name: str, problem: str) -> BodyMeshError:
    return BodyMeshError(f"{file}: {field_name}: {problem}")


@cache
def body_mesh() -> BodyMesh:
    """The shipped character's body (built once per process)."""
    text = resources.files("animator").joinpath(_DATA_FILE).read_text("utf-8")
    document = parse_body_mesh_file(text)
    return build_body_mesh(load_skeleton(), document.model_dump(exclude_none=True))


@cache
def face_morph_targets() -> MorphTargets:
    """The shipped body's morph targets (animator.face.face_mesh), built once per process."""
    mesh = body_mesh()
    return build_morph_targets(mesh.vertices_m, mesh.part_of_vertex, mesh.part_names)
