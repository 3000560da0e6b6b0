"""Keyed tracks: Hermite transitions, packing, quaternion slerp, succession, local rotations."""

from __future__ import annotations

import copy
import gc
import weakref

import numpy as np
import pytest

from animator import quaternion as quat
from animator.character.skeleton import load_skeleton
from animator.motion.local_rotations import MAX_CACHED_SKELETONS, local_rotations
from animator.motion.packed import PackedQuaternionTracks, PackedScalarTracks
from animator.motion.track import QuaternionTrack, ScalarTrack, TrackError, VectorTrack
from animator.motion.transition import EASE_IN_OUT, LINEAR, progress, warped_ease

SEED = 5


def _random_track(rng: np.random.Generator, name: str, n: int = 8) -> ScalarTrack:
    track = ScalarTrack(name)
    times = np.cumsum(rng.uniform(0.1, 0.7, n))
    for t in times:
        tr = warped_ease(float(rng.uniform(0.7, 2.5))) if rng.random() < 0.3 else EASE_IN_OUT
        track.key(float(t), float(rng.normal()), tr)
    return track


def test_packed_sampling_matches_each_track_evaluated_alone() -> None:
    rng = np.random.default_rng(SEED)
    tracks = [_random_track(rng, f"t{i}", n=int(rng.integers(1, 9))) for i in range(12)]
    packed = PackedScalarTracks.pack(tracks)
    times = np.linspace(-0.5, 6.0, 301)
    sampled = packed.sample(times)
    expected = np.array([[tr.value_at(float(t)) for t in times] for tr in tracks])
    np.testing.assert_allclose(sampled, expected, atol=1e-12)


def test_vector_track_equals_its_channels_as_scalar_tracks() -> None:
    rng = np.random.default_rng(SEED)
    vec = VectorTrack("v", ("a", "b", "c"))
    scalars = [ScalarTrack(n) for n in "abc"]
    for t in np.cumsum(rng.uniform(0.1, 0.5, 6)):
        values = rng.normal(size=3)
        vec.key(float(t), values)
        for s, v in zip(scalars, values, strict=True):
            s.key(float(t), float(v))
    times = np.linspace(0, 3, 97)
    np.testing.assert_allclose(
        PackedScalarTracks.pack([vec]).sample(times), PackedScalarTracks.pack(scalars).sample(times)
    )


def test_eased_tracks_are_c1_at_their_keys() -> None:
    rng = np.random.default_rng(SEED)
    track = _random_track(rng, "x")
    packed = PackedScalarTracks.pack([track])
    h = 1e-7
    keys = np.array(track.times_s)
    left = (packed.sample(keys)[0] - packed.sample(keys - h)[0]) / h
    right = (packed.sample(keys + h)[0] - packed.sample(keys)[0]) / h
    np.testing.assert_allclose(left, right, atol=1e-4)
    # and the velocity between keys is far from zero: the test would see a kink
    mid = 0.5 * (keys[:-1] + keys[1:])
    speed = np.abs(packed.sample(mid + h)[0] - packed.sample(mid)[0]) / h
    assert speed.max() > 0.5


def test_a_linear_transition_is_not_c1_at_its_ends() -> None:
    track = ScalarTrack("ramp")
    track.key(0.0, 0.0)
    track.key(1.0, 1.0, LINEAR)
    track.key(2.0, 1.0)
    packed = PackedScalarTracks.pack([track])
    h = 1e-5
    v = packed.sample(np.array([1.0 - h, 1.0]))[0]
    assert (v[1] - v[0]) / h == pytest.approx(1.0, rel=1e-3)


def test_warp_moves_the_peak_velocity_late_and_keeps_ends_eased() -> None:
    u = np.linspace(0, 1, 2001)
    zero = np.array(0.0)
    for gamma in (1.5, 2.0, 3.0):
        s = progress(u, zero, zero, np.array(gamma))
        v = np.gradient(s, u)
        assert u[np.argmax(v)] > 0.55
        ends = progress(np.array([0.0, 1e-7, 1.0 - 1e-7, 1.0]), zero, zero, np.array(gamma))
        assert abs(ends[1] - ends[0]) / 1e-7 < 1e-3 and abs(ends[3] - ends[2]) / 1e-7 < 1e-3
        assert s[0] == 0.0 and s[-1] == pytest.approx(1.0)


def test_keys_out_of_order_are_refused() -> None:
    track = ScalarTrack("x")
    track.key(1.0, 0.0)
    with pytest.raises(TrackError, match="time order"):
        track.key(0.5, 1.0)


def test_quaternion_tracks_slerp_between_unit_keys() -> None:
    rng = np.random.default_rng(SEED)
    track = QuaternionTrack("q")
    keys = quat.normalize(rng.normal(size=(5, 4)))
    times = [0.0, 0.4, 1.0, 1.3, 2.0]
    for t, q in zip(times, keys, strict=True):
        track.key(t, q)
    packed = PackedQuaternionTracks.pack([track])
    out = packed.sample(np.linspace(-0.2, 2.2, 121))[0]
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0, atol=1e-12)
    at_keys = packed.sample(np.array(times))[0]
    assert np.all(quat.angle_between(at_keys, keys) < 1e-6)
    # eased: the rotation is at rest at a key
    h = 1e-5
    near = packed.sample(np.array([0.4 - h, 0.4, 0.4 + h]))[0]
    assert quat.angle_between(near[0], near[1]) / h < 1e-3
    assert quat.angle_between(near[1], near[2]) / h < 1e-3


def test_forward_succession_moves_only_starts_of_movements() -> None:
    track = ScalarTrack("x")
    for t, v in ((0.0, 0.0), (1.0, 0.0), (1.5, 1.0), (1.8, 2.0), (3.0, 2.0), (3.1, 0.0)):
        track.key(t, v)
    track.lead_motion_starts(0.08)
    assert track.times_s == pytest.approx([0.0, 0.92, 1.5, 1.8, 2.92, 3.1])


def test_local_rotations_match_the_skeletons_own_map() -> None:
    skeleton = load_skeleton()
    limits = skeleton.dof_limits_rad
    angles = np.random.default_rng(SEED).uniform(limits[:, 0], limits[:, 1], (64, len(limits)))
    np.testing.assert_allclose(
        local_rotations(skeleton, angles), skeleton.local_rotations(angles), atol=1e-12
    )


def test_local_rotations_keep_a_bounded_number_of_skeletons_alive() -> None:
    # Every uploaded avatar brings its own fitted skeleton: the per-skeleton groups must not
    # keep all of them alive, and a skeleton whose groups were evicted still maps right.
    base = load_skeleton()
    angles = np.random.default_rng(SEED).uniform(-0.5, 0.5, (4, len(base.dofs)))
    references = []
    first = copy.copy(base)
    expected = base.local_rotations(angles)
    np.testing.assert_allclose(local_rotations(first, angles), expected, atol=1e-12)
    for _ in range(3 * MAX_CACHED_SKELETONS):
        skeleton = copy.copy(base)
        references.append(weakref.ref(skeleton))
        local_rotations(skeleton, angles)
        del skeleton
    gc.collect()
    alive = sum(reference() is not None for reference in references)
    assert alive <= MAX_CACHED_SKELETONS
    np.testing.assert_allclose(local_rotations(first, angles), expected, atol=1e-12)
