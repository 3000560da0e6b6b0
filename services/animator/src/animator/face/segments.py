"""What the face is animated from, as the animator's own small value objects.

The contract (GestureScript 1.1) carries phonemes per word and a `face` section planned by NOVA;
`animator.planning.script_face` reads them into these types, so the numerical core does not
depend on the contract's field names. Times are seconds from the start of the clip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from animator.quaternion import FloatArray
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
class PhonemeColumns:
    """Timed phonemes as columns (one entry per phoneme, in time order): what the mouth is
    mixed from. A clip has hundreds of phonemes; columns are built and checked at once instead
    of one value object each."""

    symbols: tuple[str, ...]
    """(N,) IPA symbols."""
    start_s: FloatArray
    """(N,) seconds."""
    end_s: FloatArray
    """(N,) seconds."""
    stress: NDArray[np.int64]
    """(N,) 0 unstressed, 1 primary, 2 secondary (as the contract's `stress`)."""

    def __post_init__(self) -> None:
        n = len(self.symbols)
        if not (self.start_s.shape == self.end_s.shape == self.stress.shape == (n,)):
            raise ValueError(
                f"phoneme columns must all be ({n},), got {self.start_s.shape}, "
                f"{self.end_s.shape} and {self.stress.shape}"
            )
        bad = ~(np.isfinite(self.start_s) & np.isfinite(self.end_s))
        if bad.any():
            k = int(np.argmax(bad))
            raise FaceInputError(f"phoneme {self.symbols[k]!r}: times must be finite")
        backwards = self.end_s < self.start_s
        if backwards.any():
            k = int(np.argmax(backwards))
            raise FaceInputError(
                f"phoneme {self.symbols[k]!r}: end {self.end_s[k]} s is before start "
                f"{self.start_s[k]} s"
            )
        overlap = self.start_s[1:] + 1e-6 < self.end_s[:-1]
        if overlap.any():
            k = int(np.argmax(overlap))
            a, b = self.symbols[k], self.symbols[k + 1]
            raise FaceInputError(
                f"phoneme {b!r} at {self.start_s[k + 1]} s starts before {a!r} ends at "
                f"{self.end_s[k]} s: phonemes must be in time order and not overlap"
            )

    def __len__(self) -> int:
        return len(self.symbols)

    @classmethod
    def of(cls, phonemes: tuple[PhonemeSegment, ...]) -> PhonemeColumns:
        """The columns of hand-built value objects (each already checked on its own)."""
        return cls(
            tuple(p.symbol for p in phonemes),
            np.array([p.start_s for p in phonemes], dtype=np.float64),
            np.array([p.end_s for p in phonemes], dtype=np.float64),
            np.array([p.stress for p in phonemes], dtype=np.int64),
        )


@dataclass(frozen=True)
class FaceScript:
    """Everything the face of one clip is made from.

    The phonemes come either as value objects (`phonemes`, handy for hand-built scripts and
    tests) or as ready columns (`columns`, what `animator.planning.script_face` builds straight
    from a script's words); after construction `columns` always holds them.
    """

    phonemes: tuple[PhonemeSegment, ...] = ()
    brow_raises: tuple[BrowRaise, ...] = ()
    blinks: tuple[Blink, ...] = ()
    columns: PhonemeColumns | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.columns is None:
            object.__setattr__(self, "columns", PhonemeColumns.of(self.phonemes))
        elif self.phonemes:
            raise ValueError("give the phonemes either as value objects or as columns, not both")

    @property
    def phoneme_columns(self) -> PhonemeColumns:
        """(N,) columns of every phoneme, in time order."""
        assert self.columns is not None  # set in __post_init__
        return self.columns
