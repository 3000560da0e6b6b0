"""The viewer at NOVA's `GET /` in Debian's headless Chromium (playwright-core, /usr/bin/chromium).

NOVA and the animator run as real processes (`launched_services`); `viewer_probe.mjs` types a
line, animates it, seeks, crafts a bad request and plays jl and mr side by side, and reports what
the page showed. Each test checks one property of that run against the API's own answers.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from gesture_tools.launch.launched import launched_services

PROBE = Path(__file__).with_name("viewer_probe.mjs")
REPO_ROOT = Path(__file__).resolve().parents[4]
CHROMIUM = Path("/usr/bin/chromium")
SCREENSHOT_ENV = "NOVA_VIEWER_SCREENSHOT"
"""Where to save the screenshot (docs/viewer.png refreshes the README's); default a temp file."""
TEN_SECOND_LINE = (
    "Maybe Bob will pay. Hello, big world! We will destroy the entire planet, and nobody will "
    "stop us now, because the rebels have lost their secret plans and their hope as well."
)
"""About 10 s of espeak-ng speech at its default 175 words per minute."""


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
    with launched_services(env={"NOVA_DATA_DIR": str(data_dir)}, cwd=REPO_ROOT) as services:
        result = subprocess.run(
            ["node", str(PROBE), services.nova_url, screenshot, TEN_SECOND_LINE],
            cwd=PROBE.parent, capture_output=True, text=True, timeout=240, check=False,
        )  # fmt: skip
        assert result.returncode == 0, result.stderr[-2000:]
        seen: dict[str, Any] = json.loads(result.stdout)
        assert "failure" not in seen, seen["failure"]
        print(
            f"\nviewer: click to first frame {seen['firstFrameMs']:.0f} ms (cold), "
            f"{seen['firstFrameWarmMs']:.0f} ms (warm); /v1/animate of the same request "
            f"{seen['animateLatencyMs']:.0f} ms; ratio (warm) "
            f"{seen['firstFrameWarmMs'] / seen['animateLatencyMs']:.2f}"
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
    # The clip covers the espeak-ng speech the page animated (its words' end).
    last_word_end = seen["request"]["speech"]["words"][-1]["end"]
    assert seen["duration_s"] >= last_word_end - 0.05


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
    assert downloads["bvh"]["name"] == "clip.bvh"
    assert downloads["bvh"]["head"].startswith("HIERARCHY")
    assert downloads["json"]["head"].lstrip().startswith("{")
    assert downloads["script"]["name"] == "script.json"
    assert downloads["script"]["head"].lstrip().startswith("{")
