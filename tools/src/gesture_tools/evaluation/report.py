"""The evaluation's printed table (plain text, also pasted into the README)."""

from __future__ import annotations

import math

from gesture_tools.evaluation.paper_results import paper_results
from gesture_tools.evaluation.run import EvaluationResult


def _num(value: float | None, digits: int = 2) -> str:
    if value is None or not math.isfinite(value):
        return "—"
    return f"{value:.{digits}f}"


def _ms(value: float) -> str:
    return "—" if not math.isfinite(value) else f"{value:.0f}"


def render(result: EvaluationResult) -> str:
    """The three tables of the evaluation: recognizability, fidelity, timing."""
    config, paper = result.config, paper_results()
    texts = result.texts
    words = [t.word_count for t in texts]
    seconds = [t.speech.duration for t in texts]
    languages = sorted({t.language for t in texts})
    by_language = ", ".join(
        f"{sum(t.language == lang for t in texts)} {lang}" for lang in languages
    )
    speakers = [f.speaker for f in result.fidelity]
    r = result.recognizability
    lines = [
        f"Evaluation on {len(texts)} novel texts ({by_language}; {min(words)}-{max(words)} words, "
        f"{min(seconds):.0f}-{max(seconds):.0f} s), speakers {', '.join(speakers)}, "
        f"{config.seeds} seeds each, selection '{config.selection}'",
        "",
        "Recognizability (§7.1), a likelihood classifier on the scripts alone    ours   paper",
        f"  Test 1, one script: speaker named correctly ({r.single_count} scripts)".ljust(70)
        + f"{_num(r.single_accuracy)}   {paper.single_recognition:.2f}",
        "    by true speaker: "
        + ", ".join(f"{k} {_num(v)}" for k, v in r.single_by_speaker.items())
        + (f"; {r.empty_scripts} scripts without gestures" if r.empty_scripts else ""),
        f"  Test 2, side by side: pair assigned correctly ({r.pair_count} pairs)".ljust(70)
        + f"{_num(r.pair_accuracy)}   {paper.side_by_side_recognition:.2f}",
        "",
        "Fidelity: total-variation distance, generated vs profile (0 = same)  "
        + "  ".join(s.rjust(9) for s in speakers),
    ]

    def row(label: str, values: list[str]) -> str:
        return f"  {label}".ljust(70) + "  ".join(v.rjust(9) for v in values)

    figures = result.fidelity
    lines += [
        row("gestures / g-units generated", [f"{f.gestures}/{f.units}" for f in figures]),
        row("lexemes (Table II) vs own profile", [_num(f.lexeme_tv) for f in figures]),
        row(
            "lexemes vs the other speaker's profile (baseline)",
            [_num(min(f.lexeme_tv_other.values(), default=math.nan)) for f in figures],
        ),
        row("handedness (Fig. 9) vs own profile", [_num(f.handedness_tv) for f in figures]),
        row("g-unit sizes vs own profile", [_num(f.unit_size_tv) for f in figures]),
        row("g-unit sizes vs Table I", [_num(f.unit_size_tv_table_i) for f in figures]),
        row("gesture rate per min, generated", [_num(f.gesture_rate_per_min, 1) for f in figures]),
        row(
            "gesture rate per min, profile",
            [_num(f.profile_gesture_rate_per_min, 1) for f in figures],
        ),
        row(
            "scripts with a lexeme the animator does not model",
            [f"{result.not_animatable.get(f.speaker, 0)}/{f.scripts}" for f in figures],
        ),
    ]
    lines += _distribution_rows(result)
    lines += [
        "",
        f"Timing: stroke-end error, measured in the wrist motion − scripted (ms), "
        f"{config.timing_fps} fps, {config.timing_seeds} animatable seed(s) per text and speaker, "
        f"dynamic timing '{config.dynamic_timing}'",
        "  mode        clips  stroke ends matched  median |e|  p90 |e|  median e  "
        "markers median |e|",
    ]
    for t in result.timing:
        lines.append(
            f"  {t.mode:<10}  {t.clips:>5}  {t.matched:>7} of {t.scripted:<9}  "
            f"{_ms(t.median_abs_ms):>10}  {_ms(t.p90_abs_ms):>7}  {_ms(t.median_signed_ms):>8}  "
            f"{_ms(t.marker_median_abs_ms):>18}"
        )
    for mode, why in result.timing_unavailable.items():
        lines.append(f"  {mode:<10}  not measured: {why}")
    return "\n".join(lines)


DISTRIBUTION_TOP_LEXEMES = 8
"""How many of each profile's most frequent lexemes the distribution table lists."""


def _distribution_rows(result: EvaluationResult) -> list[str]:
    """Generated shares beside the profile's: top lexemes (Table II) and handedness (Fig. 9)."""
    lines = ["", "Distributions, generated % / profile %"]
    for f in result.fidelity:
        top = sorted(f.profile_lexeme_shares.items(), key=lambda kv: (-kv[1], kv[0]))
        cells = [
            f"{name} {100 * f.lexeme_shares.get(name, 0.0):.1f}/{100 * share:.1f}"
            for name, share in top[:DISTRIBUTION_TOP_LEXEMES]
        ]
        lines.append(f"  {f.speaker} lexemes: " + ", ".join(cells))
        hands = [
            f"{h} {100 * f.handedness_shares.get(h, 0.0):.1f}"
            f"/{100 * f.profile_handedness_shares.get(h, 0.0):.1f}"
            for h in ("LH", "RH", "2H")
        ]
        lines.append(f"  {f.speaker} handedness: " + ", ".join(hands))
    return lines
