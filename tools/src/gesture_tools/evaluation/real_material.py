"""The real speakers under the study's protocol: a ceiling, not a result of the generator.

The observers of the study (`study.script_study`, `motion_study`) learn each speaker from the
re-creations of the held-out segments only. The build segments are real material of the same
speakers that no observer saw. Re-created the same way (`nova.recreation.recreate` with the
build-part profile, one script per build segment from its first unit's start to its last unit's
end, the held-out windows' rule) and realized the same way (kinematic core, default character,
cut by the study's rule), they show what the unchanged observers give on the speakers' own
material: what a generator that re-created each speaker perfectly could reach under this
protocol.

* Test 1: every build script (or clip) alone.
* Test 2: every jl build segment beside every mr build segment (all pairs of two speakers'
  segments; a tie counts half). The pairs share segments, so their interval resamples the
  segments of each speaker (rows and columns of the pair table) with the study's bootstrap
  settings, not the pairs.

Like the held-out clips, a build clip shows only the gestures the animator models
(`animatable_part`); the gestures left out are counted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import animatable_part
from gesture_tools.evaluation.bootstrap import (
    BOOTSTRAP_SEED,
    CONFIDENCE,
    RESAMPLES,
    bootstrap_interval,
)
from gesture_tools.evaluation.clip_cut import ClipCut
from gesture_tools.evaluation.corpus_split import CorpusSplit
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.motion_features import MotionFrame
from gesture_tools.evaluation.motion_observer import learn_observers
from gesture_tools.evaluation.motion_study import clip_features, gestures_left_out
from gesture_tools.evaluation.recognizability import (
    LabelledScript,
    Observed,
    Recognizability,
    StyleScorer,
    pair_score,
    single_score,
)
from gesture_tools.evaluation.study import SpeakerSplit, script_observers
from gesture_tools.evaluation.style_model import ScriptFeatures
from nova.recreation import recreate

F = TypeVar("F", bound=Observed)


@dataclass(frozen=True)
class CeilingFigures:
    """One observer's Test 1 / Test 2 on the build-part material, with intervals and counts."""

    observer: str
    recognition: Recognizability
    single_interval: tuple[float, float]
    pair_interval: tuple[float, float]
    tested: Mapping[str, int]
    """Speaker -> build scripts (or clips) judged."""


@dataclass(frozen=True)
class RealMaterial:
    """Both observers on every speaker's build-part re-creations."""

    segments: Mapping[str, int]
    """Speaker -> build segments re-created (one script each)."""
    scripts: CeilingFigures
    motion: CeilingFigures | None
    """None when no clips were asked for."""
    gestures_left_out: Mapping[str, int]
    """Speaker -> build gestures of lexemes the animator does not model (not in the clips)."""
    fps: int
    cut: ClipCut
    frame: MotionFrame = "body"
    """The frame the clips' wrists are measured in (`motion_features`)."""


def build_windows_s(corpus: AnnotatedCorpus, split: CorpusSplit) -> tuple[tuple[float, float], ...]:
    """[start, end) in corpus time of each build segment's script: its first g-unit's start to
    its last one's end (the rule of `held_out_windows_s`); segments without a unit are skipped."""
    units = sorted(corpus.units, key=lambda u: u.start)
    out = []
    for a, b in split.build_spans_s:
        inside = [u for u in units if a <= u.start and u.end <= b]
        if inside:
            out.append((inside[0].start, inside[-1].end))
    return tuple(out)


def build_recreations(s: SpeakerSplit) -> tuple[GestureScript, ...]:
    """One re-created script per build segment of `s` (the held-out part's code and profile).

    Raises EvaluationError if a build window overlaps a held-out one (it would not be unseen)."""
    windows = build_windows_s(s.corpus, s.split)
    for a, b in windows:
        for c, d in s.split.held_out_windows_s:
            if a < d and c < b:
                raise EvaluationError(
                    f"{s.speaker}: build window {a:.2f}-{b:.2f} s overlaps the held-out window "
                    f"{c:.2f}-{d:.2f} s; the ceiling is measured on unseen build segments only"
                )
    return tuple(
        recreate(s.corpus, start_s=a, end_s=b, speaker_profile=s.profile) for a, b in windows
    )


def all_pairs_recognizability(
    tested: Mapping[str, Sequence[F]], models: Mapping[str, StyleScorer[F]]
) -> tuple[Recognizability, tuple[float, float], tuple[float, float]]:
    """Test 1 on every item of `tested` (speaker -> features), Test 2 on every pair of one item of
    each of two speakers, with their 95 % intervals (Test 2's resamples items, module
    docstring). Needs exactly two speakers, each with at least one item."""
    speakers = sorted(models)
    if len(speakers) != 2 or sorted(tested) != speakers or any(not tested[s] for s in speakers):
        raise EvaluationError(
            f"the ceiling needs two speakers with material each; got {dict(tested.items())!r:.80}"
        )
    first, second = speakers
    labelled = {
        s: [LabelledScript(s, f"{s}#{k}", f) for k, f in enumerate(tested[s])] for s in speakers
    }
    singles = {s: [single_score(x, models) for x in labelled[s]] for s in speakers}
    table = np.array(
        [[pair_score(a, b, models) for b in labelled[second]] for a in labelled[first]],
        dtype=np.float64,
    )
    every = [v for s in speakers for v in singles[s]]
    result = Recognizability(
        single_accuracy=sum(every) / len(every),
        single_by_speaker={s: sum(v) / len(v) for s, v in singles.items()},
        single_count=len(every),
        pair_accuracy=float(table.mean()),
        pair_count=int(table.size),
        empty_scripts=sum(1 for s in speakers for f in tested[s] if f.gesture_count == 0),
        single_scores=tuple(every),
        pair_scores=tuple(float(v) for v in table.ravel()),
    )
    return result, bootstrap_interval(every), pair_table_interval(table)


def pair_table_interval(
    table: np.ndarray, *, seed: int = BOOTSTRAP_SEED, resamples: int = RESAMPLES
) -> tuple[float, float]:
    """(low, high) of the CONFIDENCE percentile interval of the mean of `table` (n_a, n_b) of
    pair scores, resampling its rows and its columns (each speaker's items) independently."""
    values = np.asarray(table, dtype=np.float64)
    if values.size == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    rows = rng.integers(0, values.shape[0], size=(resamples, values.shape[0]))
    columns = rng.integers(0, values.shape[1], size=(resamples, values.shape[1]))
    means = np.array([values[np.ix_(r, c)].mean() for r, c in zip(rows, columns, strict=True)])
    tail = 100.0 * (1.0 - CONFIDENCE) / 2.0
    low, high = np.percentile(means, [tail, 100.0 - tail])
    return float(low), float(high)


def _figures(
    observer: str, tested: Mapping[str, Sequence[F]], models: Mapping[str, StyleScorer[F]]
) -> CeilingFigures:
    result, single, pair = all_pairs_recognizability(tested, models)
    return CeilingFigures(observer, result, single, pair, {s: len(v) for s, v in tested.items()})


def real_material(
    splits: Sequence[SpeakerSplit],
    fps: int,
    cut: ClipCut,
    motion: bool = True,
    frame: MotionFrame = "body",
) -> RealMaterial:
    """Both observers, learned from the held-out part as in the study, on the build part."""
    built = {s.speaker: build_recreations(s) for s in splits}
    scripts = _figures(
        "scripts",
        {k: [ScriptFeatures.of(x) for x in v] for k, v in built.items()},
        script_observers(splits),
    )
    shown = {
        k: [p for p in (animatable_part(x) for x in v) if p is not None] for k, v in built.items()
    }
    motion_figures = None
    if motion:
        held_out = {
            s.speaker: [p for p in (animatable_part(x) for x in s.held_out) if p is not None]
            for s in splits
        }
        motion_models = learn_observers(
            {k: [clip_features(x, fps, cut, frame) for x in v] for k, v in held_out.items()}
        )
        motion_figures = _figures(
            "motion",
            {k: [clip_features(x, fps, cut, frame) for x in v] for k, v in shown.items()},
            motion_models,
        )
    return RealMaterial(
        segments={k: len(v) for k, v in built.items()},
        scripts=scripts,
        motion=motion_figures,
        gestures_left_out=gestures_left_out(built, shown),
        fps=fps,
        cut=cut,
        frame=frame,
    )
