"""`python -m gesture_tools.evaluation` (what `make eval` runs): the evaluation table on stdout.

Run from the repository root (the texts are in `tests/data/evaluation`). Options:

    --seeds N           scripts per text and speaker (default 20)
    --selection MODE    'sample' (default: seeds differ) or 'map' (the paper's argmax)
    --timing-seeds N    how many of the seeds are also animated for the timing (default 1)
    --modes LIST        realization modes timed (default kinematic,dynamic)
    --animator-url URL  use a running animator instead of starting both services
    --no-timing         skip the timing part (no services needed)
    --json PATH         also write the figures as JSON
    --tag-lexemes MODE  'pooled' (default) or 'paper' P(l|s) for the main run
    --theta-unit SRC    'fitted' (default: per speaker, on the build part) or 'paper' (1.5 s)
    --theta-fit WHAT    'sizes' (default: θ fitted to the build part's unit sizes) or
                        'sizes_and_rate' (to its unit sizes and units per minute)
    --hands MODE        'keep' (default: §5.2.2's mixture with the speaker's hand keeping),
                        'paper' (§5.2.2's mixture alone) or 'bayes' handedness for the main run
    --rest-poses RULE   'matched_time' (default: thresholds at the corpus's shares of rest
                        time), 'matched' (shares of units) or 'paper' (§5.2.4's thresholds)
                        for the main run
    --motion-seeds N    seeds per text and speaker animated for the motion observer (default 4)
    --motion-fps N      frame rate of the motion observer's clips (default 15)
    --motion-cut RULE   'units' (default: every clip, held out and generated, from its first
                        unit's start to its last unit's end) or 'script' (whole scripts)
    --motion-frame F    'body' (default: the motion observer measures the wrists in a frame that
                        turns with the torso) or 'world' (world axes, as before)
    --split RULE        'alternate' (default: segments of three g-units, 3 of every 5 to the
                        build part) or 'contiguous' (the first 60 % of the words)
    --no-second-set     skip text set B (tests/data/evaluation/speech-b)
    --write-speech      regenerate both sets' speech from the .txt files and exit
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.motion_features import MOTION_FRAMES
from gesture_tools.evaluation.report import render
from gesture_tools.evaluation.run import MODES, EvaluationConfig, EvaluationResult, run
from gesture_tools.evaluation.texts import (
    SECOND_SPEECH_DIRECTORY,
    SECOND_TEXTS_DIRECTORY,
    SPEECH_DIRECTORY,
    TEXTS_DIRECTORY,
    write_speech_files,
)
from gesture_tools.launch.errors import ServicesError


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m gesture_tools.evaluation",
        description="Evaluate style recognizability, fidelity and stroke timing on novel texts.",
    )
    parser.add_argument("--speech-dir", type=Path, default=SPEECH_DIRECTORY)
    parser.add_argument("--texts-dir", type=Path, default=TEXTS_DIRECTORY)
    parser.add_argument("--speakers", default="jl,mr", help="comma-separated profile ids")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--selection", choices=("sample", "map"), default="sample")
    parser.add_argument("--timing-seeds", type=int, default=1)
    parser.add_argument("--timing-fps", type=int, default=60)
    parser.add_argument("--modes", default=",".join(MODES))
    parser.add_argument(
        "--dynamic-timing",
        choices=("lag", "paper"),
        default="lag",
        help="timing compensation of the dynamic clips (paper: §6.6's 0.12 s and shortening)",
    )
    parser.add_argument("--animator-url", default=None)
    parser.add_argument("--no-timing", action="store_true")
    parser.add_argument("--json", type=Path, default=None, help="write the figures here too")
    parser.add_argument("--second-speech-dir", type=Path, default=SECOND_SPEECH_DIRECTORY)
    parser.add_argument("--second-texts-dir", type=Path, default=SECOND_TEXTS_DIRECTORY)
    parser.add_argument("--no-second-set", action="store_true")
    parser.add_argument("--tag-lexemes", choices=("pooled", "paper"), default="pooled")
    parser.add_argument("--theta-unit", choices=("fitted", "paper"), default="fitted")
    parser.add_argument("--theta-fit", choices=("sizes", "sizes_and_rate"), default="sizes")
    parser.add_argument("--hands", choices=("keep", "paper", "bayes"), default="keep")
    parser.add_argument(
        "--rest-poses", choices=("matched_time", "matched", "paper"), default="matched_time"
    )
    parser.add_argument("--motion-seeds", type=int, default=4)
    parser.add_argument("--motion-fps", type=int, default=15)
    parser.add_argument("--motion-cut", choices=("units", "script"), default="units")
    parser.add_argument("--motion-frame", choices=MOTION_FRAMES, default="body")
    parser.add_argument("--split", choices=("alternate", "contiguous"), default="alternate")
    parser.add_argument("--write-speech", action="store_true")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.write_speech:
            for texts_dir, speech_dir in (
                (args.texts_dir, args.speech_dir),
                (args.second_texts_dir, args.second_speech_dir),
            ):
                for path in write_speech_files(texts_dir, speech_dir):
                    print(f"wrote {path}")
            return 0
        if args.seeds < 1 or args.timing_seeds < 0 or args.motion_seeds < 0:
            raise EvaluationError("--seeds must be >= 1, --timing-seeds and --motion-seeds >= 0")
        if args.motion_fps < 1:
            raise EvaluationError("--motion-fps must be >= 1")
        modes = tuple(m for m in args.modes.split(",") if m)
        unknown = [m for m in modes if m not in MODES]
        if unknown:
            raise EvaluationError(f"unknown mode(s) {unknown}; modes: {', '.join(MODES)}")
        config = EvaluationConfig(
            speech_dir=args.speech_dir,
            speakers=tuple(s for s in args.speakers.split(",") if s),
            seeds=args.seeds,
            selection=args.selection,
            timing_seeds=args.timing_seeds,
            timing_fps=args.timing_fps,
            modes=modes,
            dynamic_timing=args.dynamic_timing,
            animator_url=args.animator_url,
            tag_lexemes=args.tag_lexemes,
            theta_unit_source=args.theta_unit,
            theta_fit=args.theta_fit,
            handedness_combination=args.hands,
            rest_poses=args.rest_poses,
            second_speech_dir=None if args.no_second_set else args.second_speech_dir,
            motion_seeds=args.motion_seeds,
            motion_fps=args.motion_fps,
            motion_cut=args.motion_cut,
            motion_frame=args.motion_frame,
            split=args.split,
        )
        from nova.speech import SpeechAnalyzer

        result = run(config, SpeechAnalyzer.load(), timing=not args.no_timing)
    except (EvaluationError, ServicesError) as error:
        print(f"gesture_tools.evaluation: error: {error}", file=sys.stderr)
        return 2
    print(render(result))
    if args.json is not None:
        args.json.write_text(json.dumps(_jsonable(result), indent=2, default=str) + "\n")
    return 0


def _jsonable(result: EvaluationResult) -> dict[str, Any]:
    return {
        "config": dataclasses.asdict(result.config),
        "texts": [t.name for t in result.texts],
        "study": dataclasses.asdict(result.study),
        "split": [
            {
                "speaker": s.speaker,
                "rule": s.split.rule,
                "build_spans_s": s.split.build_spans_s,
                "held_out_windows_s": s.split.held_out_windows_s,
            }
            for s in result.splits
        ],
        "profile_likelihood_upper_bound": dataclasses.asdict(result.recognizability),
        "fidelity": [dataclasses.asdict(f) for f in result.fidelity],
        "timing": [dataclasses.asdict(t) for t in result.timing],
        "timing_unavailable": dict(result.timing_unavailable),
        "variants": [dataclasses.asdict(v) for v in result.variants],
        "motion": {k: dataclasses.asdict(m) for k, m in result.motion.items()},
        "held_out_separation": [dataclasses.asdict(p) for p in result.separation],
        "split_balance": [dataclasses.asdict(b) for b in result.balance],
        "split_balance_chance": dict(result.chance),
        "real_material_ceiling": None
        if result.real_material is None
        else dataclasses.asdict(result.real_material),
        "second_texts": [t.name for t in result.second_texts],
        "unit_formation": {
            s.speaker: None
            if s.profile.unit_formation is None
            else s.profile.unit_formation.model_dump()
            for s in result.splits
        },
    }


if __name__ == "__main__":
    raise SystemExit(main())
