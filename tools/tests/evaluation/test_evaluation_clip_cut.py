"""Held-out and generated clips are cut by one rule (`clip_cut`), so that rest the cut made is
not read as the speaker's.

Two "speakers" whose scripts are the same gestures, one with 12 s more of rest after the last
unit (as a generated script over a whole speech has, against a held-out segment that ends with
its last unit): under the rule `units` the observer cannot tell them apart (every clip a tie,
exactly 0.5), under the first round's whole-script stimulus it tells them apart by the rest
alone. The rule's span is the first unit's start to where the last retraction reaches rest.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from animator.planning.timing import RETRACTION_S
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.clip_cut import clip_span_s, cut_frames
from gesture_tools.evaluation.motion_study import motion_study
from gesture_tools.synthetic.scripts import dense_script

FPS = 10
TAIL_S = 12.0


@functools.cache
def _scripts() -> tuple[GestureScript, GestureScript]:
    short = dense_script(12.0, 2, 4)
    longer = GestureScript.model_validate(
        {**short.model_dump(), "duration": short.duration + TAIL_S}
    )
    return short, longer


def test_the_units_span_runs_from_the_first_unit_to_the_last_rest() -> None:
    short, longer = _scripts()
    start, end = clip_span_s(short, "units")
    assert start == pytest.approx(short.units[0].start)
    assert end == pytest.approx(short.units[-1].retraction.start + RETRACTION_S)
    assert clip_span_s(longer, "units") == (start, end)
    assert clip_span_s(longer, "script") == (0.0, math.inf)


def test_cut_frames_keeps_the_frames_inside_the_span() -> None:
    positions = np.arange(50, dtype=np.float64).reshape(50, 1, 1) * np.ones((1, 2, 3))
    kept = cut_frames(positions, 10.0, (1.0, 2.05))
    assert kept[:, 0, 0].tolist() == [float(k) for k in range(10, 21)]
    assert len(cut_frames(positions, 10.0, (4.9, 4.9))) == 2


def test_clips_that_differ_only_in_rest_after_the_last_unit_look_alike_under_units() -> None:
    short, longer = _scripts()
    study = motion_study(
        {"a": [short], "b": [longer]},
        [("a", "t", short), ("b", "t", longer)],
        FPS,
        cut="units",
    )
    units, script = study.by_cut["units"], study.by_cut["script"]
    assert units.recognition.single_accuracy == 0.5
    assert units.recognition.pair_accuracy == 0.5
    assert script.recognition.single_accuracy == 1.0
    assert script.recognition.pair_accuracy == 1.0
    assert study.rest_share["script"]["b"][1] > study.rest_share["units"]["b"][1]
    assert study.figures is units and study.held_out_scripts == {"a": 1, "b": 1}
    assert study.feature_means["a"] == study.feature_means["b"]
