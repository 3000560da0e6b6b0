"""The evaluation's printed table (plain text, also pasted into the README)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from gesture_tools.evaluation.motion_features import MOTION_FEATURES
from gesture_tools.evaluation.motion_study import MotionStudy
from gesture_tools.evaluation.paper_results import paper_results
from gesture_tools.evaluation.run import EvaluationResult
from gesture_tools.evaluation.script_observer import TERMS
from gesture_tools.evaluation.split_balance import NULL_DRAWS, PROPERTIES


def _num(value: float | None, digits: int = 2) -> str:
    if value is None or not math.isfinite(value):
        return "—"
    return f"{value:.{digits}f}"


def _ms(value: float) -> str:
    return "—" if not math.isfinite(value) else f"{value:.0f}"


def render(result: EvaluationResult) -> str:
    """The three tables of the evaluation: recognizability, fidelity, timing."""
    config = result.config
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
        f"{config.seeds} seeds each, selection '{config.selection}', tag_lexemes "
        f"'{config.tag_lexemes}', θ_unit '{config.theta_unit_source}', hands "
        f"'{config.handedness_combination}', rest poses '{config.rest_poses}'",
        "",
        *_study_rows(result),
        *_ceiling_rows(result),
        *_separation_rows(result),
        *_variant_rows(result),
        "",
        "Upper bound, not a study: each script scored with the profiles that generated it",
        f"  Test 1 ({r.single_count} scripts) {_num(r.single_accuracy)}, by speaker "
        + ", ".join(f"{k} {_num(v)}" for k, v in r.single_by_speaker.items())
        + f"; Test 2 ({r.pair_count} pairs) {_num(r.pair_accuracy)}",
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
        row(
            "gesture space: start heights (Table III) vs GestureDB",
            [_num(f.height_tv) for f in figures],
        ),
        row("rest poses (§5.2.4) vs the corpus's units", [_num(f.rest_pose_tv) for f in figures]),
        row("rest time by pose vs the corpus's rest time", [_num(f.rest_time_tv) for f in figures]),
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
        "  mode        clips  stroke ends matched  median |e|  p90 |e|  median e",
    ]
    for t in result.timing:
        lines.append(
            f"  {t.mode:<10}  {t.clips:>5}  {t.matched:>7} of {t.scripted:<9}  "
            f"{_ms(t.median_abs_ms):>10}  {_ms(t.p90_abs_ms):>7}  {_ms(t.median_signed_ms):>8}"
        )
    for mode, why in result.timing_unavailable.items():
        lines.append(f"  {mode:<10}  not measured: {why}")
    return "\n".join(lines)


def _interval(low_high: tuple[float, float]) -> str:
    return f"[{_num(low_high[0])}, {_num(low_high[1])}]"


def _balance_rows(result: EvaluationResult) -> list[str]:
    """How alike the two parts are under each rule, against random segment splits."""
    if not result.balance:
        return []
    lines = [
        "  How alike the parts are (TV build part vs held-out part, from the annotation; chance:",
        f"  median / 90th percentile over {NULL_DRAWS} seeded random splits of whole segments)",
        "  speaker  split        " + "".join(p.rjust(12) for p in PROPERTIES),
    ]
    for b in result.balance:
        lines.append(f"  {b.speaker:<8} {b.rule:<12} " + "".join(_num(x).rjust(12) for x in b.tv))
    for speaker, (median, p90) in result.chance.items():
        cells = "".join(f"{_num(m)}/{_num(p)}".rjust(12) for m, p in zip(median, p90, strict=True))
        lines.append(f"  {speaker:<8} {'chance':<12} " + cells)
    return lines


def _study_rows(result: EvaluationResult) -> list[str]:
    """§7.1's study: split, observer training, Test 1 / Test 2 with 95 % intervals."""
    paper, study = paper_results(), result.study
    r = study.recognition
    rule = result.config.split
    lines = [
        "",
        f"Split of each demo corpus, rule '{rule}' (build part -> profile; held-out part -> "
        "observer)",
    ]
    for s in result.splits:
        c = s.corpus
        whole = (
            f"{s.split.build_segments} / {s.split.held_out_segments} monologue segments whole"
            if c.monologue_segments
            else "the corpus has no monologue segments"
        )
        spans = s.split.build_spans_s
        where = (
            f"0-{spans[0][1]:.1f} s"
            if len(spans) == 1 and spans[0][0] == 0.0
            else f"{len(spans)} segments"
        )
        lines.append(
            f"  {s.speaker}: build {where}, {s.split.build_duration_s:.1f} s of "
            f"{c.media_duration:.0f} s ({s.profile.gesture_count} gestures, "
            f"{s.profile.unit_count} g-units); held out re-created as {len(s.held_out)} "
            f"scripts with {sum(len(x.gestures()) for x in s.held_out)} gestures; {whole}"
        )
        fit = s.profile.unit_formation
        if fit is not None:
            lines.append(
                f"      θ_unit fitted on the build part: {fit.theta_unit_s:.2f} s (unit sizes of "
                f"its re-planned text vs its annotation: TV {fit.unit_size_tv:.2f}; at the "
                f"paper's {s.profile.theta_unit:.1f} s: {fit.paper_unit_size_tv:.2f})"
            )
            if fit.units_per_min is not None:
                target = (
                    f" (objective: sizes and rate, the part's {fit.target_units_per_min:.1f})"
                    if fit.target_units_per_min is not None
                    else " (objective: sizes)"
                )
                lines.append(
                    f"      units a minute of its re-planned text: {fit.units_per_min:.1f}{target}"
                )
    lines += _balance_rows(result)
    lines += [
        "",
        "Study (§7.1): an observer that learned each speaker from held-out re-created scripts",
        "names the speaker of novel-text scripts; bootstrap 95 % interval      ours  [95 % CI]"
        "      paper",
        f"  Test 1, one script ({r.single_count} scripts)".ljust(70)
        + f"{_num(r.single_accuracy)}  {_interval(study.single_interval)}   "
        + f"{paper.single_recognition:.2f}",
        "    by true speaker: "
        + ", ".join(f"{k} {_num(v)}" for k, v in r.single_by_speaker.items())
        + (f"; {r.empty_scripts} scripts without gestures" if r.empty_scripts else ""),
        f"  Test 2, side by side ({r.pair_count} pairs)".ljust(70)
        + f"{_num(r.pair_accuracy)}  {_interval(study.pair_interval)}   "
        + f"{paper.side_by_side_recognition:.2f}",
    ]
    if study.terms:
        lines += [
            "  What each factor of the script observer gives, by true speaker (mean log ratio",
            "  own - other per script / share of scripts the factor alone names right)",
            "  speaker  scripts" + "".join(t.rjust(15) for t in TERMS),
        ]
        for t in study.terms:
            cells = "".join(
                f"{m:+.2f} / {_num(a)}".rjust(15)
                for m, a in zip(t.mean_log_ratio, t.alone_correct, strict=True)
            )
            lines.append(f"  {t.speaker:<8} {t.scripts:>7}" + cells)
    for text_set, m in result.motion.items():
        lines += _motion_rows(text_set, m, paper.single_recognition, paper.side_by_side_recognition)
    return lines


def _ceiling_rows(result: EvaluationResult) -> list[str]:
    """Both observers on the build part's real segments: the protocol's ceiling, printed with
    no paper column (it is not a result of the generator)."""
    c = result.real_material
    if c is None:
        return []
    segments = ", ".join(f"{k} {v}" for k, v in c.segments.items())
    lines = [
        "",
        "The real speakers, build-part segments, same observers: each build segment re-created as",
        f"the held-out ones ({segments} segments), judged by the observers learned from the",
        "held-out part above. A ceiling of the protocol (the speakers' own material, never seen by",
        "the observers), not a result of the generator; Test 2 pairs every jl segment with every",
        "mr segment (interval: segments resampled)                            real  [95 % CI]",
    ]
    figures = [c.scripts] + ([c.motion] if c.motion is not None else [])
    for f in figures:
        r = f.recognition
        what = "script" if f.observer == "scripts" else "clip"
        extra = (
            f", '{c.cut}' cut, {c.frame} frame, {c.fps} fps; gestures the animator does not "
            "model left out: " + ", ".join(f"{k} {v}" for k, v in c.gestures_left_out.items())
            if f.observer == "motion"
            else ""
        )
        lines += [
            f"  {f.observer} observer{extra}",
            f"    Test 1, one {what} ({r.single_count} {what}s)".ljust(70)
            + f"{_num(r.single_accuracy)}  {_interval(f.single_interval)}",
            "      by true speaker: "
            + ", ".join(f"{k} {_num(v)}" for k, v in r.single_by_speaker.items())
            + (f"; {r.empty_scripts} without gestures" if r.empty_scripts else ""),
            f"    Test 2, side by side ({r.pair_count} pairs)".ljust(70)
            + f"{_num(r.pair_accuracy)}  {_interval(f.pair_interval)}",
        ]
    return lines


def _motion_rows(text_set: str, m: MotionStudy, paper_1: float, paper_2: float) -> list[str]:
    """One text set's motion observer: its tests under its cut and the other, the rest shares
    of both kinds of clip, the counts and what each feature gives."""
    mr = m.figures.recognition
    trained = ", ".join(f"{k} {v}" for k, v in m.figures.training_scripts.items())
    segments = ", ".join(f"{k} {v}" for k, v in m.held_out_scripts.items())
    left = ", ".join(f"{k} {v}" for k, v in m.training_gestures_left_out.items())
    lines = [
        "",
        f"Motion observer, text set {text_set}: joint positions only (kinematic clips, "
        f"{m.fps} fps, default character); learned from held-out re-creation clips, one per "
        f"held-out segment ({segments} segments; clips shown {trained}; gestures of lexemes "
        f"the animator does not model left out: {left}); every clip cut by '{m.cut}', wrists "
        f"in the {m.frame} frame",
        f"  Test 1, one clip ({mr.single_count} clips)".ljust(70)
        + f"{_num(mr.single_accuracy)}  {_interval(m.figures.single_interval)}   "
        + f"{paper_1:.2f}",
        "    by true speaker: "
        + ", ".join(f"{k} {_num(v)}" for k, v in mr.single_by_speaker.items()),
        f"  Test 2, side by side ({mr.pair_count} pairs)".ljust(70)
        + f"{_num(mr.pair_accuracy)}  {_interval(m.figures.pair_interval)}   "
        + f"{paper_2:.2f}",
    ]
    if m.by_cut:
        lines += [
            "  Both kinds of clip cut by one rule ('units': first unit's start to last unit's",
            "  end; 'script': whole scripts, the first round's stimulus); rest share held out /",
            "  generated per speaker",
            "  cut      Test 1              Test 2              rest share",
        ]
        for cut, f in m.by_cut.items():
            rest = ", ".join(
                f"{s} {_num(h)}/{_num(g)}" for s, (h, g) in m.rest_share.get(cut, {}).items()
            )
            lines.append(
                f"  {cut:<8} {_num(f.recognition.single_accuracy)} "
                f"{_interval(f.single_interval):<14} {_num(f.recognition.pair_accuracy)} "
                f"{_interval(f.pair_interval):<14} {rest}"
            )
    if m.terms:
        speakers = [t.speaker for t in m.terms]
        lines += [
            f"  What each motion feature gives under '{m.cut}', by true speaker (mean log ratio",
            "  own - other per clip / share of clips the feature alone names right), and its",
            "  clip means held out / generated per speaker",
            "  "
            + "feature".ljust(20)
            + "".join(f"{t.speaker} ({t.scripts} clips)".rjust(22) for t in m.terms)
            + "".join(f"{s} held/gen".rjust(18) for s in speakers if s in m.feature_means),
        ]
        for k, name in enumerate(MOTION_FEATURES):
            lines.append(
                f"  {name:<20}"
                + "".join(
                    f"{t.mean_log_ratio[k]:+.2f} / {_num(t.alone_correct[k])}".rjust(22)
                    for t in m.terms
                )
                + "".join(
                    f"{_num(m.feature_means[s][0][k])} / {_num(m.feature_means[s][1][k])}".rjust(18)
                    for s in speakers
                    if s in m.feature_means
                )
            )
    return lines


def _separation_rows(result: EvaluationResult) -> list[str]:
    """What separates the held-out parts, and whether set A's scripts carry it."""
    if not result.separation:
        return []
    speakers = list(result.separation[0].profile_to_own)
    both = "/".join(speakers)
    lines = [
        "",
        "What separates the speakers in the held-out parts, and whether set A's scripts carry it",
        f"(TV; per speaker {both}; carried where generated -> own < generated -> other)",
        "  property        between held-out  profile -> own  generated -> own  generated -> other",
    ]

    def cells(table: Mapping[str, float]) -> str:
        return "/".join(_num(table[s]) for s in speakers)

    for p in result.separation:
        lines.append(
            f"  {p.name:<16}{_num(p.between_held_out):>16}  {cells(p.profile_to_own):>14}"
            f"  {cells(p.generated_to_own):>16}  {cells(p.generated_to_other):>18}"
        )
    return lines


def _variant_rows(result: EvaluationResult) -> list[str]:
    """Before/after of each style change, on both text sets (script observer, fidelity)."""
    if not result.variants:
        return []
    speakers = [f.speaker for f in result.variants[0].fidelity]
    sets = {"A": len(result.texts), "B": len(result.second_texts)}
    lines = [
        "",
        "Style changes, each added to the row above (script observer on the scripts, motion",
        "observer on the clips; TV to the profile's lexemes and to Table I's unit sizes, per "
        "speaker " + "/".join(speakers) + "); text set A: the "
        f"{sets['A']} texts above, B: {sets['B']} texts written after A was frozen",
        "                                                 script observer"
        "                         motion observer",
        "  set  planner".ljust(42)
        + "scripts  Test 1 [95 % CI]   Test 2 [95 % CI]    clips  Test 1 [95 % CI]"
        "   Test 2 [95 % CI]   lexeme TV  unit TV",
    ]
    for v in result.variants:
        r = v.study.recognition
        lex = "/".join(_num(f.lexeme_tv) for f in v.fidelity)
        unit = "/".join(_num(f.unit_size_tv_table_i) for f in v.fidelity)
        if v.motion is None:
            motion = f"{'—':>5}  {'—':<18} {'—':<18}"
        else:
            m = v.motion.figures
            motion = (
                f"{v.motion.tested_clips:>5}  {_num(m.recognition.single_accuracy)} "
                f"{_interval(m.single_interval)}  {_num(m.recognition.pair_accuracy)} "
                f"{_interval(m.pair_interval)}"
            )
        lines.append(
            f"  {v.text_set:<4} {v.name}".ljust(42)
            + f"{v.scripts:>7}  {_num(r.single_accuracy)} {_interval(v.study.single_interval)}"
            + f"  {_num(r.pair_accuracy)} {_interval(v.study.pair_interval)}"
            + f"  {motion}  {lex:>9}  {unit:>8}"
        )
    return lines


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
        if f.rest_pose_shares is not None and f.profile_rest_pose_shares is not None:
            generated, corpus = f.rest_pose_shares, f.profile_rest_pose_shares
            rests = [
                f"{pose} {100 * generated.get(pose, 0.0):.1f}/{100 * corpus.get(pose, 0.0):.1f}"
                for pose in ("at-side", "clasped", "in-pockets")
            ]
            lines.append(f"  {f.speaker} rest poses: " + ", ".join(rests))
        if f.rest_time_shares is not None and f.profile_rest_time_shares is not None:
            generated, corpus = f.rest_time_shares, f.profile_rest_time_shares
            times = [
                f"{pose} {100 * generated.get(pose, 0.0):.1f}/{100 * corpus.get(pose, 0.0):.1f}"
                for pose in ("at-side", "clasped", "in-pockets")
            ]
            lines.append(f"  {f.speaker} rest time: " + ", ".join(times))
    return lines
