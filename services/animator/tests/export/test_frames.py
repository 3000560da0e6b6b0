"""The internal -> Y-up conversion sends body directions where glTF and BVH expect them."""

from __future__ import annotations

import numpy as np

from animator import frames
from animator import quaternion as quat


def test_body_directions_map_to_gltf_axes() -> None:
    forward, left, up = np.eye(3)  # internal +X, +Y, +Z
    np.testing.assert_array_equal(frames.vectors_to_y_up(forward), [0, 0, 1])
    np.testing.assert_array_equal(frames.vectors_to_y_up(left), [1, 0, 0])
    np.testing.assert_array_equal(frames.vectors_to_y_up(up), [0, 1, 0])


def test_conversion_is_a_proper_rotation() -> None:
    m = frames.Y_UP_FROM_INTERNAL
    np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(m) == 1.0


def test_vector_conversion_equals_the_matrix_and_inverts() -> None:
    v = np.random.default_rng(0).normal(size=(5, 7, 3))
    np.testing.assert_allclose(frames.vectors_to_y_up(v), v @ frames.Y_UP_FROM_INTERNAL.T)
    np.testing.assert_allclose(frames.vectors_from_y_up(frames.vectors_to_y_up(v)), v)


def test_quaternion_conversion_is_the_conjugated_rotation() -> None:
    rng = np.random.default_rng(1)
    q = quat.normalize(rng.normal(size=(50, 4)))
    v = rng.normal(size=(50, 3))
    q_y_up = frames.quaternions_to_y_up(q)
    # Rotating the converted vector by the converted rotation = converting the rotated vector.
    np.testing.assert_allclose(
        quat.rotate(q_y_up, frames.vectors_to_y_up(v)),
        frames.vectors_to_y_up(quat.rotate(q, v)),
        atol=1e-12,
    )
    m = frames.Y_UP_FROM_INTERNAL
    np.testing.assert_allclose(quat.to_matrix(q_y_up), m @ quat.to_matrix(q) @ m.T, atol=1e-12)


def test_gltf_order_is_xyzw_of_the_converted_rotation() -> None:
    q = quat.normalize(np.random.default_rng(2).normal(size=(10, 4)))
    xyzw = frames.quaternions_to_gltf_xyzw(q)
    q_y_up = frames.quaternions_to_y_up(q)
    np.testing.assert_array_equal(xyzw[:, 3], q_y_up[:, 0])
    np.testing.assert_array_equal(xyzw[:, :3], q_y_up[:, 1:])
