"""A measured figure with its target, and the table they print as."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True)
class Figure:
    """One number of the benchmark table."""

    key: str
    """Machine-readable name, e.g. `planning_median_ms` (the JSON output's key)."""
    label: str
    value: float
    unit: str
    target: float | None = None
    better: Literal["lower", "higher"] = "lower"
    pinned: bool = False
    """Measured with the process pinned to one core."""

    @property
    def meets_target(self) -> bool | None:
        if self.target is None or not math.isfinite(self.value):
            return None
        return self.value <= self.target if self.better == "lower" else self.value >= self.target


@dataclass(frozen=True)
class Missing:
    """A figure that could not be measured, and why (its measurement failed, or the services of
    the HTTP figures did not start)."""

    label: str
    reason: str


Row = Figure | Missing


def _value(value: float) -> str:
    if not math.isfinite(value):
        return str(value)
    if value == 0 or abs(value) >= 100:
        return f"{value:.0f}"
    if abs(value) >= 10:
        return f"{value:.1f}"
    return f"{value:.3g}" if abs(value) < 1 else f"{value:.2f}"


def render_table(title: str, rows: Sequence[Row]) -> str:
    """`rows` as an aligned text table: figure, value, target and whether it is met."""
    label_width = max([len(r.label) for r in rows] + [6]) + 2
    lines = [title, f"{'figure'.ljust(label_width)}{'value':>10}  {'unit':<6}{'target':>10}  met"]
    for row in rows:
        if isinstance(row, Missing):
            lines.append(f"{row.label.ljust(label_width)}{'—':>10}  not measured: {row.reason}")
            continue
        comparison = "≤" if row.better == "lower" else "≥"
        target = f"{comparison} {_value(row.target)}" if row.target is not None else ""
        met = {True: "yes", False: "NO", None: ""}[row.meets_target]
        pin = " (1 core)" if row.pinned else ""
        lines.append(
            f"{row.label.ljust(label_width)}{_value(row.value):>10}  {row.unit:<6}"
            f"{target:>10}  {met}{pin}"
        )
    return "\n".join(lines)
