"""§7.1's study by the motion observer: clips of held-out re-creations in, novel text out.

Each script is realized by the animator's kinematic core in this process
(`animator.planning.realize_kinematic`, the code behind `POST /v1/clips` with mode kinematic; no
face, default character, `MOTION_FPS` frames per second) and only the clip's world joint
positions reach the observer (`motion_features`, `motion_observer`). The observer learns each
speaker from the clips of its held-out re-created scripts and names the speaker of clips of
novel-text scripts: Test 1 and Test 2 as for the script observer, with bootstrap intervals. A
script the animator cannot realize (a lexeme it does not model) is left out and counted.

Every clip, held out and generated alike, is cut by one rule (`clip_cut`; the study's `cut`,
"units" by default). Each clip is realized once and measured under every rule of `CLIP_CUTS`,
so the study also prints its figures under the other rule, beside it, with the rest share of
both kinds of clip under each; and what each motion feature gives (`observer_terms`).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from animator.character.character import Character, load_character
from animator.planning.realize import realize_kinematic
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import animatable_part, is_animatable
from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.clip_cut import CLIP_CUTS, ClipCut, clip_span_s, cut_frames
from gesture_tools.evaluation.motion_features import (
    MOTION_FEATURES,
    MotionFeatures,
    MotionFrame,
    motion_features,
)
from gesture_tools.evaluation.motion_observer import learn_observers
from gesture_tools.evaluation.observer_terms import TermSignal, motion_term_signals
from gesture_tools.evaluation.recognizability import LabelledScript, recognizability
from gesture_tools.evaluation.study import StudyFigures

CHARACTER = "default"
"""Every clip uses the default character, so that speakers differ only in their motion."""


@functools.cache
def _character() -> Character:
    return load_character(CHARACTER)


def clip_features(
    script: GestureScript, fps: int, cut: ClipCut = "script", frame: MotionFrame = "body"
) -> MotionFeatures:
    """The motion features of the kinematic clip of `script` at `fps` (animator core, seed 0),
    cut by `cut`, the wrists measured in `frame` (`motion_features`)."""
    return clip_features_by_cut(script, fps, (cut,), frame)[cut]


def clip_features_by_cut(
    script: GestureScript,
    fps: int,
    cuts: Sequence[ClipCut] = CLIP_CUTS,
    frame: MotionFrame = "body",
) -> dict[ClipCut, MotionFeatures]:
    """Cut -> the features of the clip of `script` cut by it (realized once), in `frame`."""
    character = _character()
    motion = realize_kinematic(script, character, fps=fps, seed=0, face=False)
    positions_w = motion.world_positions()
    names = motion.skeleton.joint_names
    return {
        cut: motion_features(
            cut_frames(positions_w, fps, clip_span_s(script, cut)), names, fps, frame
        )
        for cut in cuts
    }


REST_SHARE = MOTION_FEATURES.index("rest_share")


@dataclass(frozen=True)
class MotionStudy:
    """The motion observer's tests and what it saw."""

    figures: StudyFigures
    tested_clips: int
    training_gestures_left_out: Mapping[str, int]
    """Speaker -> held-out gestures of lexemes the animator does not model (not shown)."""
    fps: int
    cut: ClipCut = "units"
    """The rule every clip of this study is cut by (`clip_cut`)."""
    frame: MotionFrame = "body"
    """The frame every clip's wrists are measured in (`motion_features`)."""
    by_cut: Mapping[str, StudyFigures] = dataclasses.field(default_factory=dict)
    """Cut -> the same study with every clip cut by that rule (`CLIP_CUTS`)."""
    rest_share: Mapping[str, Mapping[str, tuple[float, float]]] = dataclasses.field(
        default_factory=dict
    )
    """Cut -> speaker -> mean rest share of its (held-out, generated) clips."""
    held_out_scripts: Mapping[str, int] = dataclasses.field(default_factory=dict)
    """Speaker -> held-out re-created scripts (one per held-out segment) before the filter."""
    terms: tuple[TermSignal, ...] = ()
    """Each motion feature on its own (`observer_terms`), under `cut`."""
    feature_means: Mapping[str, tuple[tuple[float, ...], tuple[float, ...]]] = dataclasses.field(
        default_factory=dict
    )
    """Speaker -> (held-out, generated) clip means of each feature under `cut`, in
    `MOTION_FEATURES` order."""


def motion_study(
    held_out: Mapping[str, Sequence[GestureScript]],
    tested: Sequence[tuple[str, str, GestureScript]],
    fps: int,
    cut: ClipCut = "units",
    frame: MotionFrame = "body",
) -> MotionStudy:
    """Learn from `held_out` (speaker -> re-created scripts), judge `tested` (speaker, trial,
    script) clips, every clip cut by `cut` (and, beside it, by every rule of `CLIP_CUTS`); only
    animatable scripts are realized."""
    shown = {
        speaker: [p for p in (animatable_part(s) for s in scripts) if p is not None]
        for speaker, scripts in held_out.items()
    }
    training = {
        speaker: [clip_features_by_cut(s, fps, frame=frame) for s in v]
        for speaker, v in shown.items()
    }
    tested_features = [
        (speaker, trial, clip_features_by_cut(script, fps, frame=frame))
        for speaker, trial, script in tested
        if is_animatable(script)
    ]
    by_cut: dict[str, StudyFigures] = {}
    rest_share: dict[str, dict[str, tuple[float, float]]] = {}
    terms: tuple[TermSignal, ...] = ()
    means: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {}
    for c in CLIP_CUTS:
        learned = {s: [f[c] for f in v] for s, v in training.items()}
        observers = learn_observers(learned)
        labelled = [LabelledScript(s, trial, f[c]) for s, trial, f in tested_features]
        result = recognizability(labelled, observers)
        by_cut[c] = StudyFigures(
            observer="motion",
            recognition=result,
            single_interval=bootstrap_interval(result.single_scores),
            pair_interval=bootstrap_interval(result.pair_scores),
            training_scripts={s: len(v) for s, v in learned.items()},
        )
        rest_share[c] = {
            s: (
                _mean_rest(learned[s]),
                _mean_rest([x.features for x in labelled if x.speaker == s]),
            )
            for s in learned
        }
        if c == cut:
            if len(observers) == 2:
                terms = motion_term_signals(observers, labelled)
            means = {
                s: (_means(learned[s]), _means([x.features for x in labelled if x.speaker == s]))
                for s in learned
            }
    return MotionStudy(
        figures=by_cut[cut],
        tested_clips=len(tested_features),
        training_gestures_left_out=gestures_left_out(held_out, shown),
        fps=fps,
        cut=cut,
        frame=frame,
        by_cut=by_cut,
        rest_share=rest_share,
        held_out_scripts={s: len(v) for s, v in held_out.items()},
        terms=terms,
        feature_means=means,
    )


def gestures_left_out(
    scripts: Mapping[str, Sequence[GestureScript]], shown: Mapping[str, Sequence[GestureScript]]
) -> dict[str, int]:
    """Per speaker: the gestures of `scripts` that its animated parts `shown` leave out (lexemes
    the animator does not model)."""
    return {
        s: sum(len(x.gestures()) for x in v) - sum(len(x.gestures()) for x in shown[s])
        for s, v in scripts.items()
    }


def _means(clips: Sequence[MotionFeatures]) -> tuple[float, ...]:
    """Per feature, the mean over `clips` (NaN for none)."""
    if not clips:
        return tuple(float("nan") for _ in MOTION_FEATURES)
    return tuple(float(v) for v in np.mean([c.as_array() for c in clips], axis=0))


def _mean_rest(clips: Sequence[MotionFeatures]) -> float:
    return sum(c.values[REST_SHARE] for c in clips) / len(clips) if clips else float("nan")
