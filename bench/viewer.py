"""The viewer's click-to-first-frame against `/v1/animate` of the same request (issue 18).

`viewer_probe.mjs` drives NOVA's viewer (`GET /`) in Debian's headless Chromium: each round clicks
Animate on `TEN_SECOND_LINE` (speaker jl, kinematic, the default character) and reads the page's
`viewer.firstFrameMs` (click to the first frame drawn) and its Performance marks, then posts the
page's own `/v1/animate` request from the probe process and times it; one warm-up round first
(none in a smoke run of one round, whose numbers mean nothing).
The target: the median of the per-round ratios at most 1.5 (the page adds little of its own).
The services are those of the `/v1/animate` figures (unpinned), on this machine's cores.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
from pathlib import Path
from typing import Any, Final

from bench.figures import Figure, Missing, Row

PROBE: Final = Path(__file__).with_name("viewer_probe.mjs")
CHROMIUM: Final = Path("/usr/bin/chromium")
RATIO_TARGET: Final = 1.5
"""Issue 18: click to first frame at most 1.5x the `/v1/animate` latency of the same request."""
TEN_SECOND_LINE: Final = (
    "Maybe Bob will pay. Hello, big world! We will destroy the entire planet, and nobody will "
    "stop us now, because the rebels have lost their secret plans and their hope as well."
)
"""About 10 s of espeak-ng speech at its default 175 words per minute."""
TIMEOUT_S: Final = 600.0
WARMUP: Final = 1
"""Clicks before the measured ones (the first compiles the shaders and uploads the mesh)."""
LABEL: Final = "viewer click → first frame"


def _median(rounds: list[dict[str, Any]], key: str) -> float:
    return float(statistics.median(r[key] for r in rounds))


def _mark_median(rounds: list[dict[str, Any]], name: str) -> float:
    return float(statistics.median(r["timings"][name] for r in rounds))


def viewer_figures(nova_url: str, rounds: int) -> list[Row]:
    """The figures of the module docstring, over `rounds` measured clicks."""
    if shutil.which("node") is None or not CHROMIUM.exists():
        return [Missing(LABEL, f"needs node and {CHROMIUM} (Debian's chromium)")]
    run = subprocess.run(
        ["node", str(PROBE), nova_url, str(rounds), str(WARMUP if rounds > 1 else 0),
         TEN_SECOND_LINE],
        cwd=PROBE.parent, capture_output=True, text=True, timeout=TIMEOUT_S, check=False,
    )  # fmt: skip
    if run.returncode != 0:
        return [Missing(LABEL, f"the probe failed: {run.stderr.strip()[-300:]}")]
    seen = json.loads(run.stdout)
    if "failure" in seen:
        return [Missing(LABEL, f"the probe failed: {seen['failure'][:300]}")]
    measured: list[dict[str, Any]] = seen["rounds"]
    ratios = [r["firstFrameMs"] / r["animateMs"] for r in measured]
    cores = len(os.sched_getaffinity(0))
    decode = [r["timings"]["first-frame"] - r["timings"]["clip-received"] for r in measured]
    return [
        Figure("viewer_first_frame_p50_ms",
               f"{LABEL}, 10 s line, Chromium, {cores} cores ({len(measured)} clicks), p50",
               _median(measured, "firstFrameMs"), "ms"),
        Figure("viewer_clip_answered_p50_ms", "  of which until /v1/animate answered, p50",
               _mark_median(measured, "clip-answered"), "ms"),
        Figure("viewer_decode_p50_ms", "  of which clip received → first frame drawn, p50",
               float(statistics.median(decode)), "ms"),
        Figure("viewer_animate_p50_ms", "  /v1/animate of the page's request, same run, p50",
               _median(measured, "animateMs"), "ms"),
        Figure("viewer_first_frame_ratio",
               "  ratio first frame ÷ /v1/animate (median of the rounds)",
               float(statistics.median(ratios)), "×", target=RATIO_TARGET),
    ]  # fmt: skip
