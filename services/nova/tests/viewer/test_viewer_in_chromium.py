"""The viewer at NOVA's `GET /` in Debian's headless Chromium (playwright-core, /usr/bin/chromium).

NOVA and the animator run as real processes (`launched_services`); the test uploads a VRM avatar
to the animator (built by the animator tests' own `make_vrm`), then `viewer_probe.mjs` types a
line, animates it, seeks, crafts a bad request, plays jl and mr side by side and plays the
avatar (its .vrma through three-vrm, then its own .glb), and reports what the page showed. Each
test checks one property of that run against the API's own answers. Timings are printed, never
asserted: the click-to-first-frame figure is `make bench`'s (bench/viewer.py).
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from gesture_tools.launch.launched import launched_services

PROBE = Path(__file__).with_name("viewer_probe.mjs")
REPO_ROOT = Path(__file__).resolve().parents[4]
MAKE_VRM = REPO_ROOT / "services" / "animator" / "tests" / "tools" / "make_vrm.py"
AVATAR_ID = "viewer-avatar"
AVATAR_NAME = "Viewer test avatar"
CHROMIUM = Path("/usr/bin/chromium")
SCREENSHOT_ENV = "NOVA_VIEWER_SCREENSHOT"
"""Where to save the screenshot (docs/viewer.png refreshes the README's); default a temp file."""
TEN_SECOND_LINE = (
    "Maybe Bob will pay. Hello, big world! We will destroy the entire planet, and nobody will "
    "stop us now, because the rebels have lost their secret plans and their hope as well."
)
"""About 10 s of espeak-ng speech at its default 175 words per minute."""


def _make_vrm() -> Callable[..., bytes]:
    """The animator tests' VRM 1.0 builder (loaded by path, as their conftest does)."""
    spec = importlib.util.spec_from_file_location("viewer_make_vrm", MAKE_VRM)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    make: Callable[..., bytes] = module.make_vrm
    return make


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


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[dict[str, Any], httpx.Client]]:
    """One browser session against freshly launched services, and a client for NOVA."""
    reason = _unavailable()
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    data_dir = tmp_path_factory.mktemp("nova-data")
    screenshot = os.environ.get(SCREENSHOT_ENV) or str(data_dir / "viewer.png")
    env = {"NOVA_DATA_DIR": str(data_dir), "ANIMATOR_DATA_DIR": str(data_dir / "animator")}
    with launched_services(env=env, cwd=REPO_ROOT) as services:
        avatar = _make_vrm()(height_m=1.5, arm_factor=1.3, fingers=False, name=AVATAR_NAME)
        with httpx.Client(base_url=services.animator_url, timeout=60, trust_env=False) as animator:
            uploaded = animator.post(
                "/v1/characters", files={"avatar": ("a.vrm", avatar)}, data={"id": AVATAR_ID}
            )
            assert uploaded.status_code == 201, uploaded.text
        result = subprocess.run(
            ["node", str(PROBE), services.nova_url, screenshot, TEN_SECOND_LINE, AVATAR_ID],
            cwd=PROBE.parent, capture_output=True, text=True, timeout=240, check=False,
        )  # fmt: skip
        assert result.returncode == 0, result.stderr[-2000:]
        seen: dict[str, Any] = json.loads(result.stdout)
        assert "failure" not in seen, seen["failure"]
        cold = ", ".join(f"{k} {v:.0f}" for k, v in seen["timingsCold"].items())
        marks = ", ".join(f"{k} {v:.0f}" for k, v in seen["timingsWarm"].items())
        print(
            f"\nviewer: click to first frame {seen['firstFrameMs']:.0f} ms (cold), "
            f"{seen['firstFrameWarmMs']:.0f} ms (warm); /v1/animate of the same request "
            f"{seen['animateLatencyMs']:.0f} ms; ratio (warm) "
            f"{seen['firstFrameWarmMs'] / seen['animateLatencyMs']:.2f}; "
            f"marks (ms after the click), cold: {cold}; warm: {marks}"
        )
        with httpx.Client(base_url=services.nova_url, timeout=120, trust_env=False) as nova:
            yield seen, nova


def test_the_page_loads_without_console_errors_and_only_talks_to_its_origin(
    run: tuple[dict[str, Any], httpx.Client],
) -> None:
    seen, nova = run
    assert seen["errors"]["load"] == []
    assert seen["errors"]["animate"] == []
    assert seen["offOrigin"] == []
    assert seen["loadState"] == "idle"
    speakers = [s["speaker"] for s in nova.get("/v1/speakers").json()["speakers"]]
    assert seen["speakers"] == speakers
    for testid in ("text", "speaker", "mode", "animate", "stage", "timeline", "script"):
        assert testid in seen["testids"]


def test_typing_a_line_and_animating_reaches_playing_with_audio(
    run: tuple[dict[str, Any], httpx.Client],
) -> None:
    seen, _ = run
    assert seen["animateState"] == "playing", seen["animateError"]
    assert seen["hasAudio"] is True
    # The clip was asked for with the text as espeak speech; the audio's TaggedSpeech
    # (/v1/speech) has the same words and timings as the script planned from that request.
    assert seen["request"]["speech"] == {
        "format": "espeak",
        "language": "en",
        "document": TEN_SECOND_LINE,
    }
    words = seen["speech"]["words"]
    assert [(w["text"], w["start"], w["end"]) for w in words] == [
        (w["text"], w["start"], w["end"]) for w in seen["scriptWords"]
    ]
    # The clip covers the espeak-ng speech the page animated (its words' end).
    assert seen["duration_s"] >= words[-1]["end"] - 0.05


def test_the_hands_move_between_rest_and_a_stroke(run: tuple[dict[str, Any], httpx.Client]) -> None:
    pixels = run[0]["pixels"]
    assert sorted(pixels["handBones"]) == ["leftHand", "rightHand"]
    assert pixels["shownTime"] == pytest.approx(pixels["strokeT"])
    rest, stroke = pixels["restRect"], pixels["strokeRect"]
    moved_px = abs(rest["x0"] - stroke["x0"]) + abs(rest["y0"] - stroke["y0"])
    assert moved_px > 10  # the hand bones project elsewhere at the stroke
    changed_in = pixels["changedIn"] / pixels["totalIn"]
    changed_out = pixels["changedOut"] / pixels["totalOut"]
    assert changed_in > 0.05
    assert changed_in > 3 * changed_out  # the change is where the hands are
    assert pixels["current"]  # the gesture at the stroke is highlighted in the script


def test_the_script_panel_lists_the_responses_gestures(
    run: tuple[dict[str, Any], httpx.Client],
) -> None:
    seen, nova = run
    body = {k: v for k, v in seen["request"].items() if k != "animation"}
    script = nova.post("/v1/scripts", json=body).json()
    gestures = [g for unit in script["units"] for g in unit["gestures"]]
    assert gestures
    assert [row["lexeme"] for row in seen["panel"]] == [g["lexeme"] for g in gestures]
    assert [row["start"] for row in seen["panel"]] == [g["start"] for g in gestures]
    assert seen["timelineBars"] == len(gestures)
    for row, gesture in zip(seen["panel"], gestures, strict=True):
        assert gesture["handedness"] in row["text"]
        assert gesture["phase_structure"] in row["text"]
        trigger = gesture["provenance"].get("trigger_words")
        if trigger:
            assert trigger in row["text"]


def test_a_bad_request_shows_the_problems_detail(run: tuple[dict[str, Any], httpx.Client]) -> None:
    seen, nova = run
    request = {**seen["request"], "speaker": "nobody-such"}
    problem = nova.post("/v1/animate", json=request)
    assert problem.status_code == 404
    assert seen["badState"] == "error"
    assert seen["badError"] == problem.json()["detail"]
    assert "empty" in seen["emptyError"]


def test_side_by_side_plays_jl_and_mr(run: tuple[dict[str, Any], httpx.Client]) -> None:
    seen, _ = run
    assert seen["sideState"] == "playing", seen["sideError"]
    assert seen["errors"]["side"] == []
    side = seen["side"]
    assert side["canvases"] == 2
    assert side["labels"] == [["jl", "jl"], ["mr", "mr"]]
    assert all(d > 5 for d in side["clips"])
    assert all(n > 0 for n in side["gestures"])


def test_the_download_buttons_save_each_format(run: tuple[dict[str, Any], httpx.Client]) -> None:
    downloads = run[0]["downloads"]
    assert downloads["glb"]["name"] == "clip.glb"
    assert downloads["glb"]["head"].startswith("glTF")
    assert downloads["vrma"]["name"] == "clip.vrma"
    assert downloads["vrma"]["head"].startswith("glTF")
    assert downloads["bvh"]["name"] == "clip.bvh"
    assert downloads["bvh"]["head"].startswith("HIERARCHY")
    assert downloads["json"]["head"].lstrip().startswith("{")
    assert downloads["script"]["name"] == "script.json"
    assert downloads["script"]["head"].lstrip().startswith("{")


def test_the_character_list_is_the_animators_with_the_uploaded_avatar(
    run: tuple[dict[str, Any], httpx.Client],
) -> None:
    seen, nova = run
    listed = nova.get("/v1/characters").json()["characters"]
    assert [(c["id"], c["uploaded"]) for c in seen["characters"]] == [
        (c["id"], c["uploaded"]) for c in listed
    ]
    assert [c["id"] for c in listed if c["uploaded"]] == [AVATAR_ID]
    assert {"default", "jl", "mr"} <= {c["id"] for c in listed}


@pytest.mark.parametrize("path", ["vrma", "glb"])
def test_the_uploaded_avatar_plays_and_moves_its_hands(
    run: tuple[dict[str, Any], httpx.Client], path: str
) -> None:
    """With three-vrm, the avatar's .vrma on its own .vrm; without, its own animated .glb."""
    seen, _ = run
    assert seen["threeVrm"] is True  # package.json's @pixiv/three-vrm, served by NOVA
    assert seen["errors"]["avatar"] == []
    played = seen["avatar"][path]
    assert played["state"] == "playing", played["error"]
    assert played["format"] == path
    assert played["request"]["animation"]["character"] == AVATAR_ID
    assert played["vrm"] is (path == "vrma")
    if path == "vrma":
        assert played["meta"] == AVATAR_NAME  # three-vrm read the uploaded file's VRM meta
    assert played["duration_s"] >= seen["speech"]["words"][-1]["end"] - 0.05
    pixels = played["pixels"]
    # three-vrm names the humanoid bones; the .glb keeps the file's own node names (J_leftHand)
    left, right = sorted(pixels["handBones"])
    assert left.endswith("leftHand") and right.endswith("rightHand")
    rest, stroke = pixels["restRect"], pixels["strokeRect"]
    assert abs(rest["x0"] - stroke["x0"]) + abs(rest["y0"] - stroke["y0"]) > 10
    assert pixels["changedIn"] / pixels["totalIn"] > 0.05
