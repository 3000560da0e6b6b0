"""NOVA-planned scripts for the novel evaluation texts, committed as the animator's fixtures.

The animator's tests and `python -m gesture_tools.sim.report` measure the dynamic mode on scripts
NOVA plans for text it was not built from (the evaluation texts, `tests/data/evaluation`), but
the animator never imports NOVA. This command plans them with NOVA's core, as `make eval` does
for its timing part (selection "sample", per text and speaker the lowest seed whose script uses
only animated lexemes), and writes one GestureScript JSON per text and speaker:

    uv run --frozen python -m gesture_tools.sim.nova_scripts

(from the repository root). `tests/test_nova_scripts_for_animator.py` re-plans some of them and
compares it with the committed file, so the fixtures cannot drift from what NOVA plans.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Final

from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech

ROOT: Final = Path(".")
"""The repository root: run from there, as the other tools are."""
SPEECH_DIR: Final = ROOT / "tests" / "data" / "evaluation" / "speech"
OUTPUT_DIR: Final = ROOT / "services" / "animator" / "tests" / "data" / "nova_scripts"
SPEAKERS: Final = ("jl", "mr")
MAX_SEED: Final = 50


def _animatable(script: GestureScript) -> bool:
    animated = frozenset(lexeme_registry().animated_names())
    return all(g.lexeme in animated for g in script.gestures())


def planned_scripts(
    names: Sequence[str] | None = None, speech_dir: Path = SPEECH_DIR
) -> Iterator[tuple[str, GestureScript]]:
    """(file name, script) for every evaluation text in `speech_dir` (or those in `names`) and
    speaker."""
    from nova.pipeline import generate_script
    from nova.planner.options import GenerationOptions
    from nova.profile.shipped import shipped_profiles
    from nova.speech import SpeechAnalyzer

    profiles = shipped_profiles()
    analyzer = SpeechAnalyzer.load()
    options = GenerationOptions(selection="sample")
    for path in sorted(speech_dir.glob("*.json")):
        speech = TaggedSpeech.model_validate_json(path.read_text("utf-8"))
        for speaker in SPEAKERS:
            name = f"{path.stem}.{speaker}.json"
            if names is not None and name not in names:
                continue
            for seed in range(MAX_SEED):
                script = generate_script(
                    speech, profiles[speaker], analyzer, seed=seed, options=options
                )
                if _animatable(script):
                    yield name, script
                    break
            else:
                raise RuntimeError(f"{name}: no animatable script in seeds 0..{MAX_SEED - 1}")


def script_json(script: GestureScript) -> str:
    return json.dumps(script.model_dump(mode="json", exclude_none=True), indent=1) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.sim.nova_scripts")
    parser.add_argument("--output", type=Path, default=OUTPUT_DIR)
    args = parser.parse_args(argv)
    args.output.mkdir(parents=True, exist_ok=True)
    for name, script in planned_scripts():
        (args.output / name).write_text(script_json(script), encoding="utf-8")
        print(f"wrote {args.output / name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
