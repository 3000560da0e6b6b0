"""§7.1's study by the motion observer: clips of held-out re-creations in, novel text out.

Each script is realized by the animator's kinematic core in this process
(`animator.planning.realize_kinematic`, the code behind `POST /v1/clips` with mode kinematic; no
face, default character, `MOTION_FPS` frames per second) and only the clip's world joint
positions reach the observer (`motion_features`, `motion_observer`). The observer learns each
speaker from the clips of its held-out re-created scripts and names the speaker of clips of
novel-text scripts: Test 1 and Test 2 as for the script observer, with bootstrap intervals. A
script the animator cannot realize (a lexeme it does not model) is left out and counted.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from animator.character.character import Character, load_character
from animator.planning.realize import realize_kinematic
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import animatable_part, is_animatable
from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.motion_features import MotionFeatures, motion_features
from gesture_tools.evaluation.motion_observer import learn_observers
from gesture_tools.evaluation.recognizability import LabelledScript, recognizability
from gesture_tools.evaluation.study import StudyFigures

CHARACTER = "default"
"""Every clip uses the default character, so that speakers differ only in their motion."""


@functools.cache
def _character() -> Character:
    return load_character(CHARACTER)


def clip_features(script: GestureScript, fps: int) -> MotionFeatures:
    """The motion features of the kinematic clip of `script` at `fps` (animator core, seed 0)."""
    character = _character()
    motion = realize_kinematic(script, character, fps=fps, seed=0, face=False)
    return motion_features(motion.world_positions(), motion.skeleton.joint_names, fps)


@dataclass(frozen=True)
class MotionStudy:
    """The motion observer's tests and what it saw."""

    figures: StudyFigures
    tested_clips: int
    training_gestures_left_out: Mapping[str, int]
    """Speaker -> held-out gestures of lexemes the animator does not model (not shown)."""
    fps: int


def motion_study(
    held_out: Mapping[str, Sequence[GestureScript]],
    tested: Sequence[tuple[str, str, GestureScript]],
    fps: int,
) -> MotionStudy:
    """Learn from `held_out` (speaker -> re-created scripts), judge `tested` (speaker, trial,
    script) clips; only animatable scripts are realized."""
    shown = {
        speaker: [p for p in (animatable_part(s) for s in scripts) if p is not None]
        for speaker, scripts in held_out.items()
    }
    training = {speaker: [clip_features(s, fps) for s in v] for speaker, v in shown.items()}
    observers = learn_observers(training)
    labelled = [
        LabelledScript(speaker, trial, clip_features(script, fps))
        for speaker, trial, script in tested
        if is_animatable(script)
    ]
    result = recognizability(labelled, observers)
    return MotionStudy(
        figures=StudyFigures(
            observer="motion",
            recognition=result,
            single_interval=bootstrap_interval(result.single_scores),
            pair_interval=bootstrap_interval(result.pair_scores),
            training_scripts={s: len(v) for s, v in training.items()},
        ),
        tested_clips=len(labelled),
        training_gestures_left_out={
            s: sum(len(x.gestures()) for x in scripts) - sum(len(x.gestures()) for x in shown[s])
            for s, scripts in held_out.items()
        },
        fps=fps,
    )
