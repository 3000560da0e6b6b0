"""The benchmark runs and reports the figures the runner reads (no timing is asserted)."""

from __future__ import annotations

from gesture_tools.bench_support.kinematic import BENCH_GESTURES, BENCH_UNITS, bench_kinematic


def test_bench_reports_its_figures() -> None:
    figures = bench_kinematic(1)
    assert {"median_ms", "p95_ms", "min_ms", "plan_median_ms", "frames"} <= set(figures)
    assert figures["gestures"] == BENCH_GESTURES and figures["units"] == BENCH_UNITS
    assert figures["frames"] == 58 * 30 + 1
    assert figures["median_ms"] > 0
