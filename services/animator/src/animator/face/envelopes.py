"""Eyebrow-raise and blink curves: the shapes of the events NOVA times (paper §6).

NOVA decides when a raise or a blink happens and how strong it is (speaker style); the animator
gives it a shape: a raise rises to its apex, holds and decays; a blink closes fast and opens more
slowly (`face_shapes.json`). Both are smoothstep ramps, so every curve is C1 and stays in [0, 1].
"""

from __future__ import annotations

import numpy as np

from animator.face.face_shapes import BlinkShape
from animator.face.segments import Blink, BrowRaise
from animator.quaternion import FloatArray


def _smoothstep(x: FloatArray) -> FloatArray:
    t = np.clip(x, 0.0, 1.0)
    return np.asarray(t * t * (3.0 - 2.0 * t), dtype=np.float64)


def _ramp(times_s: FloatArray, start: FloatArray, end: FloatArray) -> FloatArray:
    """0 before `start`, 1 after `end`, smoothstep between; (T,) x (E,) -> (T, E).
    A zero-length ramp is a step at `start`."""
    span = np.maximum(end - start, 1e-9)
    return _smoothstep((times_s[:, None] - start[None, :]) / span[None, :])


def trapezoid(
    times_s: FloatArray,
    start_s: FloatArray,
    apex_s: FloatArray,
    release_s: FloatArray,
    end_s: FloatArray,
    amplitude: FloatArray,
) -> FloatArray:
    """Max over events of rise (start -> apex), hold (-> release), decay (-> end).
    times_s: (T,); the rest (E,) -> (T,)."""
    if len(start_s) == 0:
        return np.zeros(len(times_s))
    rise = _ramp(times_s, start_s, apex_s)
    fall = 1.0 - _ramp(times_s, release_s, end_s)
    return np.asarray(np.max(np.minimum(rise, fall) * amplitude[None, :], axis=1), dtype=np.float64)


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
