"""Helpers of the face tests: phoneme strings with seeded durations, and the lip gap measured on
the morphed mesh."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from animator.character.mesh import body_mesh, face_morph_targets
from animator.face.segments import PhonemeSegment
from animator.quaternion import FloatArray


def timed(
    symbols: str | list[str],
    start_s: float = 0.4,
    seed: int = 0,
    low_s: float = 0.06,
    high_s: float = 0.11,
) -> tuple[PhonemeSegment, ...]:
    """The symbols (a list, or a string split at spaces) back to back from `start_s`, each
    60-110 ms long (seeded); "_" followed by milliseconds, e.g. "_500", is a pause."""
    if isinstance(symbols, str):
        symbols = symbols.split()
    rng = np.random.default_rng(seed)
    t = start_s
    out = []
    for symbol in symbols:
        if symbol.startswith("_"):
            t += int(symbol[1:]) / 1000.0
            continue
        duration = float(rng.uniform(low_s, high_s))
        out.append(PhonemeSegment(symbol, t, t + duration))
        t += duration
    return tuple(out)


def lip_gap_m(weights: FloatArray, target_names: tuple[str, ...]) -> FloatArray:
    """(T, K) weights -> (T,) vertical gap between the lips at the mouth's middle, metres
    (negative when they press together): lowest point of the upper lip minus highest point of
    the lower lip, over their front vertices within 4 mm of the midline."""
    mesh = body_mesh()
    targets = face_morph_targets()
    assert targets.names == target_names
    rest = np.repeat(mesh.vertices_m[None], len(weights), axis=0)
    rest[:, targets.vertex_indices] += targets.offsets_at(weights)
    gaps = []
    lips = []
    for part in ("upperLip", "lowerLip"):
        idx = mesh.part_vertices(part)
        v = mesh.vertices_m[idx]
        front = idx[(np.abs(v[:, 1]) < 0.004) & (v[:, 0] > np.median(v[:, 0]))]
        lips.append(front)
    upper = rest[:, lips[0], 2].min(axis=1)
    lower = rest[:, lips[1], 2].max(axis=1)
    gaps = upper - lower
    return np.asarray(gaps, dtype=np.float64)


Timed = Callable[..., tuple[PhonemeSegment, ...]]
LipGap = Callable[[FloatArray, tuple[str, ...]], FloatArray]


@pytest.fixture(scope="session")
def fps() -> int:
    return 100


@pytest.fixture(name="timed", scope="session")
def timed_fixture() -> Timed:
    return timed


@pytest.fixture(name="lip_gap_m", scope="session")
def lip_gap_fixture() -> LipGap:
    return lip_gap_m
