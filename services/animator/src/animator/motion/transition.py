"""Transition functions between two keys (paper §6.1): cubic Hermite curves in time and value.

A transition maps normalized time u in [0, 1] (0 at the earlier key, 1 at the later one) to the
normalized progress s in [0, 1] between the two key values. It is the cubic Hermite curve

    s(w) = (3w² − 2w³) + m0 (w³ − 2w² + w) + m1 (w³ − w²),

with end tangents m0, m1 (in normalized units: 1 means the slope of a straight line) and a time
warp w(u) of exponent γ: w = u^γ for γ >= 1, w = 1 - (1 - u)^(1/γ) for γ < 1. Ease-in/ease-out
(m0 = m1 = 0) is the default: every key then has zero velocity on both sides, so a track is C1
at its keys. A warp γ > 1 keeps the eased ends but moves the peak velocity late in the movement,
an acceleration throughout (the lexicon's Wipe, §4.1.3); γ < 1 mirrors it (an explosive start
that decelerates), still eased at both ends with a bounded second derivative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animator.quaternion import FloatArray

MIN_WARP_EXPONENT = 0.25
MAX_WARP_EXPONENT = 4.0


@dataclass(frozen=True)
class Transition:
    """The shape of one segment between two keys."""

    tangent_start: float = 0.0
    """m0: normalized slope at the earlier key (0 = ease in)."""
    tangent_end: float = 0.0
    """m1: normalized slope at the later key (0 = ease out)."""
    warp_exponent: float = 1.0
    """γ of the time warp w = u^γ; 1 = no warp, > 1 accelerates through the movement."""

    def __post_init__(self) -> None:
        if not MIN_WARP_EXPONENT <= self.warp_exponent <= MAX_WARP_EXPONENT:
            raise ValueError(
                f"warp_exponent must lie in [{MIN_WARP_EXPONENT}, {MAX_WARP_EXPONENT}], "
                f"got {self.warp_exponent}"
            )
        for name, value in (
            ("tangent_start", self.tangent_start),
            ("tangent_end", self.tangent_end),
        ):
            if not np.isfinite(value) or abs(value) > 3.0:
                raise ValueError(f"{name} must be finite and within [-3, 3], got {value}")


EASE_IN_OUT = Transition()
"""The default ease-in/ease-out transition (zero velocity at both keys)."""

LINEAR = Transition(tangent_start=1.0, tangent_end=1.0)
"""Constant velocity (the progressive's translation offset of §6.4.2, step 6)."""


def warped_ease(exponent: float) -> Transition:
    """Ease-in/ease-out with a time warp w = u^exponent (§4.1.3 transition warps)."""
    return Transition(warp_exponent=exponent)


def progress(
    u: FloatArray,
    tangent_start: FloatArray | float,
    tangent_end: FloatArray | float,
    warp: FloatArray | float,
) -> FloatArray:
    """Normalized progress s(u) of the Hermite transitions; all arrays broadcast together
    (a scalar for a uniform argument: warp 1 or tangent 0 then costs nothing).

    u is clipped to [0, 1] first (times outside a segment hold its end values).
    """
    w = np.array(np.clip(u, 0.0, 1.0), dtype=np.float64)
    if not _is_scalar(warp, 1.0):
        warp = np.broadcast_to(warp, w.shape)
        late = warp > 1.0
        if np.any(late):
            w[late] = w[late] ** warp[late]
        early = warp < 1.0
        if np.any(early):
            w[early] = 1.0 - (1.0 - w[early]) ** (1.0 / warp[early])
    w2 = w * w
    w3 = w2 * w
    s = 3.0 * w2 - 2.0 * w3
    # a zero tangent's term is ±0 and s >= +0 for w in [0, 1], so adding it changes no bit
    if not _is_scalar(tangent_start, 0.0):
        s = s + tangent_start * (w3 - 2.0 * w2 + w)
    if not _is_scalar(tangent_end, 0.0):
        s = s + tangent_end * (w3 - w2)
    return np.asarray(s, dtype=np.float64)


def _is_scalar(x: FloatArray | float, value: float) -> bool:
    """True iff `x` is a scalar equal to `value` (callers pass one for a uniform argument)."""
    return np.ndim(x) == 0 and float(x) == value
