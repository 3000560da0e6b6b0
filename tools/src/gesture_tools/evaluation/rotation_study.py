"""The ceiling and the study over the rotations of the alternate split, pooled.

`make eval` measures one split (rotation 0). Here every rotation r of `corpus_split`'s
alternate pattern (segment k built when ALTERNATE_PATTERN[(k - r) % 5]) is one split, handled
exactly as `make eval` handles rotation 0 (`study.split_speakers` with the main run's options:
build-part profile, θ_unit fitted on it, held-out re-creations):

* real material (`real_material`): each build segment of the rotation re-created and animated
  as `real_material` does, judged by that rotation's observers (learned from its held-out
  segments only);
* generated (`run`): the main run's scripts of text set A from the rotation's profiles, `seeds`
  per text and speaker, judged by the same observers; the motion observer on the clips of the
  first `motion_seeds` animatable seeds (as `make eval`).

Every rotation is printed as the single-split study prints it, and the judgements are pooled
(`rotation_pool`): real material with intervals that resample each speaker's segments, generated
scripts with intervals that resample texts×seeds. The command is `rotations`; it is not part of
`make eval`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import animatable_part, is_animatable
from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.clip_cut import ClipCut
from gesture_tools.evaluation.corpus_split import ROTATIONS, segment_spans_s
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.motion_features import MotionFeatures
from gesture_tools.evaluation.motion_observer import learn_observers
from gesture_tools.evaluation.motion_study import clip_features
from gesture_tools.evaluation.real_material import (
    all_pairs_recognizability,
    build_recreations,
    build_windows_s,
)
from gesture_tools.evaluation.recognizability import (
    LabelledScript,
    Observed,
    StyleScorer,
    pair_score,
    recognizability,
    single_score,
)
from gesture_tools.evaluation.rotation_pool import (
    Judged,
    JudgedPair,
    PooledFigures,
    RotationFigures,
    pool,
)
from gesture_tools.evaluation.run import (
    EvaluationConfig,
    generate_all,
    main_run_options,
    timing_scripts,
)
from gesture_tools.evaluation.study import SpeakerSplit, script_observers, split_speakers
from gesture_tools.evaluation.style_model import ScriptFeatures
from gesture_tools.evaluation.texts import SPEECH_DIRECTORY, load_texts
from nova.speech import SpeechAnalyzer

F = TypeVar("F", bound=Observed)


@dataclass(frozen=True)
class RotationConfig:
    """What to run; the defaults are the command's."""

    rotations: tuple[int, ...] = tuple(range(ROTATIONS))
    speakers: tuple[str, ...] = ("jl", "mr")
    speech_dir: Path = SPEECH_DIRECTORY
    seeds: int = 20
    """Generated scripts per text, speaker and rotation (set A)."""
    motion: bool = True
    motion_seeds: int = 4
    """Animatable seeds per text and speaker animated for the motion observer."""
    generated: bool = True
    """Also run the generated side (else the ceiling only)."""
    evaluation: EvaluationConfig = field(default_factory=EvaluationConfig)
    """The main run's planner options, motion fps and cut (`make eval`'s defaults)."""


@dataclass(frozen=True)
class RotationSplit:
    """How one rotation split the corpora: speaker -> (build segments, held-out scripts)."""

    rotation: int
    parts: Mapping[str, tuple[int, int]]


@dataclass(frozen=True)
class RotationStudy:
    config: RotationConfig
    segments: Mapping[str, int]
    """Speaker -> segments of its corpus."""
    splits: tuple[RotationSplit, ...]
    ceiling: tuple[PooledFigures, ...]
    """Script observer, then (unless --no-motion) motion observer, on real build segments."""
    generated: tuple[PooledFigures, ...]
    texts: int
    """Set A texts of the generated side (0 when it was not run)."""


def segment_of(window_s: tuple[float, float], segments_s: Sequence[tuple[float, float]]) -> int:
    """Index of the segment holding `window_s` whole. Raises EvaluationError if none does."""
    for k, (a, b) in enumerate(segments_s):
        if a <= window_s[0] and window_s[1] <= b:
            return k
    raise EvaluationError(f"window {window_s[0]:.2f}-{window_s[1]:.2f} s is in no segment")


def build_scripts(s: SpeakerSplit) -> dict[int, GestureScript]:
    """Segment index -> re-created script of each build segment (`real_material`'s rule)."""
    segments = segment_spans_s(s.corpus)
    windows = build_windows_s(s.corpus, s.split)
    return {segment_of(w, segments): x for w, x in zip(windows, build_recreations(s), strict=True)}


def judge_segments(
    rotation: int, tested: Mapping[str, Mapping[int, F]], models: Mapping[str, StyleScorer[F]]
) -> RotationFigures:
    """Test 1 / Test 2 of `tested` (speaker -> segment index -> features), every segment of one
    speaker beside every segment of the other (`real_material.all_pairs_recognizability`), each
    judgement labelled with its segment ('jl#04': zero-padded, so that the pooled tables order
    segments as the rotation does)."""
    speakers = sorted(models)
    order = {s: sorted(tested.get(s, {})) for s in speakers}
    result, single, pair = all_pairs_recognizability(
        {s: [tested[s][k] for k in order[s]] for s in speakers}, models
    )
    keys = [(s, f"{s}#{k:02d}") for s in speakers for k in order[s]]
    singles = tuple(
        Judged(s, s, key, score) for (s, key), score in zip(keys, result.single_scores, strict=True)
    )
    first, second = speakers
    pair_keys = [
        (f"{first}#{a:02d}", f"{second}#{b:02d}") for a in order[first] for b in order[second]
    ]
    pairs = tuple(
        JudgedPair(a, b, score) for (a, b), score in zip(pair_keys, result.pair_scores, strict=True)
    )
    return RotationFigures(
        rotation, result, single, pair, {s: len(order[s]) for s in speakers}, singles, pairs
    )


def judge_trials(
    rotation: int, tested: Sequence[LabelledScript[F]], models: Mapping[str, StyleScorer[F]]
) -> RotationFigures:
    """Test 1 / Test 2 of generated items as the study judges them (`recognizability`: pairs of
    one text and seed), each judgement labelled with its text and seed."""
    result = recognizability(tested, models)
    singles = tuple(Judged(x.speaker, "", x.trial, single_score(x, models)) for x in tested)
    speakers = sorted(models)
    trials: dict[str, dict[str, LabelledScript[F]]] = {}
    for x in tested:
        trials.setdefault(x.trial, {})[x.speaker] = x
    pairs = tuple(
        JudgedPair(trial, trial, pair_score(by[first], by[second], models))
        for trial, by in trials.items()
        for i, first in enumerate(speakers)
        for second in speakers[i + 1 :]
        if first in by and second in by
    )
    return RotationFigures(
        rotation,
        result,
        bootstrap_interval(result.single_scores),
        bootstrap_interval(result.pair_scores),
        {s: sum(1 for x in tested if x.speaker == s) for s in speakers},
        singles,
        pairs,
    )


def _motion_models(
    splits: Sequence[SpeakerSplit], fps: int, cut: ClipCut
) -> dict[str, StyleScorer[MotionFeatures]]:
    """The motion observer of `real_material` / `motion_study`: learned from the clips of the
    animatable part of each held-out re-creation."""
    held_out = {
        s.speaker: [p for p in (animatable_part(x) for x in s.held_out) if p is not None]
        for s in splits
    }
    return dict(
        learn_observers({k: [clip_features(x, fps, cut) for x in v] for k, v in held_out.items()})
    )


def ceiling_rotation(
    rotation: int, splits: Sequence[SpeakerSplit], fps: int, cut: ClipCut, motion: bool
) -> list[RotationFigures]:
    """Script observer (and motion observer) on one rotation's real build segments."""
    built = {s.speaker: build_scripts(s) for s in splits}
    out = [
        judge_segments(
            rotation,
            {k: {i: ScriptFeatures.of(x) for i, x in v.items()} for k, v in built.items()},
            script_observers(splits),
        )
    ]
    if motion:
        shown = {
            k: {i: p for i, p in ((i, animatable_part(x)) for i, x in v.items()) if p is not None}
            for k, v in built.items()
        }
        out.append(
            judge_segments(
                rotation,
                {
                    k: {i: clip_features(x, fps, cut) for i, x in v.items()}
                    for k, v in shown.items()
                },
                _motion_models(splits, fps, cut),
            )
        )
    return out


def generated_rotation(
    rotation: int,
    splits: Sequence[SpeakerSplit],
    config: RotationConfig,
    analyzer: SpeechAnalyzer,
) -> list[RotationFigures]:
    """Script observer (and motion observer) on set A's scripts from one rotation's profiles."""
    evaluation = config.evaluation
    texts = load_texts(config.speech_dir)
    profiles = {s.speaker: s.profile for s in splits}
    generated = generate_all(texts, profiles, analyzer, config.seeds, main_run_options(evaluation))
    out = [
        judge_trials(
            rotation,
            [LabelledScript(g.speaker, g.trial, ScriptFeatures.of(g.script)) for g in generated],
            script_observers(splits),
        )
    ]
    if config.motion and config.motion_seeds > 0:
        chosen = [
            g for g in timing_scripts(generated, config.motion_seeds) if is_animatable(g.script)
        ]
        fps, cut = evaluation.motion_fps, evaluation.motion_cut
        out.append(
            judge_trials(
                rotation,
                [
                    LabelledScript(g.speaker, g.trial, clip_features(g.script, fps, cut))
                    for g in chosen
                ],
                _motion_models(splits, fps, cut),
            )
        )
    return out


def run_rotations(config: RotationConfig, analyzer: SpeechAnalyzer) -> RotationStudy:
    """Every rotation of `config` (module docstring), pooled."""
    if not config.rotations or len(set(config.rotations)) != len(config.rotations):
        raise EvaluationError(f"rotations must be distinct and at least one: {config.rotations}")
    if len(config.speakers) != 2:
        raise EvaluationError(f"the ceiling needs two speakers, got {config.speakers}")
    evaluation = config.evaluation
    ceiling: list[list[RotationFigures]] = []
    generated: list[list[RotationFigures]] = []
    parts, segments = [], {}
    for rotation in config.rotations:
        splits = split_speakers(
            config.speakers,
            analyzer,
            fit_options=main_run_options(evaluation),
            rule="alternate",
            theta_fit=evaluation.theta_fit,
            rotation=rotation,
        )
        segments = {s.speaker: len(segment_spans_s(s.corpus)) for s in splits}
        parts.append(
            RotationSplit(
                rotation,
                {s.speaker: (len(s.split.build_spans_s), len(s.held_out)) for s in splits},
            )
        )
        ceiling.append(
            ceiling_rotation(
                rotation, splits, evaluation.motion_fps, evaluation.motion_cut, config.motion
            )
        )
        if config.generated:
            generated.append(generated_rotation(rotation, splits, config, analyzer))
    observers = ("scripts", "motion") if config.motion else ("scripts",)
    return RotationStudy(
        config=config,
        segments=segments,
        splits=tuple(parts),
        ceiling=tuple(
            pool(o, "real", [r[k] for r in ceiling], two_way=True) for k, o in enumerate(observers)
        ),
        generated=tuple(
            pool(o, "generated", [r[k] for r in generated], two_way=False)
            for k, o in enumerate(observers)
            if generated and len(generated[0]) > k
        ),
        texts=len(load_texts(config.speech_dir)) if config.generated else 0,
    )
