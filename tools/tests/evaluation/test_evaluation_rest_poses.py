"""A planted difference in rest poses reaches the scripts and the motion (issue 15, rest poses).

Two copies of a profile whose corpora differ only in which rest pose each unit retracted to
(the same gaps, so the same §5.2.4 thresholds): one speaker mostly clasps, the other mostly lets
the hands hang at the sides. With `rest_poses="matched"` the generated scripts take each
speaker's mix, and the rendered clips (the animator's kinematic core, read as the motion
observer reads them) show the hands together at rest for the one and apart for the other. The
paper's rule, which reads only the thresholds, gives both speakers the same poses. With
`rest_poses="matched_time"` the share of rest *time* in each pose is the corpus's
(`fidelity`'s rest-time figure), where unit shares put most of the time in the pockets.
"""

from __future__ import annotations

import functools
import itertools
from collections import Counter
from typing import Literal

import pytest

from gesture_schemas.enums import RestPose
from gesture_schemas.profile import GestureProfile, RetractionSample
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.fidelity import fidelity
from gesture_tools.evaluation.motion_features import MOTION_FEATURES
from gesture_tools.evaluation.motion_study import clip_features
from gesture_tools.evaluation.style_model import ScriptFeatures
from gesture_tools.synthetic.speech import bench_speech
from nova.pipeline import generate_script
from nova.planner.options import GenerationOptions
from nova.profile.shipped import shipped_profiles
from nova.speech import SpeechAnalyzer

Rule = Literal["paper", "matched", "matched_time"]
FPS = 15
SEEDS = range(4)
CLASPER = {RestPose.CLASPED: 7, RestPose.AT_SIDE: 2, RestPose.IN_POCKETS: 1}
HANGER = {RestPose.CLASPED: 1, RestPose.AT_SIDE: 7, RestPose.IN_POCKETS: 2}
"""Pose counts per 10 corpus units of the two planted speakers."""


@functools.cache
def _analyzer() -> SpeechAnalyzer:
    return SpeechAnalyzer.load()


@functools.cache
def _profile(name: str) -> GestureProfile:
    base = shipped_profiles()["jl"]
    counts = CLASPER if name == "clasper" else HANGER
    cycle = itertools.cycle([pose for pose, n in counts.items() for _ in range(n)])
    retractions = tuple(
        RetractionSample(pose=next(cycle), gap_to_next_unit=r.gap_to_next_unit)
        for r in base.retractions
    )
    return base.model_copy(update={"retractions": retractions})


@functools.cache
def _script(name: str, seed: int, rule: Rule) -> GestureScript:
    options = GenerationOptions(selection="sample", rest_poses=rule)
    return generate_script(bench_speech(), _profile(name), _analyzer(), seed=seed, options=options)


def _poses(name: str, rule: Rule) -> list[RestPose]:
    return [u.retraction.pose for seed in SEEDS for u in _script(name, seed, rule).units]


def _shares(poses: list[RestPose]) -> dict[RestPose, float]:
    counts = Counter(poses)
    return {pose: counts[pose] / len(poses) for pose in RestPose}


def _tv(p: dict[RestPose, float], q: dict[RestPose, float]) -> float:
    return 0.5 * sum(abs(p[k] - q[k]) for k in RestPose)


@pytest.mark.parametrize("name", ["clasper", "hanger"])
def test_matched_rest_poses_take_the_speakers_corpus_mix(name: str) -> None:
    generated = _shares(_poses(name, "matched"))
    own = _shares([r.pose for r in _profile(name).retractions])
    other_name = "hanger" if name == "clasper" else "clasper"
    other = _shares([r.pose for r in _profile(other_name).retractions])
    assert _tv(generated, own) <= 0.15
    assert _tv(generated, other) > 0.4


def test_the_papers_rule_reads_the_gaps_only() -> None:
    assert _poses("clasper", "paper") == _poses("hanger", "paper")


def test_the_rendered_rest_shows_the_clasper_with_the_hands_together() -> None:
    # Both speakers get the same gestures (same seed, one rng draw each); only the poses
    # differ. Rest frames are time: the longest gaps weigh most and take the farther poses
    # for both, so "together" and the mean rest width tell them apart, "apart" hardly.
    together = MOTION_FEATURES.index("rest_together_share")
    width = MOTION_FEATURES.index("rest_width_m")

    def mean(name: str, k: int) -> float:
        return sum(clip_features(_script(name, s, "matched"), FPS).values[k] for s in (0, 1)) / 2

    assert mean("clasper", together) > mean("hanger", together) + 0.1
    assert mean("clasper", width) < mean("hanger", width) - 0.03


def _rest_time_tv(name: str, rule: Rule) -> float:
    scripts = [_script(name, seed, rule) for seed in SEEDS]
    figures = fidelity(
        [ScriptFeatures.of(s) for s in scripts], [s.duration for s in scripts], _profile(name)
    )
    assert figures.rest_time_tv is not None
    return figures.rest_time_tv


@pytest.mark.parametrize("name", ["clasper", "hanger"])
def test_time_matched_rest_poses_take_the_speakers_share_of_rest_time(name: str) -> None:
    assert _rest_time_tv(name, "matched_time") <= 0.15
    assert _rest_time_tv(name, "matched_time") < _rest_time_tv(name, "matched")
