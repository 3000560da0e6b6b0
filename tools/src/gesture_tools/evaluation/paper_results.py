"""The paper's published figures the evaluation compares with: Table I and §7.1.

Loaded once from `nova/evaluation/data/paper_results.json` and validated there; an invalid file
raises `EvaluationDataError` naming the file and the entry.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from types import MappingProxyType

from gesture_tools.evaluation.errors import EvaluationDataError

DATA_FILE = "data/paper_results.json"
UNIT_SIZE_BUCKETS = ("1", "2", "3", "4", "5", "6", ">6")
"""Table I's columns: units of 1..6 gestures and of more than 6."""


@dataclass(frozen=True)
class PaperResults:
    """Table I as shares (each row sums to 1) and §7.1's recognition rates (fractions)."""

    unit_size_shares: Mapping[str, Mapping[str, float]]
    """speaker -> Table I bucket -> share of units."""
    unit_counts: Mapping[str, int]
    single_recognition: float
    """§7.1 Test 1: one clip, 69 % correct."""
    side_by_side_recognition: float
    """§7.1 Test 2: both clips side by side, 88 % correct."""


def _fail(entry: str, problem: str) -> EvaluationDataError:
    return EvaluationDataError(f"nova/evaluation/{DATA_FILE}: {entry}: {problem}")


def _fraction(value: object, entry: str) -> float:
    if not isinstance(value, int | float) or not math.isfinite(value) or not 0 <= value <= 1:
        raise _fail(entry, f"must be a fraction in [0, 1], got {value!r}")
    return float(value)


@functools.cache
def paper_results() -> PaperResults:
    """The packaged figures (validated on first use)."""
    raw = json.loads(
        resources.files("gesture_tools.evaluation").joinpath(DATA_FILE).read_text("utf-8")
    )
    if tuple(raw.get("unit_size_buckets", ())) != UNIT_SIZE_BUCKETS:
        raise _fail("unit_size_buckets", f"must be {list(UNIT_SIZE_BUCKETS)}")
    shares: dict[str, Mapping[str, float]] = {}
    for speaker, row in raw["unit_sizes_percent"].items():
        entry = f"unit_sizes_percent.{speaker}"
        if len(row) != len(UNIT_SIZE_BUCKETS) or not all(
            isinstance(v, int | float) and math.isfinite(v) and v >= 0 for v in row
        ):
            raise _fail(entry, f"needs {len(UNIT_SIZE_BUCKETS)} percentages >= 0, got {row!r}")
        total = float(sum(row))
        # Table I's rows are rounded to 0.1 %, so they sum to 100 only within rounding.
        if abs(total - 100.0) > 0.5:
            raise _fail(entry, f"percentages sum to {total}, not 100")
        shares[speaker] = MappingProxyType(
            {b: v / total for b, v in zip(UNIT_SIZE_BUCKETS, row, strict=True)}
        )
    recognition = raw["recognition"]
    return PaperResults(
        unit_size_shares=MappingProxyType(shares),
        unit_counts=MappingProxyType({k: int(v) for k, v in raw["unit_counts"].items()}),
        single_recognition=_fraction(recognition.get("single"), "recognition.single"),
        side_by_side_recognition=_fraction(
            recognition.get("side_by_side"), "recognition.side_by_side"
        ),
    )


def unit_size_bucket(size: int) -> str:
    """Table I's column of a unit with `size` gestures ('1'..'6', '>6')."""
    if size < 1:
        raise ValueError(f"a g-unit has at least one gesture, got {size}")
    return str(size) if size <= 6 else ">6"
