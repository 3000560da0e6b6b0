"""Many keyed tracks packed into flat arrays and sampled at all frames at once.

Every track's keys are laid end to end in one array, each track shifted by its own stride in
time, so one `searchsorted` finds the segment of every (track, frame) pair; the Hermite
transitions are then evaluated for all of them together, and every channel of every track is
gathered in one indexing operation. No Python loop over frames.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.motion.track import QuaternionTrack, ScalarTrack, TrackError, VectorTrack
from animator.motion.transition import Transition, progress
from animator.quaternion import FloatArray

_MARGIN_S = 10.0
"""Gap between consecutive tracks on the packed time axis, seconds."""


@dataclass(frozen=True)
class _Layout:
    """Where each track's keys live in the flat arrays."""

    starts: NDArray[np.int64]
    """(N,) index of each track's first key."""
    counts: NDArray[np.int64]
    """(N,) number of keys per track (>= 2)."""
    times_s: FloatArray
    """(K,) key times."""
    packed_times: FloatArray
    """(K,) key times shifted by track index * stride (strictly increasing)."""
    stride_s: float
    t_min_s: float
    tangent_start: FloatArray
    """(K,) m0 of the segment arriving at each key (unused for a track's first key)."""
    tangent_end: FloatArray
    warp: FloatArray
    any_tangent_start: bool
    any_tangent_end: bool
    any_warp: bool
    """Whether any key has a nonzero tangent / a warp other than 1 (else progress skips it)."""

    def segments(self, times_s: FloatArray) -> tuple[NDArray[np.int64], FloatArray]:
        """Index of the later key of each (track, frame) segment and the eased progress.

        times_s: (T,) -> index (N, T), progress (N, T).
        """
        n = self.starts.shape[0]
        t = np.clip(times_s, self.t_min_s - 1.0, self.t_min_s + self.stride_s - _MARGIN_S + 1.0)
        query = (t - self.t_min_s)[None, :] + (np.arange(n) * self.stride_s)[:, None]
        later = np.searchsorted(self.packed_times, query, side="right")
        lo = (self.starts + 1)[:, None]
        hi = (self.starts + self.counts - 1)[:, None]
        later = np.clip(later, lo, hi)
        t0 = self.times_s[later - 1]
        t1 = self.times_s[later]
        u = (times_s[None, :] - t0) / (t1 - t0)
        s = progress(
            u,
            self.tangent_start[later] if self.any_tangent_start else 0.0,
            self.tangent_end[later] if self.any_tangent_end else 0.0,
            self.warp[later] if self.any_warp else 1.0,
        )
        return later, s


def _layout(
    names: Sequence[str],
    key_times: Sequence[Sequence[float]],
    transitions: Sequence[Sequence[Transition]],
) -> _Layout:
    counts = np.array([len(t) for t in key_times], dtype=np.int64)
    flat_t = np.concatenate([np.asarray(t, dtype=np.float64) for t in key_times])
    t_min = float(flat_t.min())
    stride = float(flat_t.max()) - t_min + _MARGIN_S
    starts = np.concatenate(([0], np.cumsum(counts)[:-1])).astype(np.int64)
    track_of_key = np.repeat(np.arange(len(counts)), counts)
    packed = (flat_t - t_min) + track_of_key * stride
    steps = np.diff(packed)
    if np.any(steps <= 0.0):
        bad = int(track_of_key[int(np.argmax(steps <= 0.0))])
        raise TrackError(f"track {names[bad]!r} has keys that are not strictly increasing")
    m0 = np.array([tr.tangent_start for trs in transitions for tr in trs])
    m1 = np.array([tr.tangent_end for trs in transitions for tr in trs])
    gamma = np.array([tr.warp_exponent for trs in transitions for tr in trs])
    return _Layout(
        starts,
        counts,
        flat_t,
        packed,
        stride,
        t_min,
        m0,
        m1,
        gamma,
        bool(np.any(m0 != 0.0)),
        bool(np.any(m1 != 0.0)),
        bool(np.any(gamma != 1.0)),
    )


def _padded(
    track: ScalarTrack | VectorTrack | QuaternionTrack,
) -> tuple[list[float], list[Any], list[Transition]]:
    """Keys of a track, with a second key appended to a single-key track."""
    if len(track) == 0:
        raise TrackError(f"track {track.name!r} has no keys")
    times = list(track.times_s)
    values: list[Any] = list(track.values)
    transitions = list(track.transitions)
    if len(times) == 1:
        times.append(times[0] + 1.0)
        values.append(values[0])
        transitions.append(transitions[0])
    return times, values, transitions


@dataclass(frozen=True)
class PackedScalarTracks:
    """Scalar and vector tracks ready for vectorized sampling, one row per channel.

    A ScalarTrack is one channel named like the track; a VectorTrack contributes its channels.
    """

    names: tuple[str, ...]
    """Channel names in row order."""
    _layout: _Layout = field(repr=False)
    _values: FloatArray = field(repr=False)
    """All key values, track after track, key after key, channel after channel."""
    _row_track: NDArray[np.int64] = field(repr=False)
    _row_base: NDArray[np.int64] = field(repr=False)
    """Flat index of the row's channel in the track's first key."""
    _row_width: NDArray[np.int64] = field(repr=False)

    @classmethod
    def pack(cls, tracks: Sequence[ScalarTrack | VectorTrack]) -> PackedScalarTracks:
        if not tracks:
            raise TrackError("nothing to pack: no tracks")
        padded = [_padded(t) for t in tracks]
        layout = _layout([t.name for t in tracks], [p[0] for p in padded], [p[2] for p in padded])
        names: list[str] = []
        chunks: list[FloatArray] = []
        row_track: list[int] = []
        row_base: list[int] = []
        row_width: list[int] = []
        offset = 0
        for n, (track, p) in enumerate(zip(tracks, padded, strict=True)):
            if isinstance(track, VectorTrack):
                channels, width = track.channels, track.width
            else:
                channels, width = (track.name,), 1
            block = np.asarray(p[1], dtype=np.float64).reshape(len(p[0]), width)
            chunks.append(block.ravel())
            for c, channel in enumerate(channels):
                names.append(channel)
                row_track.append(n)
                row_base.append(offset + c)
                row_width.append(width)
            offset += block.size
        return cls(
            tuple(names),
            layout,
            np.concatenate(chunks),
            np.array(row_track, dtype=np.int64),
            np.array(row_base, dtype=np.int64),
            np.array(row_width, dtype=np.int64),
        )

    @property
    def key_times_s(self) -> FloatArray:
        """(K,) the key times of all tracks (unsorted, with duplicates)."""
        return self._layout.times_s

    def sample(self, times_s: FloatArray) -> FloatArray:
        """Channel values at the given times. times_s: (T,) -> (R, T) for R channels."""
        times = np.asarray(times_s, dtype=np.float64)
        later, s = self._layout.segments(times)
        key_in_track = later[self._row_track] - self._layout.starts[self._row_track][:, None]
        idx1 = self._row_base[:, None] + key_in_track * self._row_width[:, None]
        v1 = self._values[idx1]
        v0 = self._values[idx1 - self._row_width[:, None]]
        return np.asarray(v0 + (v1 - v0) * s[self._row_track], dtype=np.float64)


@dataclass(frozen=True)
class PackedQuaternionTracks:
    """N quaternion tracks ready for vectorized sampling."""

    names: tuple[str, ...]
    _layout: _Layout = field(repr=False)
    _values: FloatArray = field(repr=False)
    """(K, 4) key quaternions, neighbours in one hemisphere."""

    @classmethod
    def pack(cls, tracks: Sequence[QuaternionTrack]) -> PackedQuaternionTracks:
        if not tracks:
            raise TrackError("nothing to pack: no tracks")
        padded = [_padded(t) for t in tracks]
        names = tuple(t.name for t in tracks)
        layout = _layout(names, [p[0] for p in padded], [p[2] for p in padded])
        values = np.array([v for p in padded for v in p[1]], dtype=np.float64).reshape(-1, 4)
        return cls(names, layout, values)

    @property
    def key_times_s(self) -> FloatArray:
        """(K,) the key times of all tracks."""
        return self._layout.times_s

    def sample(self, times_s: FloatArray) -> FloatArray:
        """Rotations at the given times. times_s: (T,) -> (N, T, 4)."""
        times = np.asarray(times_s, dtype=np.float64)
        later, s = self._layout.segments(times)
        return quat.slerp(self._values[later - 1], self._values[later], s)
