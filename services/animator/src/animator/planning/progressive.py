"""Progressives and regressives by keyframe infilling (paper §6.4.2, eqs. 8 and 9).

The circular loop is the sum of two 90°-out-of-phase rotations of the forearm: x, the upper arm
turning about its own axis (a quaternion key: q_i = slerp(q0, q1, p) rotated about the upper
arm's axis by ±α, eq. 9), and y, the elbow bend (±α on the elbow's Euler DOF). Keys sit at every
180° of each sinusoid (x at its extrema, y at its extrema, a quarter cycle apart) and are joined
by ease-in/ease-out curves, which approximates the sinusoids. The wrist follows with the
lexicon's scale. The elbow's part of the translation is a linear offset curve (step 6).

eq. 8: α = max(MIN_AMPLITUDE, m · a / n), a the forearm rotation whose circle just spans the
start and end constraints, n the number of cycles, m the character's multiplier. By default the
circle starts at 5/6 π and ends at -1/2 π, counter-clockwise; a regressive runs the mirror image
(clockwise).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, Literal

import numpy as np

from animator import quaternion as quat
from animator.quaternion import FloatArray

MIN_AMPLITUDE_RAD: Final = float(np.radians(12.0))
"""eq. 8's MIN_AMPLITUDE: the rotation used when the end constraints coincide."""
MAX_AMPLITUDE_RAD: Final = float(np.radians(35.0))
"""Cap on α so the elbow and the shoulder's twist stay well inside their ranges."""
START_ANGLE_RAD: Final = 5.0 / 6.0 * np.pi
"""§6.4.2: progressives start at 5/6 π ..."""
END_ANGLE_RAD: Final = -0.5 * np.pi
"""... and end at -1/2 π (counter-clockwise)."""
UPPER_ARM_AXIS_LOCAL: Final = np.array([0.0, 1.0, 0.0])
"""The upper arm's bone axis in its local frame (rest pose: the arm along +Y)."""


def sweep_rad(cycles: int) -> float:
    """Total angle swept: n full cycles from the start angle, arriving at the end angle."""
    tail = (END_ANGLE_RAD - START_ANGLE_RAD) % (2.0 * np.pi)  # 2/3 π
    return float(2.0 * np.pi * cycles + tail)


def amplitude_rad(
    span_m: float, forearm_m: float, cycles: int, multiplier: float, gain: float
) -> float:
    """α of eq. 8 times `gain` (lexicon forearm scale · §6.6 span gain), capped."""
    a = float(np.arcsin(min(1.0, span_m / (2.0 * forearm_m))))
    alpha = max(MIN_AMPLITUDE_RAD, multiplier * a / cycles) * gain
    return min(alpha, MAX_AMPLITUDE_RAD)


@dataclass(frozen=True)
class ProgressiveKeys:
    """Infilled keys of one arm's progressive."""

    upper_arm: tuple[tuple[float, FloatArray], ...]
    """(time, local quaternion) at the start, the x extrema and the end."""
    elbow: tuple[tuple[float, float], ...]
    """(time, elbow flexion on the main track) at the start, the y extrema and the end."""
    wrist_flexion: tuple[tuple[float, float], ...]
    """(time, wrist flexion) at the same times as the elbow keys."""
    elbow_ramp: float
    """The linear offset's total: end elbow flexion minus start elbow flexion."""


def progressive_keys(
    start_s: float,
    end_s: float,
    q0: FloatArray,
    q1: FloatArray,
    elbow0: float,
    elbow1: float,
    wrist0: float,
    wrist1: float,
    cycles: int,
    alpha: float,
    wrist_scale: float,
    direction: Literal["progressive", "regressive"],
) -> ProgressiveKeys:
    """Keys of eqs. 8-9 for one arm over [start_s, end_s]."""
    sweep = sweep_rad(cycles)
    x_sign = 1.0 if direction == "progressive" else -1.0

    def time_of(theta: float) -> float:
        return start_s + (theta - START_ANGLE_RAD) / sweep * (end_s - start_s)

    def extrema(phase: float) -> list[float]:
        # angles ≡ phase (mod π) strictly inside the sweep
        first = phase + np.pi * np.ceil((START_ANGLE_RAD - phase) / np.pi + 1e-9)
        out = []
        theta = first
        while theta < START_ANGLE_RAD + sweep - 1e-9:
            out.append(float(theta))
            theta += np.pi
        return out

    ends = [START_ANGLE_RAD, START_ANGLE_RAD + sweep]
    x_thetas = [ends[0], *extrema(0.0), ends[1]]
    y_thetas = [ends[0], *extrema(0.5 * np.pi), ends[1]]

    # all keys of eq. 9 at once (elementwise: the values of one call per key)
    x_times = [time_of(theta) for theta in x_thetas]
    x_progress = np.array([(t - start_s) / (end_s - start_s) for t in x_times])
    q_translate = quat.slerp(q0, q1, x_progress)  # eq. 9
    twist = quat.from_axis_angle(UPPER_ARM_AXIS_LOCAL, x_sign * alpha * np.cos(np.array(x_thetas)))
    upper_q = quat.multiply(q_translate, twist)
    upper = [(t, upper_q[k]) for k, t in enumerate(x_times)]
    elbow: list[tuple[float, float]] = []
    wrist: list[tuple[float, float]] = []
    for theta in y_thetas:
        t = time_of(theta)
        p = (t - start_s) / (end_s - start_s)
        y = alpha * np.sin(theta)
        elbow.append((t, elbow0 + y))
        wrist.append((t, wrist0 + p * (wrist1 - wrist0) + wrist_scale * y))
    return ProgressiveKeys(tuple(upper), tuple(elbow), tuple(wrist), elbow1 - elbow0)
