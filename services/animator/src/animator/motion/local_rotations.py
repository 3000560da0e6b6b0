"""Hinge angles to local joint rotations for all frames at once.

The same map as `Skeleton.local_rotations`: each joint's k <= 3 orthonormal DOFs composed
intrinsically, q = Π_i (cos(θ_i/2) + sin(θ_i/2) a_i). Expanding the product gives 2^k terms,
each a product of the half-angle cosines and sines times a constant quaternion built from the
axes (a_i a_j = a_i × a_j for orthogonal unit axes). Joints are grouped by their number of DOFs
and each group is one batched sum over its terms, for all frames.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray


@dataclass(frozen=True)
class _Group:
    joints: NDArray[np.int64]
    """(G,) joint indices with k DOFs."""
    dofs: NDArray[np.int64]
    """(G, k) their DOF indices in order."""
    terms: tuple[tuple[int, ...], ...]
    """For each of the 2^k terms: which DOFs contribute a sine (the others a cosine)."""
    constants: FloatArray
    """(G, 2^k, 4) each term's constant quaternion per joint."""
    sine_bits: NDArray[np.int64]
    """(k, 2^k) 1 where DOF i contributes its sine to term m, else 0 (its cosine)."""


MAX_CACHED_SKELETONS = 64
"""Skeletons whose groups are kept. The shipped characters' skeletons live for the process, but
every uploaded avatar loaded brings its own fitted skeleton (`avatar_skeleton.fit_skeleton`):
an unbounded cache would keep each of them, and its groups, alive for ever."""
_CACHE: OrderedDict[int, tuple[Skeleton, tuple[_Group, ...]]] = OrderedDict()
"""Groups per skeleton, least recently used first; the entry holds the skeleton, so that its
`id` is not reused by another object while the entry lives."""
_CACHE_LOCK = threading.Lock()
"""The kinematic lane's threads share the cache (an entry evicted between a lookup and its
`move_to_end` would raise)."""


def _groups(skeleton: Skeleton) -> tuple[_Group, ...]:
    with _CACHE_LOCK:
        hit = _CACHE.get(id(skeleton))
        if hit is not None and hit[0] is skeleton:
            _CACHE.move_to_end(id(skeleton))
            return hit[1]
    by_k: dict[int, list[tuple[int, list[int], list[FloatArray]]]] = {}
    k0 = 0
    for joint in skeleton.joints:
        n = len(joint.dofs)
        if n:
            axes = [np.concatenate(([0.0], d.axis)) for d in joint.dofs]
            by_k.setdefault(n, []).append((joint.index, list(range(k0, k0 + n)), axes))
        k0 += n
    groups = []
    for k, members in sorted(by_k.items()):
        terms = tuple(tuple(i for i in range(k) if (m >> i) & 1) for m in range(2**k))
        constants = np.empty((len(members), len(terms), 4))
        for g, (_, _, axes) in enumerate(members):
            for m, sines in enumerate(terms):
                q = quat.IDENTITY.copy()
                for i in sines:
                    q = quat.multiply(q, axes[i])
                constants[g, m] = q
        groups.append(
            _Group(
                np.array([j for j, _, _ in members], dtype=np.int64),
                np.array([d for _, d, _ in members], dtype=np.int64),
                terms,
                constants,
                np.array([[int(i in sines) for sines in terms] for i in range(k)], np.int64),
            )
        )
    out = tuple(groups)
    with _CACHE_LOCK:
        _CACHE[id(skeleton)] = (skeleton, out)
        _CACHE.move_to_end(id(skeleton))
        while len(_CACHE) > MAX_CACHED_SKELETONS:
            _CACHE.popitem(last=False)
    return out


def local_rotations(skeleton: Skeleton, angles_rad: FloatArray) -> FloatArray:
    """angles_rad: (T, D) hinge angles in skeleton DOF order -> (T, J, 4); identity for joints
    without DOFs (the root's rotation comes from its free joint)."""
    angles = np.asarray(angles_rad, dtype=np.float64)
    t = angles.shape[0]
    half = 0.5 * angles
    cos, sin = np.cos(half), np.sin(half)
    out = np.zeros((t, len(skeleton.joints), 4))
    out[..., 0] = 1.0
    for group in _groups(skeleton):
        # each term's weight is the product over the DOFs, in DOF order, of the cosine or
        # sine of the half angle: factor i is DOF i's (cos, sin) pair picked by the term's bit
        weights: FloatArray | None = None
        for i, bits in enumerate(group.sine_bits):
            dofs = group.dofs[:, i]
            pair = np.stack((cos[:, dofs].T, sin[:, dofs].T), axis=-1)  # (G, T, 2)
            factor = pair[..., bits]  # (G, T, 2^k)
            weights = factor if weights is None else weights * factor
        assert weights is not None
        # per joint: (T, 2^k) weights times its (2^k, 4) constant quaternions
        out[:, group.joints] = np.matmul(weights, group.constants).transpose(1, 0, 2)
    return out
