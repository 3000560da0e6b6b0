"""The fast forms of the sampling and export arithmetic give numpy's straightforward results
bit for bit (issue 5: the clips' bytes may not change when the work gets cheaper)."""

from __future__ import annotations

import numpy as np

from animator.export.gltf import _unit_float32
from animator.export.humanoid_pose import hemisphere_continuous
from animator.motion.motion_tracks import _sum_layers
from animator.motion.transition import progress


def _bits(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a).tobytes()


def test_offset_layers_sum_like_add_at() -> None:
    rng = np.random.default_rng(5)
    dofs = rng.integers(0, 7, size=40)  # many layers on few DOFs: repeats of every rank
    values = rng.normal(size=(40, 50)) * 10.0 ** rng.integers(-6, 6, size=(40, 1))
    expected = np.zeros((50, 9))
    np.add.at(expected.T, dofs, values)
    got = np.zeros((50, 9))
    _sum_layers(got, dofs, values)
    assert _bits(got) == _bits(expected)


def test_hemisphere_flips_like_the_cumulative_parity() -> None:
    rng = np.random.default_rng(6)
    q = rng.normal(size=(300, 5, 4))  # random signs: many flips, some odd runs
    q[7] = 0.0
    dots = np.sum(q[1:] * q[:-1], axis=-1)
    flips = np.concatenate((np.zeros((1, 5)), np.cumsum(dots < 0, axis=0)))
    expected = np.where((flips % 2 == 1)[..., None], -q, q)
    assert _bits(hemisphere_continuous(q)) == _bits(expected)


def test_float32_normalization_like_linalg_norm() -> None:
    rng = np.random.default_rng(7)
    q = rng.normal(size=(20, 200, 4)) * 10.0 ** rng.integers(-3, 3, size=(20, 200, 4))
    q32 = q.astype(np.float32)
    expected = (q32 / np.linalg.norm(q32.astype(np.float64), axis=-1, keepdims=True)).astype(
        np.float32
    )
    assert _bits(_unit_float32(q)) == _bits(expected)


def test_uniform_progress_arguments_change_no_bit() -> None:
    u = np.random.default_rng(8).uniform(-0.2, 1.2, size=(6, 500))
    ones, zeros = np.ones_like(u), np.zeros_like(u)
    assert _bits(progress(u, 0.0, 0.0, 1.0)) == _bits(progress(u, zeros, zeros, ones))
    tangents = np.full_like(u, 0.7)
    assert _bits(progress(u, tangents, 0.0, 1.0)) == _bits(progress(u, tangents, zeros, ones))
