"""Face weights as .vrma expressions: presets by projection onto their binds, brows as custom
expressions, both written as expression nodes three-vrm-animation reads (translation x)."""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest

from animator.export.vrm_expression_weights import expression_weights
from animator.export.vrma import encode_vrma
from gesture_tools.synthetic.motion import demo_motion

TARGETS = ["jawOpen", "mouthFunnel", "mouthPucker", "eyeBlinkLeft", "eyeBlinkRight",
           "browInnerUp"]  # fmt: skip
PRESETS = {
    "aa": {"jawOpen": 1.0},
    "ou": {"mouthFunnel": 0.6, "mouthPucker": 0.8},
    "blink": {"eyeBlinkLeft": 1.0, "eyeBlinkRight": 1.0},
    "lookUp": {"jawOpen": 1.0},
    "sad": {"missingTarget": 1.0},
}


def test_presets_are_projections_and_brows_are_custom() -> None:
    w = np.array(
        [
            [1.0, 0, 0, 0, 0, 0],  # the face shows exactly aa
            [0, 0.3, 0.4, 0, 0, 0.5],  # half of ou, brows half up
            [0, 0, 0, 1.0, 0, 0],  # a left wink: half a blink
        ]
    )
    out = expression_weights(TARGETS, w, PRESETS)
    assert set(out) == {"aa", "ou", "blink", "browInnerUp"}  # no look*, none with missing targets
    assert out["aa"].tolist() == pytest.approx([1.0, 0.0, 0.0])
    assert out["ou"].tolist() == pytest.approx([0.0, 0.5, 0.0])
    assert out["blink"].tolist() == pytest.approx([0.0, 0.0, 0.5])
    assert out["browInnerUp"].tolist() == pytest.approx([0.0, 0.5, 0.0])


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
