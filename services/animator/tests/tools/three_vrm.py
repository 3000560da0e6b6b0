"""Run `three_vrm_probe.mjs` (three.js + three-vrm in headless Chromium) from Python tests.

`require_three_vrm()` returns `probe(jobs) -> results`, or skips naming what is missing (node,
the npm packages, /usr/bin/chromium); under CI, where the bootstrap installs them, a missing
piece fails instead. Loaded by path from the tests (--import-mode=importlib).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Any

SCRIPT = Path(__file__).with_name("three_vrm_probe.mjs")
CHROMIUM = Path(os.environ.get("CHROMIUM", "/usr/bin/chromium"))
PACKAGES = ("three", "@pixiv/three-vrm", "@pixiv/three-vrm-animation", "playwright-core")


def unavailable() -> str | None:
    node = shutil.which("node")
    if node is None:
        return "node is not installed, so three-vrm cannot run"
    if not CHROMIUM.exists():
        return f"{CHROMIUM} is missing (Debian package chromium)"
    probe = subprocess.run(
        [node, "-e", ";".join(f"require.resolve({json.dumps(p)})" for p in PACKAGES)],
        cwd=SCRIPT.parent,
        capture_output=True,
        text=True,
        check=False,
    )
    if probe.returncode != 0:
        return f"npm packages {', '.join(PACKAGES)} are not installed (run `npm ci`)"
    return None


def require_three_vrm() -> Any:
    import pytest

    reason = unavailable()
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    return probe


def probe(jobs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each job: {"vrm": bytes, "vrma": bytes | None, "rawAnimation": bool, "times": [...],
    "bones": [...], "set": {expression: value}}; returns what three-vrm saw, one result per
    job (per time: bone positions, lookAt, expression weights, morph influences by name)."""
    node = shutil.which("node")
    assert node is not None
    with tempfile.TemporaryDirectory() as tmp:
        specs = []
        for i, job in enumerate(jobs):
            vrm = Path(tmp) / f"{i}.vrm"
            vrm.write_bytes(job["vrm"])
            vrma = None
            if job.get("vrma") is not None:
                vrma = Path(tmp) / f"{i}.vrma"
                vrma.write_bytes(job["vrma"])
            specs.append(
                {
                    "vrm": str(vrm),
                    "vrma": str(vrma) if vrma else None,
                    "rawAnimation": bool(job.get("rawAnimation", False)),
                    "times": list(job.get("times", [])),
                    "bones": list(job.get("bones", [])),
                    "set": dict(job.get("set", {})),
                }
            )
        request = Path(tmp) / "request.json"
        request.write_text(json.dumps({"jobs": specs}))
        result = subprocess.run(
            [node, str(SCRIPT), str(request)],
            cwd=SCRIPT.parent,
            capture_output=True,
            text=True,
            check=False,
            timeout=180,
        )
    if result.returncode != 0:
        raise RuntimeError(f"three-vrm probe failed: {result.stderr.strip()[-2000:]}")
    out: dict[str, Any] = json.loads(result.stdout)
    results: list[dict[str, Any]] = out["results"]
    for r in results:
        r["console"] = out["console"]
    return results
