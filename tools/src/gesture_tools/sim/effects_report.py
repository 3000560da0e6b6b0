"""The dynamic mode's effects and timing on NOVA scripts for novel text, as one table.

For each script (GestureScript JSON files, by default the NOVA-planned scripts of the evaluation
texts committed with the animator's tests, `tests/test_nova_scripts_for_animator.py`), the
script is realized kinematically and dynamically on one character (the evaluation's timing
character, `default`) at the working tension asked for, and every measure of
`gesture_tools.sim.effects` is pooled over the scripts; the stroke timing is the wrist-speed
detector's (`report.movement_end_errors_s`, the measure of NOVA's evaluation), per speaker and
overall, for each timing compensation asked for.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Final, Literal

import numpy as np

from animator.character.character import load_character
from animator.lexicon.animation_lexicon import Tension, load_animation_lexicon
from animator.motion.sampled import SampledMotion
from animator.planning.planner import plan_tracks
from animator.quaternion import FloatArray
from animator.sim.characters import character_sim
from animator.sim.dynamic import COMPENSATIONS, Compensation, plan_dynamic, simulate_tracks
from animator.sim.gain_table import DEFAULT_GAIN_SET, GAIN_SETS, GainSet
from animator.sim.working_tension import TensionOption
from gesture_schemas import GestureScript
from gesture_tools.sim import effects
from gesture_tools.sim.report import (
    foot_drift_m,
    movement_end_errors_s,
    scripted_stroke_ends,
    stroke_end_matches_s,
)

NOVA_SCRIPTS: Final = Path("services/animator/tests/data/nova_scripts")
"""NOVA's scripts for the evaluation texts, relative to the repository root."""
FPS: Final = 60
"""The evaluation's timing frame rate."""
TENSION_LEVELS: Final = {Tension.LOW: "low", Tension.MEDIUM: "medium", Tension.HIGH: "high"}
"""The animation lexicon's stroke tension levels (Table VI 'tension changes') by name."""


@dataclass
class EffectsTally:
    """The pooled measures of one set of scripts."""

    drops: list[effects.ArmDrop] = field(default_factory=list)
    kinematic_drops: list[effects.ArmDrop] = field(default_factory=list)
    elbow_dynamic_deg: list[float] = field(default_factory=list)
    elbow_kinematic_deg: list[float] = field(default_factory=list)
    torso_dynamic_deg: list[float] = field(default_factory=list)
    torso_kinematic_deg: list[float] = field(default_factory=list)
    fingers_dynamic_deg: list[float] = field(default_factory=list)
    fingers_kinematic_deg: list[float] = field(default_factory=list)
    peak_dynamic_m_s: list[float] = field(default_factory=list)
    peak_kinematic_m_s: list[float] = field(default_factory=list)
    wrist_distance_m: list[float] = field(default_factory=list)
    foot_drift_m: list[float] = field(default_factory=list)
    hips_range_m: list[float] = field(default_factory=list)
    timing_s: dict[tuple[str, str], list[float]] = field(default_factory=dict)
    """(compensation or 'kinematic', speaker) -> signed stroke-end errors."""
    paired_s: list[tuple[str, float, float]] = field(default_factory=list)
    """Every scripted stroke end: (its lexeme's tension level, signed error in the kinematic
    clip, in the dynamic clip of the first compensation), NaN where no movement end matched."""

    def by_tension(self, level: str | None = None) -> tuple[FloatArray, FloatArray]:
        """(kinematic, dynamic) signed errors of the stroke ends of one tension level (or
        all), NaN where unmatched."""
        rows = [(k, d) for t, k, d in self.paired_s if level is None or t == level]
        pairs = np.array(rows, dtype=np.float64).reshape(-1, 2)
        return pairs[:, 0], pairs[:, 1]

    def fast_peak_ratio(self) -> float:
        """Median dynamic/kinematic peak wrist speed over the strokes whose kinematic peak is
        in the fastest quarter."""
        dyn, kin = np.array(self.peak_dynamic_m_s), np.array(self.peak_kinematic_m_s)
        fast = kin >= np.percentile(kin, 75)
        return float(np.median(dyn[fast] / kin[fast]))

    def timing(self, mode: str, speaker: str | None = None) -> FloatArray:
        """(M,) |signed error| of the stroke ends of one mode (and speaker), seconds."""
        values = [
            v
            for (m, s), errs in self.timing_s.items()
            if m == mode and (speaker is None or s == speaker)
            for v in errs
        ]
        return np.abs(np.array(values, dtype=np.float64))


def speaker_of(path: Path) -> str:
    """`weather-report.en.jl.json` -> `jl`."""
    return path.name.removesuffix(".json").rsplit(".", 1)[-1]


def tally(
    paths: Sequence[Path],
    *,
    character_id: str = "default",
    tension: TensionOption | None = None,
    compensations: Sequence[Compensation] = COMPENSATIONS,
    seed: int = 0,
    gain_set: GainSet = DEFAULT_GAIN_SET,
) -> EffectsTally:
    """Realize every script both ways and pool the measures (see the module doc). The effects
    are measured with the first compensation; timing with each."""
    character = load_character(character_id)
    sim = character_sim(character_id, gain_set)
    lexicon = load_animation_lexicon(character.lexicon_layers)
    out = EffectsTally()
    for path in paths:
        script = GestureScript.model_validate_json(path.read_text("utf-8"))
        speaker = speaker_of(path)
        kinematic = plan_tracks(script, character, seed=seed).sample(FPS)
        out.timing_s.setdefault(("kinematic", speaker), []).extend(
            movement_end_errors_s(kinematic, script).tolist()
        )
        for k, compensation in enumerate(compensations):
            tracks = plan_dynamic(
                script,
                character,
                seed=seed,
                max_duration_s=120.0,
                compensation=compensation,
                tension=tension,
                gain_set=gain_set,
            )
            dynamic = simulate_tracks(tracks, sim, FPS, tension, compensation).motion
            out.timing_s.setdefault((compensation, speaker), []).extend(
                movement_end_errors_s(dynamic, script).tolist()
            )
            if k == 0:
                _measure(out, dynamic, kinematic, script)
                levels = [
                    TENSION_LEVELS[lexicon.get(g.lexeme).tension]
                    for g, _ in scripted_stroke_ends(script)
                ]
                out.paired_s += zip(
                    levels,
                    stroke_end_matches_s(kinematic, script).tolist(),
                    stroke_end_matches_s(dynamic, script).tolist(),
                    strict=True,
                )
    return out


def _measure(
    out: EffectsTally, dynamic: SampledMotion, kinematic: SampledMotion, script: GestureScript
) -> None:
    drops = effects.arm_drops(dynamic, kinematic, script)
    out.drops += drops
    out.kinematic_drops += effects.arm_drops(kinematic, kinematic, script)
    dyn, kin = effects.stroke_end_overshoot_deg(dynamic, kinematic, script)
    out.elbow_dynamic_deg += dyn.tolist()
    out.elbow_kinematic_deg += kin.tolist()
    torso_dyn, torso_kin, frames = effects.torso_response_deg(dynamic, kinematic)
    if frames:
        out.torso_dynamic_deg.append(torso_dyn)
        out.torso_kinematic_deg.append(torso_kin)
    fingers_dyn, fingers_kin = effects.passive_finger_motion_deg(dynamic, kinematic, drops)
    out.fingers_dynamic_deg += fingers_dyn.tolist()
    out.fingers_kinematic_deg += fingers_kin.tolist()
    peak_dyn, peak_kin = effects.peak_wrist_speeds_m_s(dynamic, kinematic, script)
    out.peak_dynamic_m_s += peak_dyn.tolist()
    out.peak_kinematic_m_s += peak_kin.tolist()
    out.wrist_distance_m.append(effects.gesture_wrist_distance_m(dynamic, kinematic, script))
    out.foot_drift_m.append(foot_drift_m(dynamic))
    hips = dynamic.root_position_w[:, 2]
    out.hips_range_m.append(float(hips.max() - hips.min()))


def _median(values: Sequence[float]) -> float:
    return float(np.median(values)) if len(values) else float("nan")


def render(t: EffectsTally, compensations: Sequence[str], speakers: Sequence[str]) -> str:
    """The table: each effect in both clips with the issue's limit, then the timing."""
    drops, kin_drops = t.drops, t.kinematic_drops
    rows = [
        ("arm drops measured (at-side, rest >= 1.2 s)", f"{len(drops)}", f"{len(kin_drops)}", ""),
        (
            "  wrist swing past rest, median cm",
            f"{_median([d.overshoot_m * 100 for d in drops]):.2f}",
            f"{_median([d.overshoot_m * 100 for d in kin_drops]):.2f}",
            ">= 1.5",
        ),
        (
            "  drops with >= 1 reversal",
            f"{sum(d.reversals >= 1 for d in drops)}",
            f"{sum(d.reversals >= 1 for d in kin_drops)}",
            "all",
        ),
        (
            "  drops settled by the next gesture",
            f"{sum(d.settled for d in drops)}",
            f"{sum(d.settled for d in kin_drops)}",
            "",
        ),
        (
            "stroke-end elbow overshoot, median deg",
            f"{_median(t.elbow_dynamic_deg):.2f}",
            f"{_median(t.elbow_kinematic_deg):.2f}",
            "1-3",
        ),
        (f"  over {len(t.elbow_dynamic_deg)} stroke ends that come to rest", "", "", ""),
        (
            "chest/neck motion under fast arms, deg",
            f"{_median(t.torso_dynamic_deg):.2f}",
            f"{_median(t.torso_kinematic_deg):.2f}",
            ">= 0.5",
        ),
        (
            "relaxed finger motion at rest, deg",
            f"{_median(t.fingers_dynamic_deg):.2f}",
            f"{_median(t.fingers_kinematic_deg):.2f}",
            "> kinematic",
        ),
        (
            "peak wrist speed, max m/s",
            f"{max(t.peak_dynamic_m_s):.2f}",
            f"{max(t.peak_kinematic_m_s):.2f}",
            "",
        ),
        ("  fastest quarter of strokes, dyn/kin", f"{t.fast_peak_ratio():.2f}", "1.00", "< 1"),
        (
            "wrists from kinematic over gestures, cm",
            f"{np.mean(t.wrist_distance_m) * 100:.2f}",
            "0",
            ">= 1.5",
        ),
        ("foot drift, max cm", f"{max(t.foot_drift_m) * 100:.2f}", "0", "<= 1"),
        ("hips height range, max cm", f"{max(t.hips_range_m) * 100:.2f}", "", "< 2"),
    ]
    lines = [f"{'effect':<46}{'dynamic':>9}{'kinematic':>11}  limit"]
    lines += [f"{name:<46}{dyn:>9}{kin:>11}  {limit}" for name, dyn, kin, limit in rows]
    lines.append("")
    lines.append(
        f"{'stroke-end timing |error|, ms':<46}{'median':>9}{'p90':>11}  n  (limit 60/120)"
    )
    for mode in ("kinematic", *compensations):
        for speaker in (*speakers, None):
            errors = t.timing(mode, speaker)
            if not errors.size:
                continue
            who = speaker or "both"
            lines.append(
                f"{'  ' + mode + ', ' + who:<46}{np.median(errors) * 1000:>9.0f}"
                f"{np.percentile(errors, 90) * 1000:>11.0f}  {errors.size}"
            )
    if t.paired_s:
        lines += _tension_breakdown(t, compensations[0])
    return "\n".join(lines)


def _tension_breakdown(t: EffectsTally, compensation: str) -> list[str]:
    """The stroke-end timing per lexicon tension level, and the dynamic-minus-kinematic offset
    of the stroke ends both clips have (the lag the simulation adds; not the issue's figure,
    which is against the script)."""
    lines = [
        "",
        f"{'by stroke tension, ' + compensation + ' |error|, ms':<46}{'median':>9}{'p90':>11}"
        "  n  > 120 ms",
    ]
    offsets = [f"{'dynamic - kinematic stroke end, ms':<46}{'median':>9}{'p90':>11}  n  signed"]
    for level in (*TENSION_LEVELS.values(), None):
        kinematic, dynamic = t.by_tension(level)
        found = np.abs(dynamic[~np.isnan(dynamic)])
        if not found.size:
            continue
        name = level or "all"
        lines.append(
            f"{'  ' + name:<46}{np.median(found) * 1000:>9.0f}"
            f"{np.percentile(found, 90) * 1000:>11.0f}  {found.size}  {int(np.sum(found > 0.12))}"
        )
        both = ~np.isnan(dynamic) & ~np.isnan(kinematic)
        lag = dynamic[both] - kinematic[both]
        if lag.size:
            offsets.append(
                f"{'  ' + name:<46}{np.median(np.abs(lag)) * 1000:>9.0f}"
                f"{np.percentile(np.abs(lag), 90) * 1000:>11.0f}  {lag.size}"
                f"  {np.median(lag) * 1000:+.0f}"
            )
    return [*lines, "", *offsets]


def main(argv: Sequence[str] | None = None) -> int:
    """`python -m gesture_tools.sim.effects_report`: the effects and stroke timing on NOVA's
    scripts for the evaluation texts."""
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.sim.effects_report")
    parser.add_argument("--character", default="default")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--scripts", type=Path, default=NOVA_SCRIPTS, help="directory of GestureScript JSON files"
    )
    parser.add_argument("--tension", default=None, help="low, medium, high or a factor")
    parser.add_argument(
        "--gains", choices=GAIN_SETS, default=DEFAULT_GAIN_SET,
        help="gain tables: tuned (default, low working tension) or tracking (earlier, stiff)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    paths = sorted(args.scripts.glob("*.json"))
    tension: Literal["low", "medium", "high"] | float | None = None
    if args.tension in ("low", "medium", "high"):
        tension = args.tension
    elif args.tension is not None:
        tension = float(args.tension)
    result = tally(
        paths, character_id=args.character, tension=tension, seed=args.seed, gain_set=args.gains
    )
    speakers = sorted({speaker_of(p) for p in paths})
    print(
        f"{len(paths)} scripts, character {args.character}, gains {args.gains}, "
        f"tension {tension or 'the character default'}"
    )
    print(render(result, ("lag", "paper"), speakers))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
