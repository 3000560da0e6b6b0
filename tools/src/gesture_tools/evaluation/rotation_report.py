"""The rotation study (`rotations`) as text: every rotation, then the pooled figures."""

from __future__ import annotations

import math

from gesture_tools.evaluation.corpus_split import ALTERNATE_PATTERN
from gesture_tools.evaluation.paper_results import paper_results
from gesture_tools.evaluation.rotation_pool import PooledFigures
from gesture_tools.evaluation.rotation_study import RotationStudy


def _num(value: float) -> str:
    return "n/a" if math.isnan(value) else f"{value:.2f}"


def _ci(low_high: tuple[float, float]) -> str:
    return f"[{_num(low_high[0])}, {_num(low_high[1])}]"


def _cell(accuracy: float, interval: tuple[float, float], count: int) -> str:
    return f"{_num(accuracy)} {_ci(interval)} ({count})"


def render(study: RotationStudy) -> str:
    """Per rotation and pooled, with counts; the generated side with the paper's figures."""
    pattern = "".join("B" if flag else "H" for flag in ALTERNATE_PATTERN)
    segments = ", ".join(f"{k} {v}" for k, v in study.segments.items())
    lines = [
        f"Rotations of the alternate split (pattern {pattern}, B build, H held out): rotation r "
        "builds segment k",
        f"when the pattern's (k - r) mod {len(ALTERNATE_PATTERN)}-th letter is B; rotation 0 is "
        f"make eval's split. Segments: {segments}.",
        "Each rotation as make eval handles rotation 0: build-part profile with θ_unit fitted on "
        "it, observers",
        "learned from that rotation's held-out re-creations only.",
        "  rotation  build segments / held-out scripts",
    ]
    for r in study.splits:
        lines.append(
            f"  {r.rotation:<8}  " + ", ".join(f"{k} {b} / {h}" for k, (b, h) in r.parts.items())
        )
    lines += [
        "",
        "The real speakers' build-part segments (the protocol's ceiling), re-created and animated "
        "as make eval's",
        "ceiling block, judged by that rotation's observers; pooled intervals resample each "
        "speaker's segments",
    ]
    for f in study.ceiling:
        lines += _rows(f, "segments")
    if study.generated:
        paper = paper_results()
        c = study.config
        motion = (
            f"; motion: clips of the first {c.motion_seeds} animatable seeds per text and speaker"
            if c.motion
            else ""
        )
        lines += [
            "",
            f"Generated: text set A ({study.texts} texts) x {c.seeds} seeds x 2 speakers per "
            f"rotation{motion};",
            "the profiles of each rotation's build part, its observers; pooled intervals resample "
            f"texts x seeds (paper: {paper.single_recognition:.2f} / "
            f"{paper.side_by_side_recognition:.2f})",
        ]
        for f in study.generated:
            lines += _rows(f, "texts x seeds")
    elif not study.config.generated:
        lines += ["", "Generated side not run (--no-generated)."]
    return "\n".join(lines)


def _rows(f: PooledFigures, clusters: str) -> list[str]:
    item = "scripts" if f.observer == "scripts" else "clips"
    lines = [
        f"  {f.observer} observer",
        f"    rotation  Test 1 [95 % CI] ({item})".ljust(46)
        + "by true speaker".ljust(22)
        + "Test 2 [95 % CI] (pairs)",
    ]
    for r in f.rotations:
        rec = r.recognition
        lines.append(
            f"    {r.rotation:<8}  "
            + _cell(rec.single_accuracy, r.single_interval, rec.single_count).ljust(32)
            + ", ".join(f"{k} {_num(v)}" for k, v in rec.single_by_speaker.items()).ljust(22)
            + _cell(rec.pair_accuracy, r.pair_interval, rec.pair_count)
        )
    lines += [
        "    pooled    "
        + _cell(f.single_accuracy, f.single_interval, f.single_count).ljust(32)
        + ", ".join(f"{k} {_num(v)}" for k, v in f.single_by_speaker.items()).ljust(22)
        + _cell(f.pair_accuracy, f.pair_interval, f.pair_count),
        "              judgements from "
        + ", ".join(f"{k} {v}" if k else str(v) for k, v in f.single_clusters.items())
        + f" {clusters}; resampling judgements as if independent: "
        + f"{_ci(f.single_independent_interval)} / {_ci(f.pair_independent_interval)}",
    ]
    return lines
