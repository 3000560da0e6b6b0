"""The face geometry: ARKit-named targets that visibly move the face and nothing else."""

from __future__ import annotations

import numpy as np

from animator.character.mesh import body_mesh, face_morph_targets
from animator.face.vrm_expressions import VRM_PRESETS, vrm_expression_table

ARKIT_TEXT = """
browDownLeft browDownRight browInnerUp browOuterUpLeft browOuterUpRight cheekPuff
cheekSquintLeft cheekSquintRight eyeBlinkLeft eyeBlinkRight eyeLookDownLeft
eyeLookDownRight eyeLookInLeft eyeLookInRight eyeLookOutLeft eyeLookOutRight eyeLookUpLeft
eyeLookUpRight eyeSquintLeft eyeSquintRight eyeWideLeft eyeWideRight jawForward jawLeft
jawOpen jawRight mouthClose mouthDimpleLeft mouthDimpleRight mouthFrownLeft
mouthFrownRight mouthFunnel mouthLeft mouthLowerDownLeft mouthLowerDownRight
mouthPressLeft mouthPressRight mouthPucker mouthRight mouthRollLower mouthRollUpper
mouthShrugLower mouthShrugUpper mouthSmileLeft mouthSmileRight mouthStretchLeft
mouthStretchRight mouthUpperUpLeft mouthUpperUpRight noseSneerLeft noseSneerRight
tongueOut
"""
ARKIT_BLENDSHAPES = frozenset(ARKIT_TEXT.split())
"""Apple ARKit's 52 ARFaceAnchor.BlendShapeLocation names."""

HEAD_PARTS = frozenset(
    {"head", "upperLip", "lowerLip", "mouth", "leftBrow", "rightBrow", "leftEyelid", "rightEyelid"}
)


def test_at_least_14_targets_all_named_as_arkit_blendshapes() -> None:
    names = face_morph_targets().names
    assert len(names) >= 14 and len(set(names)) == len(names)
    assert set(names) <= ARKIT_BLENDSHAPES


def test_every_target_moves_the_face_visibly_and_nothing_else() -> None:
    mesh = body_mesh()
    targets = face_morph_targets()
    owners = {mesh.part_names[i] for i in mesh.part_of_vertex[targets.vertex_indices]}
    assert owners <= HEAD_PARTS
    for name, offsets in zip(targets.names, targets.offsets_m, strict=True):
        assert np.linalg.norm(offsets, axis=1).max() >= 0.002, name  # at least 2 mm somewhere


def test_left_and_right_targets_mirror_each_other() -> None:
    mesh = body_mesh()
    targets = face_morph_targets()
    dense = targets.dense()
    for left in [n for n in targets.names if n.endswith("Left")]:
        right = left[: -len("Left")] + "Right"
        a, b = dense[targets.names.index(left)], dense[targets.names.index(right)]
        moved_a, moved_b = np.abs(a).max(axis=1) > 1e-9, np.abs(b).max(axis=1) > 1e-9
        # The left target moves the character's left (+y) side, the right one the right.
        assert mesh.vertices_m[moved_a, 1].mean() > 0 > mesh.vertices_m[moved_b, 1].mean(), left
        # Same displacements, y mirrored (compared as sorted magnitudes per axis).
        for axis in range(3):
            assert np.allclose(np.sort(np.abs(a[moved_a, axis])), np.sort(np.abs(b[moved_b, axis])))


def test_a_blink_covers_the_eye_with_the_lid() -> None:
    mesh = body_mesh()
    targets = face_morph_targets()
    dense = targets.dense()
    for side in ("Left", "Right"):
        eye = mesh.vertices_m[mesh.part_vertices(f"{side.lower()}Eye")]
        lid_index = mesh.part_vertices(f"{side.lower()}Eyelid")
        rest = mesh.vertices_m[lid_index]
        closed = rest + dense[targets.names.index(f"eyeBlink{side}"), lid_index]
        # Open: the lid sits above the eye's middle; closed: it spans the whole eye.
        assert rest[:, 2].min() > eye[:, 2].mean()
        assert closed[:, 2].min() <= eye[:, 2].min() and closed[:, 2].max() >= eye[:, 2].max()
        assert closed[:, 0].max() > eye[:, 0].max()  # in front of it


def test_jaw_open_parts_the_lips_and_mouth_close_shuts_them_again(lip_gap_m: object) -> None:
    from collections.abc import Callable

    assert callable(lip_gap_m)
    gap: Callable[..., np.ndarray] = lip_gap_m
    names = face_morph_targets().names
    weights = np.zeros((3, len(names)))
    weights[1:, names.index("jawOpen")] = 1.0
    weights[2, names.index("mouthClose")] = 1.0
    rest, open_, closed = gap(weights, names)
    assert abs(rest) < 0.001 and abs(closed - rest) < 1e-9 and open_ > 0.015


def test_vrm_presets_bind_existing_targets() -> None:
    table = vrm_expression_table()
    for preset in ("aa", "ih", "ou", "ee", "oh", "blink", "blinkLeft", "blinkRight"):
        assert table.presets[preset], preset
    assert set(table.presets) <= set(VRM_PRESETS)
    names = set(face_morph_targets().names)
    assert all(set(binds) <= names for binds in table.presets.values())


def test_the_documented_vrm_table_is_the_data() -> None:
    import re
    from pathlib import Path

    doc = Path(__file__).parents[4] / "docs" / "face-animation.md"
    rows = re.findall(r"^\| `(\w+)` \| (`.*) \|$", doc.read_text("utf-8"), flags=re.MULTILINE)
    documented = {
        preset: {name: float(w) for name, w in re.findall(r"`(\w+)` ([0-9.]+)", binds)}
        for preset, binds in rows
    }
    assert documented == vrm_expression_table().presets
