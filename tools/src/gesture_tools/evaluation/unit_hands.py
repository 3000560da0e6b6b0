"""Where two-hand frames and the unit rhythm come from: held-out re-creations against scripts.

    python -m gesture_tools.evaluation.unit_hands [--seeds N] [--hands MODE] [--theta-unit-s S]

For each speaker (build-part profile and θ_unit fitted as `make eval` does, `study`), over the
evaluation texts, the re-created scripts of the build part (one per build segment), those of
the held-out part and the first `--seeds` seeds' scripts of every text are compared per g-unit
(only their animatable part, as the motion observer sees them):

    kept          share of consecutive gestures inside a unit with the same hand(s)
    both sides    share of units in which both hands gesture (a 2H gesture, or LH and RH)
    2H            share of 2H gestures
    units/min     units per minute over the clip span (first unit start to last unit end)
    unit s        mean unit length (its start to its retraction's end), s
    exc/unit      movement excursions (rest -> active, `motion_features`) inside a unit's span
    both_share    the motion feature: share of active frames with both wrists active

The motion columns come from the animator's kinematic clips (`motion_study.clip_features`), 15
fps, cut by 'units'. A diagnosis, not part of `make eval`.
"""

from __future__ import annotations

import argparse
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animator.planning.realize import realize_kinematic
from animator.planning.timing import RETRACTION_S
from gesture_schemas.enums import Handedness
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import animatable_part
from gesture_tools.evaluation.motion_features import (
    MOTION_FEATURES,
    active_wrists,
    wrists_from_hips,
)
from gesture_tools.evaluation.motion_study import _character, clip_features
from gesture_tools.evaluation.texts import SPEECH_DIRECTORY

FPS = 15
BOTH_SHARE = MOTION_FEATURES.index("both_share")


@dataclass(frozen=True)
class UnitHands:
    """One group of scripts' figures (module docstring)."""

    scripts: int
    units: int
    kept: float
    both_sides: float
    two_handed: float
    units_per_min: float
    unit_s: float
    excursions_per_unit: float
    both_share: float


def _sides(h: Handedness) -> set[str]:
    return {"L", "R"} if h is Handedness.BOTH else ({"L"} if h is Handedness.LH else {"R"})


def _excursions_in_units(script: GestureScript) -> list[int]:
    """Per unit, rest -> active transitions of the wrists inside its span (kinematic clip)."""
    motion = realize_kinematic(script, _character(), fps=FPS, seed=0, face=False)
    wrists, scale = wrists_from_hips(motion.world_positions(), motion.skeleton.joint_names)
    active = active_wrists(wrists, scale)  # (T, 2), in the observer's default (body) frame
    any_active = np.any(active, axis=1)
    out = []
    for unit in script.units:
        a = int(unit.start * FPS)
        b = min(int((unit.retraction.start + RETRACTION_S) * FPS), len(any_active) - 1)
        span = any_active[a : b + 1]
        out.append(int(np.sum(span[1:] & ~span[:-1])) + int(span[0]) if len(span) else 0)
    return out


def unit_hands(scripts: Sequence[GestureScript]) -> UnitHands:
    """The figures of `scripts` (their animatable parts; module docstring)."""
    shown = [p for p in (animatable_part(s) for s in scripts) if p is not None and p.units]
    kept = pairs = both = two = gestures = units = 0
    span_s = 0.0
    lengths: list[float] = []
    excursions: list[int] = []
    both_shares: list[float] = []
    for script in shown:
        ends = [u.retraction.start + RETRACTION_S for u in script.units]
        span_s += max(ends) - min(u.start for u in script.units)
        for unit, end in zip(script.units, ends, strict=True):
            hands = [g.handedness for g in unit.gestures]
            units += 1
            gestures += len(hands)
            two += sum(h is Handedness.BOTH for h in hands)
            both += set().union(*(_sides(h) for h in hands)) == {"L", "R"}
            pairs += len(hands) - 1
            kept += sum(a == b for a, b in itertools.pairwise(hands))
            lengths.append(end - unit.start)
        excursions += _excursions_in_units(script)
        both_shares.append(clip_features(script, FPS, "units").values[BOTH_SHARE])
    return UnitHands(
        scripts=len(shown),
        units=units,
        kept=kept / pairs if pairs else float("nan"),
        both_sides=both / units if units else float("nan"),
        two_handed=two / gestures if gestures else float("nan"),
        units_per_min=60.0 * units / span_s if span_s > 0 else float("nan"),
        unit_s=float(np.mean(lengths)) if lengths else float("nan"),
        excursions_per_unit=float(np.mean(excursions)) if excursions else float("nan"),
        both_share=float(np.mean(both_shares)) if both_shares else float("nan"),
    )


def render(rows: Sequence[tuple[str, str, UnitHands]]) -> str:
    lines = [
        f"{'speaker':<8} {'scripts':<16} {'clips':>6} {'units':>6} {'kept':>6} {'both sides':>11}"
        f" {'2H':>5} {'units/min':>10} {'unit s':>7} {'exc/unit':>9} {'both_share':>11}"
    ]
    for speaker, name, r in rows:
        lines.append(
            f"{speaker:<8} {name:<16} {r.scripts:>6} {r.units:>6} {r.kept:>6.2f}"
            f" {r.both_sides:>11.2f} {r.two_handed:>5.2f} {r.units_per_min:>10.2f} {r.unit_s:>7.2f}"
            f" {r.excursions_per_unit:>9.2f} {r.both_share:>11.2f}"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.evaluation.unit_hands")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--speech-dir", type=Path, default=SPEECH_DIRECTORY)
    parser.add_argument("--hands", choices=("keep", "paper", "bayes"), default="keep")
    parser.add_argument(
        "--theta-unit-s", type=float, default=None, help="θ_unit for every speaker (else fitted)"
    )
    args = parser.parse_args(argv)
    from gesture_tools.evaluation.run import EvaluationConfig, _options, generate_all
    from gesture_tools.evaluation.study import split_speakers
    from gesture_tools.evaluation.texts import load_texts
    from nova.recreation import recreate
    from nova.speech import SpeechAnalyzer

    config = EvaluationConfig(handedness_combination=args.hands)
    options = _options(config, "pooled", "fitted", args.hands, config.rest_poses)
    analyzer = SpeechAnalyzer.load()
    splits = split_speakers(config.speakers, analyzer, fit_options=options, rule=config.split)
    texts = load_texts(args.speech_dir)
    planned = (
        options
        if args.theta_unit_s is None
        else options.model_copy(update={"theta_unit_s": args.theta_unit_s})
    )
    rows = []
    for s in splits:
        generated = generate_all(texts, {s.speaker: s.profile}, analyzer, args.seeds, planned)
        build = [
            recreate(s.corpus, start_s=a, end_s=b, speaker_profile=s.profile)
            for a, b in s.split.build_spans_s
        ]
        rows.append((s.speaker, "build part", unit_hands(build)))
        rows.append((s.speaker, "held out", unit_hands(s.held_out)))
        rows.append(
            (s.speaker, f"generated ({args.hands})", unit_hands([g.script for g in generated]))
        )
    print(render(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
