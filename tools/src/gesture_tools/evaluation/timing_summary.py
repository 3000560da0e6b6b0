"""Stroke-end errors of many clips pooled into the figures the report prints."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gesture_tools.evaluation.stroke_timing import StrokeTimingErrors


@dataclass(frozen=True)
class TimingSummary:
    """Pooled stroke-end errors of one realization mode (milliseconds)."""

    mode: str
    clips: int
    scripted: int
    matched: int
    median_abs_ms: float
    p90_abs_ms: float
    median_signed_ms: float
    """Positive: the motion's stroke ends come later than the script's."""


def summarize(mode: str, clips: Sequence[StrokeTimingErrors]) -> TimingSummary:
    """Pool `clips`; NaN figures where nothing matched."""
    errors_s = np.concatenate([c.errors_s for c in clips]) if clips else np.zeros(0)

    def ms(values: np.ndarray, q: float) -> float:
        return float(np.percentile(values, q) * 1000.0) if len(values) else math.nan

    return TimingSummary(
        mode=mode,
        clips=len(clips),
        scripted=sum(c.scripted for c in clips),
        matched=len(errors_s),
        median_abs_ms=ms(np.abs(errors_s), 50),
        p90_abs_ms=ms(np.abs(errors_s), 90),
        median_signed_ms=ms(errors_s, 50),
    )
