"""`python -m gesture_tools.evaluation.rotations`: the ceiling and the study over the rotations
of the alternate split (`rotation_study`), printed by `rotation_report`. Not part of `make eval`.

    --rotations LIST    comma-separated rotations, 0..4 (default all five)
    --seeds N           set A scripts per text, speaker and rotation (default 20)
    --motion-seeds N    animatable seeds per text and speaker animated (default 4)
    --no-motion         the script observer only
    --no-generated      the real material (ceiling) only
    --json PATH         also write the figures as JSON
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from gesture_tools.evaluation.corpus_split import ROTATIONS
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.rotation_report import render
from gesture_tools.evaluation.rotation_study import RotationConfig, run_rotations
from gesture_tools.evaluation.texts import SPEECH_DIRECTORY
from nova.speech import SpeechAnalyzer


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m gesture_tools.evaluation.rotations",
        description="The protocol's ceiling and the study over the rotations of the split.",
    )
    parser.add_argument(
        "--rotations",
        default=",".join(str(r) for r in range(ROTATIONS)),
        help=f"comma-separated rotations of the alternate split, 0..{ROTATIONS - 1}",
    )
    parser.add_argument("--speakers", default="jl,mr", help="two comma-separated profile ids")
    parser.add_argument("--speech-dir", type=Path, default=SPEECH_DIRECTORY)
    parser.add_argument("--seeds", type=int, default=20, help="scripts per text and speaker")
    parser.add_argument("--motion-seeds", type=int, default=4)
    parser.add_argument("--no-motion", action="store_true", help="script observer only")
    parser.add_argument("--no-generated", action="store_true", help="the ceiling only")
    parser.add_argument("--json", type=Path, default=None, help="write the figures here too")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        try:
            rotations = tuple(int(r) for r in args.rotations.split(",") if r)
        except ValueError as error:
            raise EvaluationError(
                f"--rotations takes comma-separated integers 0..{ROTATIONS - 1}: {error}"
            ) from error
        outside = [r for r in rotations if not 0 <= r < ROTATIONS]
        if outside or not rotations:
            raise EvaluationError(
                f"--rotations takes rotations 0..{ROTATIONS - 1} of the alternate split, "
                f"got {args.rotations!r}"
            )
        if args.seeds < 1 or args.motion_seeds < 0:
            raise EvaluationError("--seeds must be >= 1 and --motion-seeds >= 0")
        config = RotationConfig(
            rotations=rotations,
            speakers=tuple(s for s in args.speakers.split(",") if s),
            speech_dir=args.speech_dir,
            seeds=args.seeds,
            motion=not args.no_motion,
            motion_seeds=args.motion_seeds,
            generated=not args.no_generated,
        )
        study = run_rotations(config, SpeechAnalyzer.load())
    except EvaluationError as error:
        print(f"gesture_tools.evaluation.rotations: error: {error}", file=sys.stderr)
        return 2
    print(render(study))
    if args.json is not None:
        args.json.write_text(json.dumps(dataclasses.asdict(study), indent=2, default=str) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
