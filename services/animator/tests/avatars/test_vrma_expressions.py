"""Face weights as .vrma expressions: visemes and blinks as a non-negative decomposition of
the face onto the presets' binds (re-composed, they come closest to the face), brows as custom
expressions, no emotions; all written as expression nodes three-vrm-animation reads."""

from __future__ import annotations

import itertools
import json
import struct

import numpy as np
import pytest

from animator.export.vrm_expression_weights import (
    expression_weights,
    nonnegative_least_squares,
)
from animator.export.vrma import encode_vrma
from animator.face.vrm_expressions import vrm_expression_table
from gesture_tools.synthetic.motion import demo_motion

TARGETS = ["jawOpen", "mouthFunnel", "mouthPucker", "eyeBlinkLeft", "eyeBlinkRight",
           "browInnerUp"]  # fmt: skip
PRESETS = {
    "aa": {"jawOpen": 1.0},
    "oh": {"jawOpen": 0.5, "mouthFunnel": 1.0},
    "ou": {"mouthFunnel": 0.6, "mouthPucker": 0.8},
    "blink": {"eyeBlinkLeft": 1.0, "eyeBlinkRight": 1.0},
    "blinkLeft": {"eyeBlinkLeft": 1.0},
    "blinkRight": {"eyeBlinkRight": 1.0},
    "lookUp": {"jawOpen": 1.0},
    "sad": {"browInnerUp": 1.0},
    "ee": {"missingTarget": 1.0},
}


def test_visemes_and_blinks_decompose_the_face_and_brows_are_custom() -> None:
    w = np.array(
        [
            [1.0, 0, 0, 0, 0, 0],  # the face shows exactly aa
            [0.5, 1.0, 0, 0, 0, 0.5],  # exactly oh, brows half up
            [0, 0, 0, 1.0, 1.0, 0],  # a full blink
            [0, 0, 0, 1.0, 0.25, 0],  # a blink a quarter closed, the left lid all the way
        ]
    )
    out = expression_weights(TARGETS, w, PRESETS, custom_targets=["browInnerUp"])
    # no look*, no emotion (the speech drives neither), none with targets the face lacks
    assert set(out) == {"aa", "oh", "ou", "blink", "blinkLeft", "blinkRight", "browInnerUp"}
    assert out["aa"].tolist() == pytest.approx([1.0, 0.0, 0.0, 0.0], abs=1e-9)
    assert out["oh"].tolist() == pytest.approx([0.0, 1.0, 0.0, 0.0], abs=1e-9)
    assert out["ou"].tolist() == pytest.approx([0.0, 0.0, 0.0, 0.0], abs=1e-9)
    # a full blink is one blink, not also a full blinkLeft and blinkRight
    assert out["blink"].tolist() == pytest.approx([0.0, 0.0, 1.0, 0.25], abs=1e-6)
    assert out["blinkLeft"].tolist() == pytest.approx([0.0, 0.0, 0.0, 0.75], abs=1e-6)
    assert out["blinkRight"].tolist() == pytest.approx([0.0, 0.0, 0.0, 0.0], abs=1e-6)
    assert out["browInnerUp"].tolist() == pytest.approx([0.0, 0.5, 0.0, 0.0])


def exact_nnls(basis: np.ndarray, face: np.ndarray) -> np.ndarray:
    """Non-negative least squares by brute force: the best of the unconstrained least squares
    on every subset of presets whose solution is non-negative (the optimum is one of them)."""
    best, best_cost = np.zeros(len(basis)), float(face @ face)
    for size in range(1, len(basis) + 1):
        for subset in itertools.combinations(range(len(basis)), size):
            x_s = np.linalg.lstsq(basis[list(subset)].T, face, rcond=None)[0]
            if np.all(x_s >= 0):
                x = np.zeros(len(basis))
                x[list(subset)] = x_s
                cost = float(np.sum((x @ basis - face) ** 2))
                if cost < best_cost - 1e-15:
                    best, best_cost = x, cost
    return best


def test_the_decomposition_is_the_nonnegative_least_squares_solution() -> None:
    table = vrm_expression_table()
    visemes = ("aa", "ih", "ou", "ee", "oh")
    columns = sorted({t for v in visemes for t in table.presets[v]})
    basis = np.array([[table.presets[v].get(t, 0.0) for t in columns] for v in visemes])
    rng = np.random.default_rng(4)
    faces = rng.uniform(0.0, 0.7, size=(200, len(columns)))
    faces[:50] = rng.uniform(0.0, 0.6, size=(50, len(visemes))) @ basis  # exact mixes
    ours = nonnegative_least_squares(basis, faces)
    reference = np.array([exact_nnls(basis, f) for f in faces])
    assert np.abs(ours - reference).max() < 1e-9
    assert np.abs(ours[:50] @ basis - faces[:50]).max() < 1e-6
    # optimality (KKT): no preset can lower the error by growing, none in use by shrinking
    gradient = (ours @ basis - faces) @ basis.T
    assert np.all(ours >= 0) and np.all(gradient > -1e-9)
    assert np.all(np.abs(gradient[ours > 1e-9]) < 1e-9)


def test_expressions_become_vrma_expression_nodes() -> None:
    motion = demo_motion(1.0, 10, seed=1)
    weights = {"aa": np.linspace(0, 1, motion.frame_count), "browInnerUp": np.zeros(11)}
    data = encode_vrma(motion, expressions=weights)
    n, _ = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20 : 20 + n])
    ext = doc["extensions"]["VRMC_vrm_animation"]["expressions"]
    assert set(ext["preset"]) == {"aa"} and set(ext["custom"]) == {"browInnerUp"}
    node = ext["preset"]["aa"]["node"]
    channel = next(c for c in doc["animations"][0]["channels"] if c["target"]["node"] == node)
    assert channel["target"]["path"] == "translation"
    sampler = doc["animations"][0]["samplers"][channel["sampler"]]
    accessor = doc["accessors"][sampler["output"]]
    view = doc["bufferViews"][accessor["bufferView"]]
    binary = data[20 + n + 8 :]
    values = np.frombuffer(binary, np.float32, accessor["count"] * 3, view["byteOffset"])
    assert values.reshape(-1, 3)[:, 0].tolist() == pytest.approx(weights["aa"].tolist(), abs=1e-6)
