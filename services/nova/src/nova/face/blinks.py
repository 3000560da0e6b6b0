"""Blinks at the speaker's rate, drawn to phrase boundaries and large head turns.

A renewal process proposes blink times: the first uniformly in one mean interval, then
intervals drawn from a gamma distribution with mean `60 / blink_rate_per_min` s and shape
`interval_shape` (more regular than a Poisson process, as blinking is). A proposal within
`snap_window_s` of an anchor moves onto the nearest one, a large head turn before a phrase
boundary: a head turn of at least `large_head_turn_steps` gaze steps (of left, left-front,
front, right-front, right) blinks at its start; a phrase boundary (a word followed by a pause
of at least `phrase_boundary_min_pause_s`, or the last word) blinks at the word's end. Each
anchor takes one blink; a blink starting less than `min_interval_s` after the previous one is
dropped. Draws: one uniform, then one gamma per proposal (in batches; `_proposals_s`), from the
request's generator.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Sequence
from itertools import pairwise
from typing import Final

import numpy as np
import numpy.typing as npt

from gesture_schemas.enums import RotationDirection
from gesture_schemas.face import Blink, BlinkReason, FaceStyle
from gesture_schemas.script import RotationEvent
from gesture_schemas.speech import Word
from nova.face.rules import BlinkRules
from nova.trusted_models import trusted_batch

GAZE_ORDER = (
    RotationDirection.LEFT,
    RotationDirection.LEFT_FRONT,
    RotationDirection.FRONT,
    RotationDirection.RIGHT_FRONT,
    RotationDirection.RIGHT,
)
"""Gaze directions left to right: a turn's size is the difference of their positions."""
TIME_DECIMALS = 6
BATCH_MARGIN = 4
"""Gamma intervals drawn beyond the expected count in one batch (`_proposals_s`)."""
BLINK_FIELDS: Final = {"start", "duration_s", "reason"}
"""Every field of `Blink`: the fields set the blinks share (`trusted_models.trusted_batch`)."""


def phrase_boundaries_s(words: Sequence[Word], min_pause_s: float) -> tuple[float, ...]:
    """End times (s) of words followed by a pause of at least `min_pause_s`, and the last."""
    ends = [
        word.end for word, following in pairwise(words) if following.start - word.end >= min_pause_s
    ]
    return (*ends, words[-1].end) if words else ()


def span_phrase_boundaries_s(
    starts_s: npt.NDArray[np.float64], ends_s: npt.NDArray[np.float64], min_pause_s: float
) -> list[float]:
    """`phrase_boundaries_s` of the words with these spans, starts and ends shape (W,) in s,
    in one numpy pass (the same subtraction and comparison per pair of words)."""
    if not len(ends_s):
        return []
    pauses = starts_s[1:] - ends_s[:-1] >= min_pause_s  # (W - 1,)
    boundaries_s: list[float] = ends_s[:-1][pauses].tolist()
    boundaries_s.append(float(ends_s[-1]))
    return boundaries_s


def large_head_turns_s(
    head_rotations: Sequence[RotationEvent], min_steps: int
) -> tuple[float, ...]:
    """Start times (s) of head turns of at least `min_steps` gaze steps (from front at 0)."""
    position = GAZE_ORDER.index(RotationDirection.FRONT)
    found = []
    for event in head_rotations:
        target = GAZE_ORDER.index(event.direction)
        if abs(target - position) >= min_steps:
            found.append(event.start)
        position = target
    return tuple(found)


def _nearest(anchors: list[float], time_s: float, window_s: float) -> int | None:
    """Index of the anchor (sorted) nearest to `time_s` within `window_s`, else None; of two
    equally near, the earlier."""
    right = bisect_left(anchors, time_s)  # anchors[right - 1] < time_s <= anchors[right]
    best, best_distance_s = None, window_s
    if right > 0 and time_s - anchors[right - 1] <= window_s:
        best, best_distance_s = right - 1, time_s - anchors[right - 1]
    if right < len(anchors):
        distance_s = anchors[right] - time_s
        if distance_s <= window_s and (best is None or distance_s < best_distance_s):
            best = right
    return best


def _proposals_s(
    rng: np.random.Generator, mean_s: float, shape: float, scale_s: float, duration_s: float
) -> list[float]:
    """The renewal process's proposals before `duration_s`, in time order: one uniform in
    [0, mean_s), then running sums of gamma(shape, scale_s) intervals.

    The intervals are drawn in batches of about the expected count: a batch of k gammas is
    the same k numbers as k single draws, and the running sum (`np.cumsum`, left to right) the
    same doubles as adding them one by one, so the proposals are those of one draw per
    proposal; the last batch may draw a few numbers past the last proposal, which changes
    nothing because nothing draws from `rng` after the blinks (`plan_face`)."""
    first_s = float(rng.uniform(0.0, mean_s))
    if first_s >= duration_s:
        return []
    batch = int((duration_s - first_s) / mean_s) + BATCH_MARGIN
    times_s = np.cumsum(np.concatenate(([first_s], rng.gamma(shape, scale_s, batch))))
    while times_s[-1] < duration_s:  # rare: the batch ended before the speech did
        more = np.cumsum(np.concatenate(([times_s[-1]], rng.gamma(shape, scale_s, batch))))
        times_s = np.concatenate((times_s, more[1:]))
    proposals_s: list[float] = times_s[: int(np.searchsorted(times_s, duration_s))].tolist()
    return proposals_s


def plan_blinks(
    word_spans_s: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]],
    head_rotations: Sequence[RotationEvent],
    style: FaceStyle,
    rules: BlinkRules,
    *,
    duration_s: float,
    rng: np.random.Generator,
) -> tuple[Blink, ...]:
    """The blinks over [0, duration_s] (rules in the module docstring) of the words whose
    starts and ends in s are `word_spans_s`, shape (W,) each."""
    if style.blink_rate_per_min <= 0.0 or duration_s <= 0.0:
        return ()
    mean_s = 60.0 / style.blink_rate_per_min
    scale_s = mean_s / rules.interval_shape
    turns = sorted(large_head_turns_s(head_rotations, rules.large_head_turn_steps))
    word_starts_s, word_ends_s = word_spans_s
    boundaries = sorted(
        span_phrase_boundaries_s(word_starts_s, word_ends_s, rules.phrase_boundary_min_pause_s)
    )
    anchor_sets = ((turns, BlinkReason.HEAD_TURN), (boundaries, BlinkReason.PHRASE_BOUNDARY))
    window_s, min_interval_s = rules.snap_window_s, rules.min_interval_s
    starts_s: list[float] = []  # of the blinks, (B,)
    reasons: list[BlinkReason] = []
    previous_start_s = -np.inf
    for proposal_s in _proposals_s(rng, mean_s, rules.interval_shape, scale_s, duration_s):
        start_s, reason, taken = proposal_s, BlinkReason.SPONTANEOUS, None
        for anchors, anchor_reason in anchor_sets:
            index = _nearest(anchors, proposal_s, window_s)
            if index is not None:
                start_s, reason, taken = anchors[index], anchor_reason, (anchors, index)
                break
        if start_s >= previous_start_s + min_interval_s:
            starts_s.append(start_s)
            reasons.append(reason)
            previous_start_s = start_s
            if taken is not None:
                del taken[0][taken[1]]
    # Each start lies min_interval_s after the one before: in time order already. Valid by
    # construction (start >= 0, the rules' duration): built without validation; the FacePlan
    # around the blinks is validated.
    duration = rules.duration_s
    return tuple(
        trusted_batch(
            Blink,
            [
                {"start": round(start_s, TIME_DECIMALS), "duration_s": duration, "reason": reason}
                for start_s, reason in zip(starts_s, reasons, strict=True)
            ],
            BLINK_FIELDS,
        )
    )
