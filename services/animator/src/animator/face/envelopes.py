"""Eyebrow-raise and blink curves: the shapes of the events NOVA times (paper §6).

NOVA decides when a raise or a blink happens and how strong it is (speaker style); the animator
gives it a shape: a raise rises to its apex, holds and decays; a blink closes fast and opens more
slowly (`face_shapes.json`). Both are smoothstep ramps, so every curve is C1 and stays in [0, 1].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from animator.face.face_shapes import BlinkShape
from animator.face.segments import Blink, BrowRaise
from animator.quaternion import FloatArray


def _smoothstep(x: FloatArray) -> FloatArray:
    t = np.clip(x, 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t), dtype=np.float64)


def _support(
    times_s: FloatArray, start_s: FloatArray, end_s: FloatArray
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The (frame, event) pairs with start_s[e] <= times_s[k] <= end_s[e] (and a nanosecond
    either side), as two (M,) index arrays; times_s ascending."""
    low = np.searchsorted(times_s, start_s - 1e-9, side="left")
    high = np.searchsorted(times_s, end_s + 1e-9, side="right")
    counts = np.maximum(high - low, 0)
    event = np.repeat(np.arange(len(start_s)), counts)
    first = np.cumsum(counts) - counts
    frame = np.arange(int(counts.sum())) - np.repeat(first - low, counts)
    return frame, event


def trapezoid(
    times_s: FloatArray,
    start_s: FloatArray,
    apex_s: FloatArray,
    release_s: FloatArray,
    end_s: FloatArray,
    amplitude: FloatArray,
) -> FloatArray:
    """Max over events of rise (start -> apex), hold (-> release), decay (-> end), smoothstep
    ramps (a zero-length ramp is a step at its start). times_s: (T,) ascending; the rest
    (E,) -> (T,).

    Each event is evaluated only at the frames of its own span (outside it the curve is
    exactly 0), not at every frame: a 58 s clip has ~1800 frames, an event ~20.
    """
    out = np.zeros(len(times_s))
    if len(start_s) == 0:
        return out
    rise_s = np.maximum(apex_s - start_s, 1e-9)
    fall_s = np.maximum(end_s - release_s, 1e-9)
    frame, event = _support(times_s, start_s, release_s + fall_s)
    t = times_s[frame]
    rise = _smoothstep((t - start_s[event]) / rise_s[event])
    fall = 1.0 - _smoothstep((t - release_s[event]) / fall_s[event])
    np.maximum.at(out, frame, np.minimum(rise, fall) * amplitude[event])
    return out


def brow_raise_curve(times_s: FloatArray, raises: tuple[BrowRaise, ...]) -> FloatArray:
    """(T,) the raise weight (amplitude-scaled) of every raise, combined by max."""
    columns = np.array(
        [(r.start_s, r.apex_s, r.release_s, r.end_s, r.amplitude) for r in raises]
    ).reshape(-1, 5)
    return trapezoid(times_s, *columns.T)


def blink_curve(times_s: FloatArray, blinks: tuple[Blink, ...], shape: BlinkShape) -> FloatArray:
    """(T,) lid closure in [0, 1] of every blink, combined by max."""
    start = np.array([b.start_s for b in blinks], dtype=np.float64)
    default_s = shape.closing_s + shape.closed_s + shape.opening_s
    scale = np.array(
        [1.0 if b.duration_s is None else b.duration_s / default_s for b in blinks],
        dtype=np.float64,
    )
    amplitude = np.array([b.amplitude for b in blinks], dtype=np.float64)
    apex = start + scale * shape.closing_s
    release = apex + scale * shape.closed_s
    return trapezoid(times_s, start, apex, release, release + scale * shape.opening_s, amplitude)
