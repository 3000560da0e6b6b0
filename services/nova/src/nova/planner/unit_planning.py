"""Planning a gesture unit (§5.2.4): phases, GestureDB samples, timing and positions.

Gestures of a unit are planned in order, each against the one before it (`G_{i-1}`):

* Timing. The main stroke ends at the end of the gesture arc (the trigger words, or the focus
  for a focus copy) minus the speaker's mean ΔT_end of the lexeme minus the conservative 0.3 s
  (`MAIN_STROKE_OFFSET_S`). An independent hold (h-gesture) starts at the arc's start minus the
  mean ΔT_start minus the same 0.3 s. The stroke lasts the sample's stroke duration
  (`DEFAULT_STROKE_DURATION_S` when the sample has none). A lexeme without ΔT statistics uses 0.
* Preparation and sample. A random GestureDB sample of the lexeme (of the chosen handedness
  when the profile has one) is drawn first. If its stroke (or hold) would start more than
  `PREPARATION_ROOM_S` after the end of `G_{i-1}`'s last stroke, the gesture gets a preparation
  of `PREPARATION_DURATION_S` and keeps the random sample. Otherwise it follows `G_{i-1}`
  directly with the sample whose start position best matches `G_{i-1}`'s end position
  (`nova.planner.positions`; s-gesture samples preferred, since an h-gesture needs a
  preparation; ties drawn at random). A unit's first gesture always has a preparation, from the
  previous unit's end (or time 0), at most `PREPARATION_DURATION_S`, at least
  `MIN_PREPARATION_S`.
* Multi-strokes. If μ_strokes(l) > `MULTI_STROKE_THRESHOLD` the stroke count is drawn from
  N(μ, σ), rounded, at least 1. After-strokes end at subsequent word ends minus 0.12 s
  (`AFTER_STROKE_OFFSET_S`), each at least `MIN_AFTER_STROKE_S` after the previous stroke end,
  and must end before the next gesture's stroke starts. If they do not fit and μ exceeds
  `MULTI_STROKE_PRIORITY_THRESHOLD`, the next gesture is moved later by at most the std of its
  lexeme's ΔT_end, or, if that is not enough, eliminated in favour of the multi-strokes.
  Otherwise only the after-strokes that fit are kept.
* Holds. Where room is left between a gesture's last stroke and the next gesture's start
  (at least `MIN_HOLD_S`), the gesture holds until the next one starts. A unit's last gesture
  has no hold (it retracts), except an h-gesture, whose hold lasts its sample's hold duration.
* Collisions (beyond the paper, which does not say): a gesture whose stroke would start before
  the previous gesture's last stroke end first has its stroke shortened (down to
  `MIN_STROKE_DURATION_S`), then is moved later by at most the std of its ΔT, else dropped.

The phase structures that result are stroke, prep+stroke, prep+hold, prep+stroke+hold and
stroke+hold. The retraction after a unit goes by the gap to the next unit (profile's
`retraction_thresholds`): small -> clasped, medium -> at-side, large or last unit -> in-pockets;
or, beyond the paper, with thresholds matched to the corpus's pose shares of units or of rest
time (`nova.planner.rest_poses`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Final, Literal

import numpy as np
import numpy.typing as npt

from gesture_schemas.enums import Handedness, PhaseStructure, RestPose
from gesture_schemas.position import Position
from gesture_schemas.profile import GestureProfile, GestureSample, RetractionThresholds
from gesture_schemas.script import Hold, Stroke
from nova.planner.errors import ProfileMismatchError
from nova.planner.frames import SpecifiedFrame
from nova.planner.graph import GenerationGraph
from nova.planner.positions import distances_to
from nova.planner.rest_poses import (
    matched_rest_poses,
    pose_shares,
    rest_time_shares,
    time_matched_rest_poses,
)
from nova.planner.units import Unit

PREPARATION_ROOM_S: Final = 0.5
"""§5.2.4: a gesture gets a preparation if there is more than .5 s of room before its stroke."""
PREPARATION_DURATION_S: Final = 0.5
"""Length of a preparation; both preparations of the paper's appendix last 0.5 s."""
MIN_PREPARATION_S: Final = 0.2
"""Shortest preparation of a unit's first gesture when squeezed (ours; the paper has none)."""
MAIN_STROKE_OFFSET_S: Final = 0.3
"""§5.2.4: main strokes are timed 0.3 s earlier than the speaker's offset says."""
AFTER_STROKE_OFFSET_S: Final = 0.12
"""§5.2.4: after-strokes end 0.12 s before the word ends they are aligned with."""
MIN_AFTER_STROKE_S: Final = 0.25
"""§5.2.4: minimum duration of an after-stroke (the paper names no value)."""
MULTI_STROKE_THRESHOLD: Final = 1.2
"""§5.2.4: multi-strokes are generated when μ_strokes(l) exceeds this (value ours)."""
MULTI_STROKE_PRIORITY_THRESHOLD: Final = 1.8
"""§5.2.4: the "yet higher threshold" above which multi-strokes push the next gesture."""
DEFAULT_STROKE_DURATION_S: Final = 0.4
"""Stroke duration when the sample has none (ours)."""
MIN_STROKE_DURATION_S: Final = 0.1
"""Shortest stroke after shortening it to follow the previous gesture (ours)."""
MIN_HOLD_S: Final = 0.1
"""Shortest hold generated between two gestures (ours)."""
MIN_INDEPENDENT_HOLD_S: Final = 0.3
"""Shortest independent hold of an h-gesture followed by another gesture (ours)."""
DEFAULT_INDEPENDENT_HOLD_S: Final = 0.8
"""Independent hold duration when the sample has none (ours)."""
MAX_STROKE_COUNT: Final = 50
"""Largest stroke count the contract accepts."""

SampleChoice = Literal["random", "best-match"]
RestPoseRule = Literal["paper", "matched", "matched_time"]
"""How retractions pick their rest pose (`GenerationOptions.rest_poses`)."""


@dataclass(frozen=True)
class PlannedGesture:
    """A fully specified gesture: phases, timing in s, positions and where they came from."""

    frame: SpecifiedFrame
    sample: GestureSample
    sample_choice: SampleChoice
    phase_structure: PhaseStructure
    start_s: float
    end_s: float
    stroke: Stroke | None
    hold: Hold | None
    stroke_end_offset_s: float | None
    notes: tuple[str, ...] = ()

    @property
    def end_position(self) -> Position:
        """Where the hands are at the end: the stroke's end, or the independent hold's."""
        if self.stroke is not None:
            return self.stroke.end_position
        assert self.hold is not None and self.hold.position is not None
        return self.hold.position


@dataclass(frozen=True)
class PlannedUnit:
    """A planned g-unit and its retraction."""

    gestures: tuple[PlannedGesture, ...]
    retraction_pose: RestPose
    retraction_start_s: float

    @property
    def start_s(self) -> float:
        return self.gestures[0].start_s

    @property
    def end_s(self) -> float:
        return self.gestures[-1].end_s


@dataclass(frozen=True)
class DroppedGesture:
    """A selected gesture that unit planning could not place, and why."""

    frame: SpecifiedFrame
    reason: str


@dataclass(frozen=True)
class _Timing:
    """Where a gesture's main phase lies. `anchor_s` is the stroke end of an s-gesture (the
    stroke lasts `duration_s` before it) or the hold start of an h-gesture (`duration_s` 0)."""

    kind: Literal["s", "h"]
    anchor_s: float
    duration_s: float = 0.0
    shift_s: float = 0.0
    notes: tuple[str, ...] = ()

    @property
    def main_start_s(self) -> float:
        """Stroke start, or hold start."""
        return self.anchor_s - self.duration_s

    @property
    def main_end_s(self) -> float:
        """Stroke end, or hold start."""
        return self.anchor_s


@dataclass(frozen=True)
class _Draft:
    """A gesture whose own phases are fixed but whose after-strokes and hold wait for the
    next gesture."""

    frame: SpecifiedFrame
    sample: GestureSample
    sample_choice: SampleChoice
    timing: _Timing
    preparation_s: float
    stroke_count: int

    @property
    def start_s(self) -> float:
        return self.timing.main_start_s - self.preparation_s

    @property
    def committed_end_s(self) -> float:
        """End of what must happen before anything else: the main stroke, or the shortest
        independent hold."""
        if self.timing.kind == "s":
            return self.timing.main_end_s
        return self.timing.main_start_s + MIN_INDEPENDENT_HOLD_S

    @property
    def end_position(self) -> Position:
        if self.timing.kind == "s" and self.sample.end_position is not None:
            return self.sample.end_position
        return self.sample.start_position


@dataclass(eq=False)
class PlanningContext:
    """What unit planning reads: the graph, the profile, its GestureDB pools and the rng.

    Attributes:
        word_ends_s: (W,) word end times in s, non-decreasing.
    """

    graph: GenerationGraph
    profile: GestureProfile
    rng: np.random.Generator
    word_ends_s: npt.NDArray[np.float64] = field(init=False)
    _by_lexeme: dict[str, tuple[GestureSample, ...]] = field(init=False)
    _by_lexeme_hand: dict[tuple[str, Handedness], tuple[GestureSample, ...]] = field(init=False)
    dropped: list[DroppedGesture] = field(init=False, default_factory=list)

    def __post_init__(self) -> None:
        self.word_ends_s = self.graph.word_ends_s
        by_lexeme: dict[str, list[GestureSample]] = {}
        by_hand: dict[tuple[str, Handedness], list[GestureSample]] = {}
        for sample in self.profile.gesture_db:
            by_lexeme.setdefault(sample.lexeme, []).append(sample)
            by_hand.setdefault((sample.lexeme, sample.handedness), []).append(sample)
        self._by_lexeme = {k: tuple(v) for k, v in by_lexeme.items()}
        self._by_lexeme_hand = {k: tuple(v) for k, v in by_hand.items()}

    def pool(self, frame: SpecifiedFrame) -> tuple[GestureSample, ...]:
        """Samples of the frame's lexeme and handedness, else of its lexeme."""
        same_hand = self._by_lexeme_hand.get((frame.lexeme, frame.handedness))
        if same_hand:
            return same_hand
        pool = self._by_lexeme.get(frame.lexeme, ())
        if not pool:  # creation only makes frames of sampled lexemes
            raise ProfileMismatchError(
                f"profile {self.profile.speaker!r} has no GestureDB sample of lexeme "
                f"{frame.lexeme!r}"
            )
        return pool

    def random_sample(self, frame: SpecifiedFrame) -> GestureSample:
        pool = self.pool(frame)
        return pool[int(self.rng.integers(len(pool)))]

    def best_match(self, frame: SpecifiedFrame, previous_end: Position) -> GestureSample:
        pool = self.pool(frame)
        strokes = tuple(s for s in pool if s.kind == "s")
        candidates = strokes or pool
        distances = distances_to(previous_end, [s.start_position for s in candidates])
        ties = np.flatnonzero(distances == distances.min())
        pick = int(ties[0]) if ties.size == 1 else int(ties[self.rng.integers(ties.size)])
        return candidates[pick]

    def delta_end(self, lexeme: str) -> tuple[float, float]:
        """(mean, std) of ΔT_end in s; (0, 0) without statistics."""
        stats = self.profile.delta_t_end.get(lexeme)
        return (stats.mean, stats.std) if stats is not None else (0.0, 0.0)

    def delta_start(self, lexeme: str) -> tuple[float, float]:
        stats = self.profile.delta_t_start.get(lexeme)
        return (stats.mean, stats.std) if stats is not None else (0.0, 0.0)

    def max_shift_s(self, frame: SpecifiedFrame, kind: Literal["s", "h"]) -> float:
        """How far a gesture may move later: the std of its lexeme's speech-gesture offset."""
        _, std = self.delta_end(frame.lexeme) if kind == "s" else self.delta_start(frame.lexeme)
        return std

    def strokes_mean(self, lexeme: str) -> float:
        stats = self.profile.strokes.get(lexeme)
        return stats.mean if stats is not None else 1.0

    def draw_stroke_count(self, lexeme: str) -> int:
        """1, or a count drawn from N(μ, σ) rounded, >= 1, when μ > MULTI_STROKE_THRESHOLD."""
        stats = self.profile.strokes.get(lexeme)
        if stats is None or not stats.mean > MULTI_STROKE_THRESHOLD:
            return 1
        drawn = round(float(self.rng.normal(stats.mean, stats.std)))
        return min(max(1, drawn), MAX_STROKE_COUNT)


def nominal_timing(ctx: PlanningContext, frame: SpecifiedFrame, sample: GestureSample) -> _Timing:
    """The §5.2.4 timing of `frame` with `sample`, before any constraint."""
    graph = ctx.graph
    if sample.kind == "h":
        mean, _ = ctx.delta_start(frame.lexeme)
        hold_start = graph.start_s(frame.arc) - mean - MAIN_STROKE_OFFSET_S
        return _Timing("h", hold_start)
    mean, _ = ctx.delta_end(frame.lexeme)
    stroke_end = graph.end_s(frame.arc) - mean - MAIN_STROKE_OFFSET_S
    duration = sample.stroke_duration or DEFAULT_STROKE_DURATION_S
    return _Timing("s", stroke_end, duration)


def _shifted(timing: _Timing, shift_s: float, why: str) -> _Timing:
    return replace(
        timing,
        anchor_s=timing.anchor_s + shift_s,
        shift_s=timing.shift_s + shift_s,
        notes=(*timing.notes, f"moved {shift_s:.3f} s later {why}"),
    )


def fit_after(timing: _Timing, earliest_s: float, max_shift_s: float) -> _Timing | None:
    """`timing` made to start no earlier than `earliest_s`, or None if it cannot be.

    A stroke is shortened first (to MIN_STROKE_DURATION_S at most), then moved later; the
    total move may not exceed `max_shift_s`. An independent hold is only moved.
    """
    if timing.main_start_s >= earliest_s:
        return timing
    budget = max_shift_s - timing.shift_s
    if timing.kind == "h":
        need = earliest_s - timing.main_start_s
        return _shifted(timing, need, "to follow the previous gesture") if need <= budget else None
    if timing.main_end_s - MIN_STROKE_DURATION_S >= earliest_s:
        note = (
            f"stroke shortened from {timing.duration_s:.3f} s to "
            f"{timing.main_end_s - earliest_s:.3f} s to follow the previous gesture"
        )
        return replace(
            timing, duration_s=timing.main_end_s - earliest_s, notes=(*timing.notes, note)
        )
    need = earliest_s + MIN_STROKE_DURATION_S - timing.main_end_s
    if need > budget:
        return None
    moved = _shifted(timing, need, "to follow the previous gesture")
    return replace(moved, duration_s=MIN_STROKE_DURATION_S)


def after_stroke_ends(
    word_ends_s: npt.NDArray[np.float64], main_end_s: float, wanted: int
) -> tuple[float, ...]:
    """Up to `wanted` after-stroke end times in s after a main stroke ending at `main_end_s`.

    Each is a word end minus AFTER_STROKE_OFFSET_S, the earliest one at least
    MIN_AFTER_STROKE_S after the previous stroke end (§5.2.4).
    """
    targets = word_ends_s - AFTER_STROKE_OFFSET_S
    ends: list[float] = []
    previous = main_end_s
    while len(ends) < wanted:
        k = int(np.searchsorted(targets, previous + MIN_AFTER_STROKE_S, side="left"))
        if k >= targets.shape[0]:
            break
        previous = float(targets[k])
        ends.append(previous)
    return tuple(ends)


def _position_for(position: Position, handedness: Handedness) -> Position:
    """Hand separation only belongs to 2H gestures."""
    if handedness is not Handedness.BOTH and position.hand_separation is not None:
        return position.model_copy(update={"hand_separation": None})
    return position


def _finalize(
    draft: _Draft,
    after_ends: tuple[float, ...],
    next_start_s: float | None,
    graph: GenerationGraph,
) -> PlannedGesture:
    """The planned gesture of `draft`, holding until `next_start_s` where there is room."""
    sample, frame, timing = draft.sample, draft.frame, draft.timing
    hand = frame.handedness
    start = draft.start_s
    has_prep = draft.preparation_s > 0.0
    if timing.kind == "h":
        hold_start = timing.main_start_s
        if next_start_s is not None:
            duration = next_start_s - hold_start
        else:
            duration = max(
                sample.hold_duration or DEFAULT_INDEPENDENT_HOLD_S, MIN_INDEPENDENT_HOLD_S
            )
        independent = Hold(
            start=hold_start,
            duration=duration,
            position=_position_for(sample.start_position, hand),
        )
        return PlannedGesture(
            frame=frame,
            sample=sample,
            sample_choice=draft.sample_choice,
            phase_structure=PhaseStructure.PREP_HOLD,
            start_s=start,
            end_s=hold_start + duration if next_start_s is None else next_start_s,
            stroke=None,
            hold=independent,
            stroke_end_offset_s=None,
            notes=timing.notes,
        )
    last_end = after_ends[-1] if after_ends else timing.main_end_s
    stroke = Stroke(
        end=timing.main_end_s,
        duration=timing.duration_s,
        count=1 + len(after_ends),
        after_stroke_ends=after_ends,
        trajectory=sample.trajectory,
        start_position=_position_for(sample.start_position, hand),
        end_position=_position_for(sample.end_position or sample.start_position, hand),
    )
    hold_s = None if next_start_s is None else next_start_s - last_end
    if hold_s is not None and hold_s >= MIN_HOLD_S:
        hold: Hold | None = Hold(start=last_end, duration=hold_s)
        end = next_start_s if next_start_s is not None else last_end
        structure = PhaseStructure.PREP_STROKE_HOLD if has_prep else PhaseStructure.STROKE_HOLD
    else:
        hold, end = None, last_end
        structure = PhaseStructure.PREP_STROKE if has_prep else PhaseStructure.STROKE
    notes = timing.notes
    if draft.stroke_count > stroke.count:
        notes = (*notes, f"{draft.stroke_count} strokes drawn, {stroke.count} fit")
    return PlannedGesture(
        frame=frame,
        sample=sample,
        sample_choice=draft.sample_choice,
        phase_structure=structure,
        start_s=start,
        end_s=end,
        stroke=stroke,
        hold=hold,
        stroke_end_offset_s=timing.main_end_s - graph.end_s(frame.arc),
        notes=notes,
    )


def _first_draft(
    ctx: PlanningContext, frame: SpecifiedFrame, sample: GestureSample, cursor_s: float
) -> _Draft | None:
    """A unit's first gesture: always prepared, from `cursor_s` on."""
    timing = fit_after(
        nominal_timing(ctx, frame, sample),
        cursor_s + MIN_PREPARATION_S,
        ctx.max_shift_s(frame, sample.kind),
    )
    if timing is None:
        return None
    preparation = min(PREPARATION_DURATION_S, timing.main_start_s - cursor_s)
    return _Draft(frame, sample, "random", timing, preparation, _stroke_count(ctx, frame, sample))


def _stroke_count(ctx: PlanningContext, frame: SpecifiedFrame, sample: GestureSample) -> int:
    return ctx.draw_stroke_count(frame.lexeme) if sample.kind == "s" else 1


def _latest_after_stroke_end(timing: _Timing) -> float:
    """After-strokes of the previous gesture must end before this gesture's stroke starts
    (an h-gesture also needs its shortest preparation)."""
    return timing.main_start_s - (MIN_PREPARATION_S if timing.kind == "h" else 0.0)


def _fitting(ends: tuple[float, ...], limit_s: float) -> tuple[float, ...]:
    return tuple(t for t in ends if t <= limit_s)


def plan_unit(
    ctx: PlanningContext, unit: Unit, cursor_s: float, limit_s: float
) -> tuple[PlannedGesture, ...]:
    """Plan the gestures of one unit that starts no earlier than `cursor_s`.

    `limit_s` bounds the after-strokes of the unit's last gesture (the next unit's start).
    Gestures that cannot be placed are recorded in `ctx.dropped`.
    """
    planned: list[PlannedGesture] = []
    previous: _Draft | None = None
    for frame in unit:
        sample = ctx.random_sample(frame)
        if previous is None:
            previous = _first_draft(ctx, frame, sample, cursor_s)
            if previous is None:
                ctx.dropped.append(DroppedGesture(frame, "no room for a preparation"))
            continue
        timing = nominal_timing(ctx, frame, sample)
        wanted = after_stroke_ends(
            ctx.word_ends_s, previous.timing.main_end_s, previous.stroke_count - 1
        )
        if previous.timing.kind == "s" and wanted:
            limit = _latest_after_stroke_end(timing)
            if len(_fitting(wanted, limit)) < len(wanted) and (
                ctx.strokes_mean(previous.frame.lexeme) > MULTI_STROKE_PRIORITY_THRESHOLD
            ):
                need = wanted[-1] - limit
                if need <= ctx.max_shift_s(frame, timing.kind) - timing.shift_s:
                    timing = _shifted(timing, need, "for the previous gesture's multi-strokes")
                else:
                    ctx.dropped.append(
                        DroppedGesture(frame, "eliminated in favour of the previous multi-strokes")
                    )
                    continue
        after = _fitting(wanted, _latest_after_stroke_end(timing))
        cursor = after[-1] if after else previous.committed_end_s
        if timing.main_start_s - cursor > PREPARATION_ROOM_S:
            draft = _Draft(
                frame,
                sample,
                "random",
                timing,
                PREPARATION_DURATION_S,
                _stroke_count(ctx, frame, sample),
            )
        else:
            match = ctx.best_match(frame, previous.end_position)
            matched = nominal_timing(ctx, frame, match)
            if timing.shift_s:
                matched = _shifted(
                    matched, timing.shift_s, "for the previous gesture's multi-strokes"
                )
            earliest = cursor + (MIN_PREPARATION_S if matched.kind == "h" else 0.0)
            fitted = fit_after(matched, earliest, ctx.max_shift_s(frame, matched.kind))
            if fitted is None:
                ctx.dropped.append(DroppedGesture(frame, "collides with the previous gesture"))
                continue
            preparation = (
                min(PREPARATION_DURATION_S, fitted.main_start_s - cursor)
                if fitted.kind == "h"
                else 0.0
            )
            draft = _Draft(
                frame, match, "best-match", fitted, preparation, _stroke_count(ctx, frame, match)
            )
        planned.append(_finalize(previous, after, draft.start_s, ctx.graph))
        previous = draft
    if previous is not None:
        wanted = after_stroke_ends(
            ctx.word_ends_s, previous.timing.main_end_s, previous.stroke_count - 1
        )
        after = _fitting(wanted, limit_s) if previous.timing.kind == "s" else ()
        planned.append(_finalize(previous, after, None, ctx.graph))
    return tuple(planned)


def retraction_pose(gap_s: float | None, thresholds: RetractionThresholds) -> RestPose:
    """§5.2.4: small gap -> clasped, medium -> at-side, large or no next unit -> in-pockets."""
    if gap_s is None or gap_s > thresholds.in_pockets_above:
        return RestPose.IN_POCKETS
    if gap_s < thresholds.clasped_below:
        return RestPose.CLASPED
    return RestPose.AT_SIDE


def _next_unit_limit_s(ctx: PlanningContext, unit: Unit) -> float:
    """Latest end for the previous unit's after-strokes: room for the next unit's first
    stroke (default duration) and a full preparation before it."""
    frame = unit[0]
    mean, _ = ctx.delta_end(frame.lexeme)
    stroke_end = ctx.graph.end_s(frame.arc) - mean - MAIN_STROKE_OFFSET_S
    return stroke_end - DEFAULT_STROKE_DURATION_S - PREPARATION_DURATION_S


def plan_units(
    ctx: PlanningContext,
    units: Sequence[Unit],
    rest_poses: RestPoseRule = "paper",
    end_s: float | None = None,
) -> tuple[PlannedUnit, ...]:
    """Plan every unit in order, then choose each unit's retraction by the gap to the next:
    §5.2.4's thresholds (`rest_poses` "paper"; the last unit has no next one and goes to
    in-pockets), or thresholds at the quantiles of the corpus's pose shares among this
    script's gaps ("matched", or "matched_time" for shares of rest time;
    `nova.planner.rest_poses`; draws one number from `ctx.rng`),
    where the last unit's gap is the rest until the script ends (`end_s`; the speech's
    duration, default the last word's end) — the time the onlooker sees in that pose."""
    planned: list[tuple[PlannedGesture, ...]] = []
    cursor = 0.0
    for index, unit in enumerate(units):
        limit = _next_unit_limit_s(ctx, units[index + 1]) if index + 1 < len(units) else math.inf
        gestures = plan_unit(ctx, unit, cursor, limit)
        if gestures:
            planned.append(gestures)
            cursor = gestures[-1].end_s
    gaps: list[float | None] = [
        planned[index + 1][0].start_s - gestures[-1].end_s if index + 1 < len(planned) else None
        for index, gestures in enumerate(planned)
    ]
    if rest_poses in ("matched", "matched_time"):
        if planned:
            script_end_s = ctx.graph.duration_s if end_s is None else end_s
            gaps[-1] = max(script_end_s - planned[-1][-1].end_s, 0.0)
        if rest_poses == "matched":
            shares = pose_shares(ctx.profile.retractions)
            poses = matched_rest_poses(gaps, shares, float(ctx.rng.random()))
        else:
            rest_s = [0.0 if g is None else g for g in gaps]  # only the last was None
            shares = rest_time_shares(ctx.profile.retractions)
            poses = time_matched_rest_poses(rest_s, shares, float(ctx.rng.random()))
    else:
        poses = tuple(retraction_pose(g, ctx.profile.retraction_thresholds) for g in gaps)
    return tuple(
        PlannedUnit(gestures, pose, gestures[-1].end_s)
        for gestures, pose in zip(planned, poses, strict=True)
    )
