"""What the face is animated from, as the animator's own small value objects.

The contract (GestureScript 1.1) carries phonemes per word and a `face` section planned by NOVA;
`animator.planning.script_face` reads them into these types, so the numerical core does not
depend on the contract's field names. Times are seconds from the start of the clip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from service_common.domain_errors import DomainError


class FaceInputError(DomainError):
    """Phonemes, raises or blinks that cannot be animated (unordered, non-finite, unknown): a
    422 problem when it reaches the HTTP layer. The contract already refuses most of these; this
    guards the core for callers that build the value objects themselves."""

    title = "Face Cannot Be Animated"


@dataclass(frozen=True)
class PhonemeSegment:
    """One spoken phoneme: its IPA symbol and its span [start_s, end_s]."""

    symbol: str
    start_s: float
    end_s: float
    stress: int = 0
    """0 unstressed, 1 primary, 2 secondary (as the contract's `stress`)."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.start_s) and math.isfinite(self.end_s)):
            raise FaceInputError(f"phoneme {self.symbol!r}: times must be finite")
        if self.end_s < self.start_s:
            raise FaceInputError(
                f"phoneme {self.symbol!r}: end {self.end_s} s is before start {self.start_s} s"
            )

    @property
    def centre_s(self) -> float:
        return 0.5 * (self.start_s + self.end_s)


@dataclass(frozen=True)
class BrowRaise:
    """An eyebrow raise NOVA planned: rises from `start_s` to full `amplitude` at `apex_s`,
    holds until `release_s`, and is back at rest at `end_s`."""

    start_s: float
    apex_s: float
    release_s: float
    end_s: float
    amplitude: float
    """Peak weight in [0, 1] of `browInnerUp` (the outer brows follow, `face_shapes.json`)."""

    def __post_init__(self) -> None:
        times = (self.start_s, self.apex_s, self.release_s, self.end_s)
        if not all(math.isfinite(t) for t in times) or list(times) != sorted(times):
            raise FaceInputError(
                f"eyebrow raise times must be finite and ordered start <= apex <= release <= "
                f"end, got {times}"
            )
        if not 0.0 <= self.amplitude <= 1.0:
            raise FaceInputError(f"eyebrow raise amplitude must be in [0, 1], got {self.amplitude}")


@dataclass(frozen=True)
class Blink:
    """A blink: the lids begin to close at `start_s` and are open again `duration_s` later."""

    start_s: float
    duration_s: float | None = None
    """Closing + closed + opening, seconds; None: the shapes' default (`face_shapes.json`),
    whose phases are scaled in proportion when a duration is given."""
    amplitude: float = 1.0
    """1 closes the lids fully."""

    def __post_init__(self) -> None:
        if not math.isfinite(self.start_s):
            raise FaceInputError(f"blink start must be finite, got {self.start_s}")
        if self.duration_s is not None and not (
            math.isfinite(self.duration_s) and self.duration_s > 0
        ):
            raise FaceInputError(f"blink duration must be > 0 s, got {self.duration_s}")
        if not 0.0 <= self.amplitude <= 1.0:
            raise FaceInputError(f"blink amplitude must be in [0, 1], got {self.amplitude}")


@dataclass(frozen=True)
class FaceScript:
    """Everything the face of one clip is made from."""

    phonemes: tuple[PhonemeSegment, ...] = ()
    brow_raises: tuple[BrowRaise, ...] = ()
    blinks: tuple[Blink, ...] = ()

    def __post_init__(self) -> None:
        for a, b in zip(self.phonemes, self.phonemes[1:], strict=False):
            if b.start_s + 1e-6 < a.end_s:
                raise FaceInputError(
                    f"phoneme {b.symbol!r} at {b.start_s} s starts before {a.symbol!r} ends at "
                    f"{a.end_s} s: phonemes must be in time order and not overlap"
                )
