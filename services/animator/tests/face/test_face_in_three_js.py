"""The .glb's face through its real consumer: three.js's GLTFLoader in Debian's headless
Chromium reads the morph targets by name and animates `morphTargetInfluences` with our weights."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animator.character.character import load_character
from animator.export.gltf import encode_glb
from animator.planning import realize_kinematic
from gesture_schemas import GestureScript

PROBE = Path(__file__).with_name("three_face_probe.mjs")
EXAMPLE = Path(__file__).parents[4] / "api-schemas" / "examples" / "gesture-script.face.json"
CHROMIUM = Path("/usr/bin/chromium")


def _unavailable() -> str | None:
    if shutil.which("node") is None:
        return "node is not installed"
    if not CHROMIUM.exists():
        return f"{CHROMIUM} is not installed (Debian package chromium)"
    probe = subprocess.run(
        ["node", "-e", "require('three'); require('playwright-core')"],
        cwd=PROBE.parent, capture_output=True, text=True, check=False,
    )  # fmt: skip
    if probe.returncode != 0:
        return "npm packages three / playwright-core missing (run `npm ci`)"
    return None


def test_three_js_plays_our_face_weights(tmp_path: Path) -> None:
    reason = _unavailable()
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    script = GestureScript.model_validate_json(EXAMPLE.read_text("utf-8"))
    motion = realize_kinematic(script, load_character("default"), fps=30, seed=1)
    assert motion.face is not None
    glb = tmp_path / "face.glb"
    glb.write_bytes(encode_glb(motion))
    frames = [3, 9, 14, 20, 30, motion.frame_count - 1]
    times = [k / motion.fps for k in frames]
    result = subprocess.run(
        ["node", str(PROBE), str(glb), json.dumps(times)],
        cwd=PROBE.parent, capture_output=True, text=True, timeout=180, check=False,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    seen = json.loads(result.stdout)
    assert seen["errors"] == []
    assert seen["names"] == list(motion.face.target_names)
    assert seen["targetCount"] == len(motion.face.target_names)
    assert seen["morphTracks"] == ["body.morphTargetInfluences"]
    influences = np.array(seen["frames"])
    expected = motion.face.weights[frames]
    assert np.abs(influences - expected).max() < 1e-5
    assert expected.max() > 0.5  # the compared frames do move the face
