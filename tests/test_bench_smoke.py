"""`python -m bench --smoke`: the benchmark table prints and every figure is a finite number.

One iteration of each figure (the numbers mean nothing; no time is asserted). A figure that
could not be measured is a `not measured` row, which must name its reason.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

# The smoke run starts both services, a batch worker and Chromium once each; on a loaded two-core
# machine that took six minutes, above the suite-wide 300 s limit.
pytestmark = pytest.mark.timeout(660)


def test_the_smoke_run_prints_a_table_of_finite_figures(repo_root: Path, tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    run = subprocess.run(
        [sys.executable, "-m", "bench", "--smoke", "--json", str(out)],
        cwd=repo_root,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    stdout = run.stdout
    assert "os.cpu_count() = " in stdout and "machine: " in stdout
    assert "SMOKE RUN" in stdout and "pinned to CPU" in stdout
    document = json.loads(out.read_text("utf-8"))
    figures: dict[str, float] = document["figures"]
    assert "planning_median_ms" in figures
    for key, value in figures.items():
        assert isinstance(value, int | float) and math.isfinite(value), (key, value)
    table = stdout.splitlines()
    header = next(i for i, line in enumerate(table) if line.startswith("figure"))
    rows = [line for line in table[header + 1 :] if line.strip()]
    assert len(rows) == len(figures) + len(document["missing"])
    for label, reason in document["missing"].items():
        assert any(line.startswith(label) and reason[:40] in line for line in rows), label
