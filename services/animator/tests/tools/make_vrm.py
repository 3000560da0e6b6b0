"""Build small VRM 1.0 avatars for the tests, independently of the animator's own writers.

`make_vrm(...)` returns the bytes of a binary glTF with `VRMC_vrm` 1.0: a humanoid in the VRM
T-pose (Y up, facing +Z, its left at +X) of a given height and arm length, optionally without
fingers, chest, neck or shoulders, optionally with rotations in the bones' rest transforms (an
unnormalized model, as exported by many tools) under a root node, and one box per bone skinned
rigidly to it; with `expressions`, the head box has two morph targets of its own (`A` opens
its lower half, `Blink` squashes it), bound to the presets `aa` (at 0.9) and `blink` (at 1), as
an avatar that brings its own expressions. Loaded by path from the tests (they run with
--import-mode=importlib).
"""

from __future__ import annotations

import json
import struct

import numpy as np

FINGERS = ("Thumb", "Index", "Middle", "Ring", "Little")


def _t_pose(height_m: float, arm_factor: float) -> dict[str, tuple[str | None, np.ndarray]]:
    """bone -> (parent, world position) of a generic T-pose, glTF frame."""
    h = height_m
    bones: dict[str, tuple[str | None, np.ndarray]] = {}

    def add(name: str, parent: str | None, pos: tuple[float, float, float]) -> None:
        bones[name] = (parent, np.array(pos, dtype=np.float64))

    add("hips", None, (0, 0.53 * h, 0))
    add("spine", "hips", (0, 0.59 * h, 0))
    add("chest", "spine", (0, 0.67 * h, 0))
    add("upperChest", "chest", (0, 0.73 * h, 0))
    add("neck", "upperChest", (0, 0.82 * h, 0))
    add("head", "neck", (0, 0.87 * h, 0))
    for side, sx in (("left", 1.0), ("right", -1.0)):
        add(f"{side}Shoulder", "upperChest", (sx * 0.02 * h, 0.80 * h, 0))
        ua = 0.11 * h
        la = ua + arm_factor * 0.17 * h
        hand = la + arm_factor * 0.15 * h
        add(f"{side}UpperArm", f"{side}Shoulder", (sx * ua, 0.80 * h, 0))
        add(f"{side}LowerArm", f"{side}UpperArm", (sx * la, 0.80 * h, 0))
        add(f"{side}Hand", f"{side}LowerArm", (sx * hand, 0.80 * h, 0))
        for k, finger in enumerate(FINGERS):
            z = (0.02 - 0.01 * k) * h
            x0 = hand + (0.02 if finger == "Thumb" else 0.05) * h
            names = (
                ("Metacarpal", "Proximal", "Distal")
                if finger == "Thumb"
                else ("Proximal", "Intermediate", "Distal")
            )
            parent = f"{side}Hand"
            for i, part in enumerate(names):
                name = f"{side}{finger}{part}"
                add(name, parent, (sx * (x0 + 0.02 * h * i), 0.80 * h, z))
                parent = name
        add(f"{side}UpperLeg", "hips", (sx * 0.055 * h, 0.50 * h, 0))
        add(f"{side}LowerLeg", f"{side}UpperLeg", (sx * 0.055 * h, 0.27 * h, 0))
        add(f"{side}Foot", f"{side}LowerLeg", (sx * 0.055 * h, 0.04 * h, 0))
        add(f"{side}Toes", f"{side}Foot", (sx * 0.055 * h, 0.01 * h, 0.08 * h))
    return bones


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _quat_xyzw(r: np.ndarray) -> list[float]:
    w = np.sqrt(max(0.0, 1 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    if w > 1e-6:
        x = (r[2, 1] - r[1, 2]) / (4 * w)
        y = (r[0, 2] - r[2, 0]) / (4 * w)
        z = (r[1, 0] - r[0, 1]) / (4 * w)
    else:  # a half turn: take the largest diagonal
        i = int(np.argmax(np.diag(r)))
        v = np.zeros(3)
        v[i] = np.sqrt(max(0.0, 1 + 2 * r[i, i] - np.trace(r))) / 2
        for j in range(3):
            if j != i:
                v[j] = (r[i, j] + r[j, i]) / (4 * v[i])
        x, y, z = v
        w = 0.0
    q = np.array([x, y, z, w])
    return [float(c) for c in q / np.linalg.norm(q)]


def _box(center: np.ndarray, half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    faces = np.array(
        [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
            [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
        ]
    )  # fmt: skip
    return center + corners * half, faces


def make_vrm(
    *,
    height_m: float = 1.7,
    arm_factor: float = 1.0,
    fingers: bool = True,
    chest: bool = True,
    neck: bool = True,
    shoulders: bool = True,
    rest_rotations: bool = False,
    name: str = "test avatar",
    drop_bones: tuple[str, ...] = (),
    seed: int = 0,
    expressions: bool = False,
) -> bytes:
    """A VRM 1.0 avatar as .vrm bytes (see the module doc)."""
    rng = np.random.default_rng(seed)
    pose = _t_pose(height_m, arm_factor)
    dropped = set(drop_bones)
    if not fingers:
        dropped |= {b for b in pose if any(f in b for f in FINGERS)}
    if not chest:
        dropped |= {"chest", "upperChest"}
    if not neck:
        dropped.add("neck")
    if not shoulders:
        dropped |= {"leftShoulder", "rightShoulder"}
    bones: dict[str, tuple[str | None, np.ndarray]] = {}
    for bone, (parent, pos) in pose.items():
        if bone in dropped:
            continue
        while parent is not None and parent in dropped:
            parent = pose[parent][0]
        bones[bone] = (parent, pos)
    names = list(bones)
    index = {b: i + 1 for i, b in enumerate(names)}  # node 0 is the root
    world_r = {b: _random_rotation(rng) if rest_rotations else np.eye(3) for b in names}
    root_r = _random_rotation(rng) if rest_rotations else np.eye(3)
    root_t = np.array([0.0, 0.0, 0.0])
    nodes: list[dict[str, object]] = [{"name": "Armature", "children": []}]
    if rest_rotations:
        nodes[0]["rotation"] = _quat_xyzw(root_r)
    for b in names:
        parent, pos = bones[b]
        pr = root_r if parent is None else world_r[parent]
        pp = root_t if parent is None else bones[parent][1]
        local_r = pr.T @ world_r[b]
        local_t = pr.T @ (pos - pp)
        node: dict[str, object] = {"name": f"J_{b}", "translation": [float(c) for c in local_t]}
        if rest_rotations:
            node["rotation"] = _quat_xyzw(local_r)
        nodes.append(node)
        if parent is None:
            nodes[0]["children"].append(index[b])  # type: ignore[attr-defined]
        else:
            nodes[index[parent]].setdefault("children", []).append(index[b])  # type: ignore[attr-defined]
    # one box per bone, from it toward its first child (or a small cube at a leaf)
    children: dict[str, list[str]] = {b: [] for b in names}
    for b in names:
        if bones[b][0] is not None:
            children[bones[b][0]].append(b)  # type: ignore[index]
    positions, joints, faces = [], [], []
    for j, b in enumerate(names):
        p = bones[b][1]
        end = bones[children[b][0]][1] if children[b] else p + np.array([0, 0.02, 0])
        if b == "head":
            end = p + np.array([0, 0.13 * height_m, 0])
        half = np.maximum(np.abs(end - p) / 2, 0.02 * height_m / 1.7)
        v, f = _box((p + end) / 2, half)
        faces.append(f + len(positions) * 8)
        positions.append(v)
        joints.append(np.full((8, 4), [j, 0, 0, 0]))
    pos = np.concatenate(positions).astype(np.float32)
    jnt = np.concatenate(joints).astype(np.uint8 if len(names) < 256 else np.uint16)
    wgt = np.tile(np.array([1, 0, 0, 0], dtype=np.float32), (len(pos), 1))
    idx = np.concatenate(faces).astype(np.uint16).reshape(-1)
    ibm = []
    for b in names:
        m = np.eye(4)
        m[:3, :3] = world_r[b]
        m[:3, 3] = bones[b][1]
        ibm.append(np.linalg.inv(m).T.reshape(-1))  # column-major
    ibm_arr = np.array(ibm, dtype=np.float32)
    blobs = [pos.tobytes(), jnt.tobytes(), wgt.tobytes(), idx.tobytes(), ibm_arr.tobytes()]
    morphs: list[np.ndarray] = []
    if expressions:
        head = names.index("head") * 8
        opened = np.zeros_like(pos)
        low = pos[head : head + 8, 1] < pos[head : head + 8, 1].mean()
        opened[head : head + 8][low, 1] = -0.03 * height_m  # the lower half drops
        squashed = np.zeros_like(pos)
        squashed[head : head + 8, 2] = -0.5 * (
            pos[head : head + 8, 2] - pos[head : head + 8, 2].mean()
        )
        morphs = [opened.astype(np.float32), squashed.astype(np.float32)]
        blobs += [m.tobytes() for m in morphs]
    binary = b""
    views = []
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(blob)})
        binary += blob + b"\x00" * (-len(blob) % 4)
    views[0]["target"] = views[1]["target"] = views[2]["target"] = 34962
    views[3]["target"] = 34963
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
         "min": [float(c) for c in pos.min(0)], "max": [float(c) for c in pos.max(0)]},
        {"bufferView": 1, "componentType": 5121 if jnt.dtype == np.uint8 else 5123,
         "count": len(pos), "type": "VEC4"},
        {"bufferView": 2, "componentType": 5126, "count": len(pos), "type": "VEC4"},
        {"bufferView": 3, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
        {"bufferView": 4, "componentType": 5126, "count": len(names), "type": "MAT4"},
    ]  # fmt: skip
    accessors += [
        {"bufferView": 5 + k, "componentType": 5126, "count": len(pos), "type": "VEC3",
         "min": [float(c) for c in m.min(0)], "max": [float(c) for c in m.max(0)]}
        for k, m in enumerate(morphs)
    ]  # fmt: skip
    primitive: dict[str, object] = {
        "attributes": {"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2},
        "indices": 3,
        "material": 0,
    }
    mesh: dict[str, object] = {"primitives": [primitive]}
    vrm_extension: dict[str, object] = {
        "specVersion": "1.0",
        "meta": {
            "name": name,
            "authors": ["the tests"],
            "licenseUrl": "https://vrm.dev/licenses/1.0/",
        },
        "humanoid": {"humanBones": {b: {"node": index[b]} for b in names}},
    }
    if expressions:
        primitive["targets"] = [{"POSITION": 5}, {"POSITION": 6}]
        mesh["weights"] = [0.0, 0.0]
        mesh["extras"] = {"targetNames": ["A", "Blink"]}
        body = len(nodes)  # the body node, appended below
        vrm_extension["expressions"] = {
            "preset": {
                "aa": {"morphTargetBinds": [{"node": body, "index": 0, "weight": 0.9}]},
                "blink": {"morphTargetBinds": [{"node": body, "index": 1, "weight": 1.0}]},
            }
        }
    nodes.append({"name": "body", "mesh": 0, "skin": 0})
    document = {
        "asset": {"version": "2.0", "generator": "tests/tools/make_vrm.py"},
        "extensionsUsed": ["VRMC_vrm"],
        "extensions": {"VRMC_vrm": vrm_extension},
        "scene": 0,
        "scenes": [{"nodes": [0, len(nodes) - 1]}],
        "nodes": nodes,
        "meshes": [mesh],
        "materials": [
            {"name": "skin", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.5, 1]}}
        ],
        "skins": [{"joints": [index[b] for b in names], "inverseBindMatrices": 4}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(binary)}],
    }
    text = json.dumps(document).encode("utf-8")
    text += b" " * (-len(text) % 4)
    total = 12 + 8 + len(text) + 8 + len(binary)
    return (
        struct.pack("<III", 0x46546C67, 2, total)
        + struct.pack("<II", len(text), 0x4E4F534A)
        + text
        + struct.pack("<II", len(binary), 0x004E4942)
        + binary
    )
