"""Keyed tracks (paper §6.1): keys in time order joined by Hermite transitions.

`ScalarTrack` holds one DOF (or one component of a non-DOF track such as the gaze target);
`QuaternionTrack` holds a ball joint's rotation, interpolated by slerp with the eased parameter.
Both are built key by key in time order by the planner; `animator.motion.packed` samples many
of them at once.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Generic, TypeVar

import numpy as np

from animator.motion.transition import EASE_IN_OUT, Transition, progress
from animator.quaternion import FloatArray

KEY_TIME_EPS_S = 1e-6
"""Keys closer than this are the same key: the later one replaces the earlier one's value."""

SAME_VALUE_EPS = 1e-9
"""Values (radians, metres or quaternion dot deficit) this close count as a hold."""


class TrackError(ValueError):
    """A track was given keys out of time order or non-finite values."""


V = TypeVar("V")


class _KeyedTrack(ABC, Generic[V]):
    """Shared key bookkeeping: times, values and the transition arriving at each key."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.times_s: list[float] = []
        self.values: list[V] = []
        self.transitions: list[Transition] = []

    @property
    def last_value(self) -> V:
        if not self.values:
            raise TrackError(f"track {self.name!r} has no keys yet")
        return self.values[-1]

    def _store(self, time_s: float, value: V, transition: Transition) -> None:
        """Append a key, or replace the last one when it is at the same time.

        Runs for every key of a clip (~1700): the checks of `_slot` inlined, one call less.
        """
        if not math.isfinite(time_s):
            raise TrackError(f"track {self.name!r}: key time {time_s} is not finite")
        times = self.times_s
        if times:
            last = times[-1]
            if time_s <= last + KEY_TIME_EPS_S:
                if time_s < last - KEY_TIME_EPS_S:
                    raise TrackError(
                        f"track {self.name!r}: key at {time_s:.6f} s is earlier than the last "
                        f"key at {last:.6f} s; keys must be added in time order"
                    )
                self.values[-1] = value
                self.transitions[-1] = transition
                return
        times.append(float(time_s))
        self.values.append(value)
        self.transitions.append(transition)

    @abstractmethod
    def key(self, time_s: float, value: V, transition: Transition = EASE_IN_OUT) -> None:
        """Add a key after validating the value (each kind of track checks its own)."""

    def hold(self, time_s: float) -> None:
        """Keep the last value until `time_s` (a key with the same value)."""
        if self.values and time_s > self.last_time_s + KEY_TIME_EPS_S:
            self.key(time_s, self.last_value)

    def lead_motion_starts(self, lead_s: float) -> None:
        """Start each movement that follows a hold `lead_s` earlier (forward succession, §6.2).

        A key that ends a hold (same value as its predecessor, different from its successor)
        moves earlier by at most half the hold, so arrivals keep their scripted times.
        """
        _lead_starts(self.times_s, self._is_hold, lead_s)

    @abstractmethod
    def _is_hold(self, i: int, j: int) -> bool:
        """Whether keys i and j hold the same value."""

    def __len__(self) -> int:
        return len(self.times_s)

    @property
    def last_time_s(self) -> float:
        if not self.times_s:
            raise TrackError(f"track {self.name!r} has no keys yet")
        return self.times_s[-1]


class ScalarTrack(_KeyedTrack[float]):
    """A track of scalar keys (radians for DOFs, metres for positions)."""

    def key(self, time_s: float, value: float, transition: Transition = EASE_IN_OUT) -> None:
        """Add a key; `transition` shapes the segment arriving at it."""
        if not math.isfinite(value):
            raise TrackError(f"track {self.name!r}: value {value} at {time_s} s is not finite")
        self._store(time_s, float(value), transition)

    def value_at(self, time_s: float) -> float:
        """The track's value at one time (planning-time queries, not per-frame sampling)."""
        if not self.values:
            raise TrackError(f"track {self.name!r} has no keys yet")
        times = self.times_s
        if time_s <= times[0]:
            return self.values[0]
        if time_s >= times[-1]:
            return self.values[-1]
        k = int(np.searchsorted(times, time_s, side="right"))
        tr = self.transitions[k]
        u = np.array((time_s - times[k - 1]) / (times[k] - times[k - 1]))
        s = float(
            progress(
                u, np.array(tr.tangent_start), np.array(tr.tangent_end), np.array(tr.warp_exponent)
            )
        )
        return self.values[k - 1] + (self.values[k] - self.values[k - 1]) * s

    def _is_hold(self, i: int, j: int) -> bool:
        return abs(self.values[i] - self.values[j]) <= SAME_VALUE_EPS


class QuaternionTrack(_KeyedTrack[FloatArray]):
    """A track of unit quaternions (w, x, y, z) for a ball joint, slerped with eased progress."""

    def key(self, time_s: float, value: FloatArray, transition: Transition = EASE_IN_OUT) -> None:
        q = np.asarray(value, dtype=np.float64)
        norm = math.sqrt(float(q @ q)) if q.shape == (4,) else 0.0
        if not (math.isfinite(norm) and norm > 1e-12):
            raise TrackError(f"track {self.name!r}: key at {time_s} s is not a finite quaternion")
        q = q / norm
        if self.values and float(np.dot(q, self.values[-1])) < 0.0:
            q = -q  # keep neighbours in one hemisphere so slerp takes the short arc
        self._store(time_s, q, transition)

    def _is_hold(self, i: int, j: int) -> bool:
        return 1.0 - abs(float(np.dot(self.values[i], self.values[j]))) <= SAME_VALUE_EPS


def _lead_starts(times: list[float], is_hold: Callable[[int, int], bool], lead_s: float) -> None:
    if lead_s <= 0.0:
        return
    # held[i] = is_hold(i, i + 1), asked once per pair (it depends on the values alone)
    held = [is_hold(i, i + 1) for i in range(len(times) - 1)]
    for i in range(1, len(times) - 1):
        if held[i - 1] and not held[i]:
            times[i] -= min(lead_s, 0.5 * (times[i] - times[i - 1]))


class VectorTrack(_KeyedTrack[FloatArray]):
    """Several scalar channels keyed at shared times (a hand's fingers, the spine, the gaze
    target): one key holds all channels, so they are sampled with one segment lookup."""

    def __init__(self, name: str, channels: tuple[str, ...]) -> None:
        super().__init__(name)
        self.channels = channels

    @property
    def width(self) -> int:
        return len(self.channels)

    def key(self, time_s: float, value: FloatArray, transition: Transition = EASE_IN_OUT) -> None:
        v = np.array(value, dtype=np.float64).reshape(-1)
        if v.shape != (len(self.channels),) or not math.isfinite(float(v.sum())):
            raise TrackError(
                f"track {self.name!r}: key at {time_s} s needs {self.width} finite values"
            )
        self._store(time_s, v, transition)

    def _is_hold(self, i: int, j: int) -> bool:
        return bool(np.max(np.abs(self.values[i] - self.values[j])) <= SAME_VALUE_EPS)
