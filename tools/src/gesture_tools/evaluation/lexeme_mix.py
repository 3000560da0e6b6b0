"""Where the lexeme mix moves: the profile's Table II shares traced through every planner stage.

    python -m gesture_tools.evaluation.lexeme_mix [--seeds N] [--speech-dir DIR] [--split RULE]

For each speaker (build-part profile, `study.split_speakers`) and each `tag_lexemes` mode, over
the evaluation texts:

    profile     π(l), the profile's lexeme_frequency (Table II)
    model       Σ over the rhemes' tag occurrences s of P(l|s): what the tag model itself asks
                for on this text (P̂ of the profile, or the pooled P̃), before any gate
    created     the frames creation makes on the tags' own words (focus copies not counted)
    selected    the frames selection keeps (§5.2.2)
    planned     the gestures unit planning places (§5.2.4; collisions drop some)

Each stage is printed as TV(stage, profile) and the shares of the lexemes that move most. The
difference between `model` and `profile` is the text (its tags are not the corpus's); the
differences after it are the planner's.
"""

from __future__ import annotations

import argparse
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from gesture_schemas.profile import GestureProfile
from gesture_tools.evaluation.fidelity import total_variation
from gesture_tools.evaluation.texts import SPEECH_DIRECTORY, EvaluationText, load_texts
from nova.planner.analysis import Analyzer
from nova.planner.generate import plan
from nova.planner.graph import ArcKind, arcs_inside
from nova.planner.options import GenerationOptions
from nova.planner.tag_lexemes import pooled_tag_lexemes

STAGES = ("model", "created", "selected", "planned")
MODES: tuple[Literal["paper", "pooled"], ...] = ("paper", "pooled")


@dataclass(frozen=True)
class LexemeTrace:
    """One speaker and mode: lexeme counts (or expected counts) at every stage."""

    speaker: str
    mode: str
    profile: Mapping[str, float]
    stages: Mapping[str, Mapping[str, float]]
    prior_strength: float | None = None
    """κ of the pooled estimate (None for the paper's)."""

    def tv(self, stage: str) -> float:
        return total_variation(self.stages[stage], self.profile)

    def share(self, stage: str, lexeme: str) -> float:
        counts = self.stages[stage]
        total = sum(counts.values())
        return counts.get(lexeme, 0.0) / total if total > 0 else 0.0


def trace(
    texts: Sequence[EvaluationText],
    profile: GestureProfile,
    analyzer: Analyzer,
    *,
    mode: Literal["paper", "pooled"],
    seeds: int,
) -> LexemeTrace:
    """The lexeme counts of every stage for `profile` over `texts` and seeds 0..seeds-1."""
    options = GenerationOptions(selection="sample", tag_lexemes=mode)
    pooled = pooled_tag_lexemes(profile) if mode == "pooled" else None
    stages: dict[str, Counter[str]] = {s: Counter() for s in STAGES}
    model: dict[str, float] = {}
    for text in texts:
        for seed in range(seeds):
            t = plan(text.speech, profile, analyzer, seed=seed, options=options)
            if seed == 0:
                tags = t.graph.of(ArcKind.TAG)
                for rheme in t.graph.of(ArcKind.RHEME):
                    for tag in arcs_inside(tags, rheme):
                        row = (
                            profile.lexeme_given_tag.get(tag.label, {})
                            if pooled is None
                            else pooled.row(tag.label)
                        )
                        for lexeme, p in row.items():
                            model[lexeme] = model.get(lexeme, 0.0) + seeds * p
            stages["created"].update(c.lexeme for c in t.candidates if c.sync != "focus")
            stages["selected"].update(f.lexeme for f in t.selected)
            stages["planned"].update(g.frame.lexeme for u in t.units for g in u.gestures)
    return LexemeTrace(
        speaker=profile.speaker,
        mode=mode,
        profile=profile.lexeme_frequency,
        stages={"model": model, **{k: dict(v) for k, v in stages.items() if k != "model"}},
        prior_strength=None if pooled is None else pooled.prior_strength,
    )


def render_trace(traces: Sequence[LexemeTrace], movers: int = 6) -> str:
    """TV per stage and the shares (%) of the lexemes that move most, profile -> planned."""
    lines = []
    for t in traces:
        kappa = "" if t.prior_strength is None else f" (κ {t.prior_strength:.1f})"
        lines.append(
            f"{t.speaker} tag_lexemes={t.mode}{kappa}: TV to profile "
            + ", ".join(f"{s} {t.tv(s):.2f}" for s in STAGES)
        )
        moved = sorted(
            set(t.profile) | set(t.stages["planned"]),
            key=lambda lex: -abs(t.share("planned", lex) - t.profile.get(lex, 0.0)),
        )[:movers]
        for lexeme in moved:
            cells = " -> ".join(f"{100 * t.share(s, lexeme):4.1f}" for s in STAGES)
            lines.append(
                f"    {lexeme:<18} profile {100 * t.profile.get(lexeme, 0.0):4.1f} | {cells}"
            )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.evaluation.lexeme_mix")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--speech-dir", type=Path, default=SPEECH_DIRECTORY)
    parser.add_argument("--speakers", default="jl,mr")
    parser.add_argument("--split", choices=("alternate", "contiguous"), default="alternate")
    args = parser.parse_args(argv)
    from gesture_tools.evaluation.study import split_speakers
    from nova.speech import SpeechAnalyzer

    analyzer = SpeechAnalyzer.load()
    texts = load_texts(args.speech_dir)
    splits = split_speakers(tuple(args.speakers.split(",")), analyzer, rule=args.split)
    traces = [
        trace(texts, s.profile, analyzer, mode=mode, seeds=args.seeds)
        for s in splits
        for mode in MODES
    ]
    print("stages: " + " -> ".join(STAGES) + " (shares in %)")
    print(render_trace(traces))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
