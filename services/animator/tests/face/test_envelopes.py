"""The eyebrow-raise and blink envelopes: evaluated per event over its own span only, they are
the dense trapezoid (every event at every frame), bit for bit."""

from __future__ import annotations

import numpy as np

from animator.face.envelopes import trapezoid
from animator.quaternion import FloatArray


def _dense(times_s: FloatArray, *events: FloatArray) -> FloatArray:
    """Every event at every frame: smoothstep rise and fall, min, amplitude, max over events."""
    start, apex, release, end, amplitude = (e[None, :] for e in events)

    def smoothstep(x: FloatArray) -> FloatArray:
        u = np.clip(x, 0.0, 1.0)
        return np.asarray(u * u * (3.0 - 2.0 * u), dtype=np.float64)

    t = times_s[:, None]
    rise = smoothstep((t - start) / np.maximum(apex - start, 1e-9))
    fall = 1.0 - smoothstep((t - release) / np.maximum(end - release, 1e-9))
    return np.asarray(np.max(np.minimum(rise, fall) * amplitude, axis=1), dtype=np.float64)


def test_the_banded_trapezoid_is_the_dense_one_bit_for_bit() -> None:
    rng = np.random.default_rng(3)
    nonzero = 0
    for _ in range(200):
        count = int(rng.integers(1, 8))
        start = np.sort(rng.uniform(-1.0, 5.0, count))
        # Some phases of zero length (steps), events that overlap and that leave the clip.
        phases = rng.uniform(0.0, 0.5, (count, 3)) * (rng.random((count, 3)) > 0.3)
        apex = start + phases[:, 0]
        release = apex + phases[:, 1]
        end = release + phases[:, 2]
        amplitude = rng.uniform(0.0, 1.0, count)
        # Frames of a 30 fps clip, plus frames exactly at every event time.
        times = np.sort(np.concatenate((np.arange(0.0, 4.0, 1 / 30), start, apex, release, end)))
        banded = trapezoid(times, start, apex, release, end, amplitude)
        dense = _dense(times, start, apex, release, end, amplitude)
        assert banded.tobytes() == dense.tobytes()
        nonzero += int(np.count_nonzero(banded))
    assert nonzero > 1000  # the events did reach the frames
