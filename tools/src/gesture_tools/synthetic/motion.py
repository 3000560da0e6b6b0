"""A synthetic motion of the animator's skeleton, for the exporters' tests and benchmarks."""

from __future__ import annotations

import numpy as np

from animator.character.skeleton import Skeleton, load_skeleton
from animator.motion.sampled import Marker, SampledMotion


def demo_motion(
    duration_s: float,
    fps: int,
    seed: int,
    skeleton: Skeleton | None = None,
    amplitude: float = 0.35,
) -> SampledMotion:
    """Every hinge swinging sinusoidally inside its limits, the root swaying and turning.

    Each DOF moves about the middle of its range with `amplitude` times the range, at a random
    frequency (0.2-1.2 Hz) and phase drawn from `seed`; a marker every 1.5 s names a lexeme.
    """
    skeleton = skeleton or load_skeleton()
    rng = np.random.default_rng(seed)
    t = np.arange(round(duration_s * fps) + 1) / fps
    limits = skeleton.dof_limits_rad
    middle = limits.mean(axis=1)
    half_range = 0.5 * (limits[:, 1] - limits[:, 0])
    freq_hz = rng.uniform(0.2, 1.2, len(middle))
    phase = rng.uniform(0.0, 2 * np.pi, len(middle))
    angles = (
        middle + amplitude * 2 * half_range * np.sin(2 * np.pi * freq_hz * t[:, None] + phase) * 0.5
    )
    local = skeleton.local_rotations(angles)
    yaw = 0.3 * np.sin(2 * np.pi * 0.1 * t)
    local[:, 0, :] = np.stack((np.cos(yaw / 2), 0 * t, 0 * t, np.sin(yaw / 2)), axis=-1)
    root = np.tile(skeleton.rest_positions_w[0], (len(t), 1))
    root[:, 0] += 0.05 * np.sin(2 * np.pi * 0.2 * t)
    root[:, 2] += 0.01 * np.sin(2 * np.pi * 0.5 * t)
    lexemes = ("Beat", "Cup", "Wipe", "Calm")
    markers = tuple(
        Marker(float(s), lexemes[i % len(lexemes)])
        for i, s in enumerate(np.arange(1.0, t[-1], 1.5))
    )
    return SampledMotion(skeleton, fps, local, root, markers)
