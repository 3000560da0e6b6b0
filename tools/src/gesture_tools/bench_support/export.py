"""Benchmarks of the exporters on a synthetic 58 s motion (`gesture_tools.synthetic.motion`).

    uv run python -m gesture_tools.bench_support.export     # prints median and p95 milliseconds

No timing is asserted anywhere; this is for people and CI logs.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from animator.export.bvh import encode_bvh
from animator.export.gltf import encode_glb
from animator.export.json_clip import encode_json_clip
from animator.motion.sampled import SampledMotion
from gesture_tools.synthetic.motion import demo_motion

BENCH_DURATION_S = 58.0
BENCH_FPS = 30


def _timed_ms(
    encode: Callable[[SampledMotion], bytes], motion: SampledMotion, repeats: int
) -> list[float]:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        encode(motion)
        samples.append((time.perf_counter() - start) * 1000.0)
    return samples


def bench_export(repeats: int = 20) -> dict[str, float]:
    """Time `.glb` encoding of a 58 s, 30 fps motion (after one warm-up that builds the
    cached static parts). Returns median and p95 in milliseconds, plus the file size."""
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    motion = demo_motion(BENCH_DURATION_S, BENCH_FPS, seed=0)
    size = len(encode_glb(motion))
    samples = np.array(_timed_ms(encode_glb, motion, repeats))
    return {
        "glb_median_ms": float(np.median(samples)),
        "glb_p95_ms": float(np.percentile(samples, 95)),
        "glb_bytes": float(size),
        "frames": float(motion.frame_count),
    }


def bench_all(repeats: int = 5) -> dict[str, float]:
    """Median milliseconds of each exporter on the same 58 s motion."""
    motion = demo_motion(BENCH_DURATION_S, BENCH_FPS, seed=0)
    out = {}
    encoders: dict[str, Callable[[SampledMotion], bytes]] = {
        "glb": encode_glb,
        "bvh": encode_bvh,
        "json": encode_json_clip,
    }
    for name, encode in encoders.items():
        encode(motion)
        out[f"{name}_median_ms"] = float(np.median(_timed_ms(encode, motion, repeats)))
    return out


if __name__ == "__main__":
    for key, value in {**bench_export(), **bench_all()}.items():
        print(f"{key}: {value:.2f}")
