"""Benchmark of kinematic realization: a 58 s script (25 gestures in 8 units) at 30 fps.

The budget (issue 5): well under 30 ms on one core for `realize_kinematic`, leaving the rest of
a 50 ms request to the glTF encoder. `bench_kinematic` reports the median and 95th percentile;
it asserts nothing (performance is measured, not tested).
"""

from __future__ import annotations

import time

import numpy as np

from animator.character.character import load_character
from animator.planning.planner import plan_tracks
from animator.planning.realize import realize_kinematic
from gesture_tools.synthetic.scripts import dense_script

BENCH_DURATION_S = 58.0
BENCH_UNITS = 8
BENCH_GESTURES = 25
BENCH_FPS = 30


def bench_kinematic(repeats: int) -> dict[str, float]:
    """Time `realize_kinematic` on the benchmark script `repeats` times (after one warm-up).

    Returns milliseconds: `median_ms`, `p95_ms`, `min_ms`, and the same for planning alone
    (`plan_median_ms`), plus the script's size (`frames`, `gestures`, `units`, `duration_s`).
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    character = load_character("default")
    script = dense_script(BENCH_DURATION_S, BENCH_UNITS, BENCH_GESTURES)
    motion = realize_kinematic(script, character, fps=BENCH_FPS, seed=0)  # warm-up, caches
    total: list[float] = []
    plan: list[float] = []
    for k in range(repeats):
        t0 = time.perf_counter()
        realize_kinematic(script, character, fps=BENCH_FPS, seed=k)
        t1 = time.perf_counter()
        plan_tracks(script, character, seed=k)
        t2 = time.perf_counter()
        total.append((t1 - t0) * 1e3)
        plan.append((t2 - t1) * 1e3)
    return {
        "median_ms": float(np.median(total)),
        "p95_ms": float(np.percentile(total, 95)),
        "min_ms": float(np.min(total)),
        "plan_median_ms": float(np.median(plan)),
        "frames": float(motion.frame_count),
        "gestures": float(len(script.gestures())),
        "units": float(len(script.units)),
        "duration_s": float(script.duration),
    }


if __name__ == "__main__":
    for name, value in bench_kinematic(30).items():
        print(f"{name}: {value:.2f}")
