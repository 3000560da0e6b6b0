"""Where the two-handed share moves: LH / RH / 2H traced from the annotation to the motion.

    python -m gesture_tools.evaluation.hand_mix [--seeds N] [--motion-seeds N] [--rotation K]
                                                [--no-rotations]

For each speaker (build-part profile and θ_unit fitted as `make eval` does, `study`), on the
evaluation texts (set A), the shares of LH, RH and 2H at each stage:

    annotation build     the build part's annotated phrases (what the profile counts)
    annotation held out  the held-out part's annotated phrases (midpoint in a held-out window)
    build-part scripts   the build part's re-creations (one script per segment), animatable part
    held-out scripts     the held-out part's re-creations, animatable part
    profile P̂(h)         the profile's handedness prior (Fig. 9's circles)
    profile Σπ P̂(h|l)    P̂(h|l) averaged over the profile's lexeme mix π(l) (Table II)
    animated Σπ P̂(h|l)   the same over the animated lexemes only, π renormalized: what
                         `lexemes: "animated"` leaves to creation
    dropped Σπ P̂(h|l)    the same over the lexemes it drops (n: their share of π)
    created E P̂(h|l)     P̂(h|l) averaged over the frames creation makes (§5.2.1)
    selected E P̂(h|l)    the same over the frames selection keeps (§5.2.2)
    specified <mode>     the hands §5.2.2's handedness assigns (`handedness_combination`)
    planned <mode>       the hands of the gestures unit planning places (§5.2.4)
    script <mode>        the animatable part of the written scripts (what the observers see)

and in the motion, from the animator's kinematic clips (`motion_study.clip_features`, cut by
'units'): `both_share`, the share of active frames with both wrists active, of the
build-part and held-out re-creations and of the first `--motion-seeds` seeds' generated
scripts, with the scripts' `both sides` (share of units in which both hands gesture: a 2H
gesture, or LH and RH), the script-side cause of two active wrists. The active frames are then
split by what the script does at that frame (`frame_classes`): inside a 2H gesture, inside a
one-handed gesture, or neither (between the gestures of a unit, in a retraction), each class
with its share of the active frames and the share of its frames with both wrists active, so
`both_share` ≈ Σ share × both (the classes are of whole clips, not cut by units).

The "E P̂(h|l)" rows are expectations, the rest counts. A stage whose 2H share departs from the
one before it is where the share moves. A diagnosis, not part of `make eval`.
"""

from __future__ import annotations

import argparse
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from gesture_schemas.corpus import PhraseAnnotation
from gesture_schemas.enums import Handedness
from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import animatable_part
from gesture_tools.evaluation.texts import SPEECH_DIRECTORY

HANDS: tuple[str, ...] = tuple(h.value for h in (Handedness.LH, Handedness.RH, Handedness.BOTH))
MODES = ("keep", "paper", "bayes")


@dataclass(frozen=True)
class HandShares:
    """One stage's mix of hands: shares of LH, RH, 2H (summing to 1) over `count` gestures."""

    stage: str
    shares: Mapping[str, float]
    count: float

    @property
    def two_handed(self) -> float:
        return self.shares.get(Handedness.BOTH.value, 0.0)


def of_counts(stage: str, counts: Mapping[str, float]) -> HandShares:
    """The shares of `counts` (hand -> count or expected count)."""
    total = sum(counts.get(h, 0.0) for h in HANDS)
    shares = {h: counts.get(h, 0.0) / total if total > 0 else float("nan") for h in HANDS}
    return HandShares(stage, shares, total)


def of_hands(stage: str, hands: Iterable[Handedness]) -> HandShares:
    return of_counts(stage, Counter(h.value for h in hands))


def expected(stage: str, lexemes: Iterable[str], profile: GestureProfile) -> HandShares:
    """The mean of P̂(h|l) over `lexemes` (one entry per gesture)."""
    counts: dict[str, float] = dict.fromkeys(HANDS, 0.0)
    for lexeme in lexemes:
        row = profile.handedness_given_lexeme.get(lexeme, {})
        for h in HANDS:
            counts[h] += row.get(h, 0.0)
    return of_counts(stage, counts)


def lexeme_mix(
    stage: str,
    lexeme_frequency: Mapping[str, float],
    handedness_given_lexeme: Mapping[str, Mapping[str, float]],
    allowed: frozenset[str] | None = None,
    *,
    inside: bool = True,
) -> HandShares:
    """Σ_l π(l) P̂(h|l) over a lexeme mix π (a profile's `lexeme_frequency`): only the lexemes in
    `allowed` (or, with `inside=False`, not in it), π renormalized; `count` is their share of π."""
    counts: dict[str, float] = dict.fromkeys(HANDS, 0.0)
    mass = 0.0
    for lexeme, share in lexeme_frequency.items():
        if allowed is not None and (lexeme in allowed) is not inside:
            continue
        mass += share
        row = handedness_given_lexeme.get(lexeme, {})
        for h in HANDS:
            counts[h] += share * row.get(h, 0.0)
    return replace(of_counts(stage, counts), count=mass)


def annotated(
    stage: str, phrases: Sequence[PhraseAnnotation], windows_s: Sequence[tuple[float, float]]
) -> HandShares:
    """The annotated phrases whose midpoint lies in one of `windows_s` ([start, end), s)."""
    hands = [
        p.handedness for p in phrases if any(a <= 0.5 * (p.start + p.end) < b for a, b in windows_s)
    ]
    return of_hands(stage, hands)


def script_hands(stage: str, scripts: Iterable[GestureScript]) -> HandShares:
    """The hands of the animatable parts of `scripts` (as the observers see them)."""
    parts = [animatable_part(s) for s in scripts]
    return of_hands(
        stage, (g.handedness for p in parts if p is not None for u in p.units for g in u.gestures)
    )


def both_sides(scripts: Iterable[GestureScript]) -> float:
    """Share of the animatable parts' units in which both hands gesture (2H, or LH and RH)."""
    both = units = 0
    for script in scripts:
        part = animatable_part(script)
        if part is None:
            continue
        for unit in part.units:
            hands = {g.handedness for g in unit.gestures}
            units += 1
            both += Handedness.BOTH in hands or {Handedness.LH, Handedness.RH} <= hands
    return both / units if units else float("nan")


FRAME_CLASSES = ("2H gesture", "1H gesture", "no gesture")


@dataclass(frozen=True)
class FrameClass:
    """One class of active frames: its share of all active frames and its both-active share."""

    name: str
    share: float
    both: float


def frame_classes(scripts: Sequence[GestureScript], fps: int) -> tuple[FrameClass, ...]:
    """The active frames of the kinematic clips of `scripts` (animatable parts) by class."""
    from animator.planning.realize import realize_kinematic
    from gesture_tools.evaluation.motion_features import ACTIVE_FORWARD_M, ACTIVE_HEIGHT
    from gesture_tools.evaluation.motion_study import _character

    active_n = dict.fromkeys(FRAME_CLASSES, 0)
    both_n = dict.fromkeys(FRAME_CLASSES, 0)
    for script in scripts:
        part = animatable_part(script)
        if part is None:
            continue
        motion = realize_kinematic(part, _character(), fps=fps, seed=0, face=False)
        positions_w = motion.world_positions()  # (T, J, 3)
        index = {name: k for k, name in enumerate(motion.skeleton.joint_names)}
        hips = positions_w[:, index["hips"]]
        wrists = positions_w[:, [index["leftHand"], index["rightHand"]]] - hips[:, None, :]
        scale = max(float(positions_w[0, index["leftUpperArm"], 2] - hips[0, 2]), 1e-3)
        active = ((wrists[..., 2] / scale) > ACTIVE_HEIGHT) | (wrists[..., 0] > ACTIVE_FORWARD_M)
        times_s = np.arange(len(active)) / fps
        # later classes overwrite earlier ones: a frame in a 2H gesture counts as 2H
        label = np.zeros(len(active), dtype=np.int64) + 2
        for wanted, k in ((False, 1), (True, 0)):
            for unit in part.units:
                for g in unit.gestures:
                    if (g.handedness is Handedness.BOTH) is wanted:
                        label[(times_s >= g.start) & (times_s < g.end)] = k
        any_active = active.any(axis=1)
        all_active = active.all(axis=1)
        for k, name in enumerate(FRAME_CLASSES):
            active_n[name] += int(np.sum(any_active & (label == k)))
            both_n[name] += int(np.sum(all_active & (label == k)))
    total = sum(active_n.values())
    return tuple(
        FrameClass(
            name,
            active_n[name] / total if total else float("nan"),
            both_n[name] / active_n[name] if active_n[name] else float("nan"),
        )
        for name in FRAME_CLASSES
    )


def render(speaker: str, rows: Sequence[HandShares]) -> str:
    lines = [f"{speaker}: {'stage':<24} {'n':>7} " + " ".join(f"{h:>5}" for h in HANDS)]
    for r in rows:
        cells = " ".join(f"{r.shares[h]:5.2f}" for h in HANDS)
        count = f"{r.count:7.1f}" if r.count >= 10 else f"{r.count:7.2f}"  # π shares: 2 places
        lines.append(f"{'':<{len(speaker) + 2}}{r.stage:<24} {count} {cells}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.evaluation.hand_mix")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--motion-seeds", type=int, default=2)
    parser.add_argument("--rotation", type=int, default=0)
    parser.add_argument("--speech-dir", type=Path, default=SPEECH_DIRECTORY)
    parser.add_argument(
        "--no-rotations",
        action="store_true",
        help="generate without §5.3's head and body rotations (the re-creations have none)",
    )
    args = parser.parse_args(argv)
    from gesture_tools.evaluation.motion_features import MOTION_FEATURES
    from gesture_tools.evaluation.motion_study import clip_features
    from gesture_tools.evaluation.run import EvaluationConfig, main_run_options
    from gesture_tools.evaluation.study import split_speakers
    from gesture_tools.evaluation.texts import load_texts
    from nova.planner.generate import plan
    from nova.recreation import recreate
    from nova.script import assemble_script
    from nova.speech import SpeechAnalyzer

    config = EvaluationConfig()
    options = main_run_options(config)
    analyzer = SpeechAnalyzer.load()
    splits = split_speakers(
        config.speakers, analyzer, fit_options=options, rule=config.split, rotation=args.rotation
    )
    texts = load_texts(args.speech_dir)
    animated = frozenset(lexeme_registry().animated_names())
    both_index = MOTION_FEATURES.index("both_share")
    fps = config.motion_fps

    def both_share(scripts: Sequence[GestureScript]) -> float:
        values = [
            clip_features(p, config.motion_fps, config.motion_cut).values[both_index]
            for p in (animatable_part(s) for s in scripts)
            if p is not None and p.units
        ]
        return sum(values) / len(values) if values else float("nan")

    for s in splits:
        profile = s.profile
        mix = (profile.lexeme_frequency, profile.handedness_given_lexeme)
        build = [
            recreate(s.corpus, start_s=a, end_s=b, speaker_profile=profile)
            for a, b in s.split.build_spans_s
        ]
        rows = [
            annotated("annotation build", s.corpus.phrases, s.split.build_spans_s),
            annotated("annotation held out", s.corpus.phrases, s.split.held_out_windows_s),
            script_hands("build-part scripts", build),
            script_hands("held-out scripts", s.held_out),
            of_counts("profile P̂(h)", profile.handedness),
            lexeme_mix("profile Σπ P̂(h|l)", *mix),
            lexeme_mix("animated Σπ P̂(h|l)", *mix, animated),
            lexeme_mix("dropped Σπ P̂(h|l)", *mix, animated, inside=False),
        ]
        motion: list[tuple[str, float, float, tuple[FrameClass, ...]]] = [
            ("build part", both_sides(build), both_share(build), frame_classes(build, fps)),
            (
                "held out",
                both_sides(s.held_out),
                both_share(s.held_out),
                frame_classes(s.held_out, fps),
            ),
        ]
        for mode in MODES:
            mode_options = options.model_copy(
                update={"handedness_combination": mode, "rotations": not args.no_rotations}
            )
            traces = [
                plan(t.speech, profile, analyzer, seed=seed, options=mode_options)
                for t in texts
                for seed in range(args.seeds)
            ]
            if mode == MODES[0]:
                rows.append(
                    expected(
                        "created E P̂(h|l)",
                        (c.lexeme for t in traces for c in t.candidates),
                        profile,
                    )
                )
                rows.append(
                    expected(
                        "selected E P̂(h|l)", (f.lexeme for t in traces for f in t.selected), profile
                    )
                )
            rows.append(
                of_hands(f"specified {mode}", (f.handedness for t in traces for f in t.specified))
            )
            rows.append(
                of_hands(
                    f"planned {mode}",
                    (g.frame.handedness for t in traces for u in t.units for g in u.gestures),
                )
            )
            scripts = [assemble_script(t, speaker=profile.speaker) for t in traces]
            rows.append(script_hands(f"script {mode}", scripts))
            shown = [x for k, x in enumerate(scripts) if k % args.seeds < args.motion_seeds]
            motion.append(
                (
                    f"generated {mode}",
                    both_sides(shown),
                    both_share(shown),
                    frame_classes(shown, fps),
                )
            )
        print(render(s.speaker, rows))
        pad = " " * (len(s.speaker) + 2)
        print(
            f"{pad}{'motion':<24} {'both sides':>10} {'both_share':>10}  "
            + "  ".join(f"{c + ' share/both':>24}" for c in FRAME_CLASSES)
        )
        for name, sides, share, classes in motion:
            print(
                f"{pad}{name:<24} {sides:10.2f} {share:10.2f}  "
                + "  ".join(f"{c.share:>17.2f} / {c.both:4.2f}" for c in classes)
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
