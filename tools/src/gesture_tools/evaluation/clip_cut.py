"""Where a motion-observer clip begins and ends: one rule for held-out and generated clips.

A held-out re-creation runs from its first unit's start to its last unit's end (its segment of
the corpus), while a generated script runs over its whole speech, with rest before the first
unit and after the last. Realized as they come, the two kinds of clip are cut differently, and
the observer would compare rest that the rule made, not the speaker (rest share 0.34 / 0.30
held out against 0.45 / 0.42 generated in the first round's `make eval`). So every clip the
observer sees, of either kind, is cut by the same rule (`ClipCut`), both fixed before any score:

* `units` (the default): from the first unit's start (its first gesture's start) to the last
  unit's end, where the animator's retraction reaches the rest pose (the last retraction's
  start + RETRACTION_S, `animator.planning.timing`); the rest *between* units stays;
* `script`: the whole clip as the animator renders it, from 0 to its last frame (the first
  round's stimulus, for comparison; it may run past the script's duration while the last
  retraction finishes).
"""

from __future__ import annotations

import math
from typing import Final, Literal

import numpy as np

from animator.planning.timing import RETRACTION_S
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.motion_features import FloatArray

ClipCut = Literal["units", "script"]
CLIP_CUTS: Final[tuple[ClipCut, ...]] = ("units", "script")
MIN_FRAMES: Final = 2
"""A cut clip keeps at least this many frames (the motion features need two)."""


def clip_span_s(script: GestureScript, cut: ClipCut) -> tuple[float, float]:
    """[start, end] of the clip of `script` under `cut`, script time, s (end inf: to the last
    frame)."""
    if cut == "script" or not script.units:
        return 0.0, math.inf
    start = min(u.start for u in script.units)
    end = max(u.retraction.start for u in script.units) + RETRACTION_S
    return start, end


def cut_frames(positions_w: FloatArray, fps: float, span_s: tuple[float, float]) -> FloatArray:
    """The frames of positions_w (T, J, 3), frame k at k / fps s, whose time lies in span_s:
    (T', J, 3), T' >= MIN_FRAMES (widened at the end when the span is shorter)."""
    times_s = np.arange(positions_w.shape[0], dtype=np.float64) / fps
    inside = np.flatnonzero((times_s >= span_s[0] - 1e-9) & (times_s <= span_s[1] + 1e-9))
    if inside.size == 0:
        first = int(np.clip(np.searchsorted(times_s, span_s[0]), 0, positions_w.shape[0] - 1))
        inside = np.array([first])
    first, last = int(inside[0]), int(inside[-1]) + 1
    last = max(last, min(first + MIN_FRAMES, positions_w.shape[0]))
    first = min(first, max(last - MIN_FRAMES, 0))
    return positions_w[first:last]
