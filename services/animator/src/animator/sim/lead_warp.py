"""The "lag" compensation's lead per phase: a time warp through anchors at the phase boundaries.

A DOF led by one constant L is set to where the planned curve will be L later, all the time.
Measured on NOVA's scripts for the evaluation texts (`gesture_tools.sim.effects_report`'s
detector, default character and tension) that fits no stroke end well:

* a stroke end where the retraction begins at once: the constant lead starts the retraction
  L early too, the arm never comes to rest at the scripted end and its speed minimum melts
  into the retraction (median 128 ms from the script, p90 327 ms, with L = 1.6 PD lags);
* a stroke that ends in a stop (a hold, or that retraction held back to its time) is still
  late: the underdamped arm comes to rest at the top of its overshoot, well after it crosses
  the target (+49 to +64 ms with 1.6 lags, +15 to +30 ms with 2.4);
* a stroke end that turns at once into the next movement (the next gesture, or the return of
  an after-stroke) is early with much lead (the corner is rounded about one lag behind the
  set point: -23 ms with 1.6 lags, -55 ms with 2.4);
* a stroke end led by the corner lead that turns at once into the next gesture's preparation
  (a *turn*, led so by the previous build): the soft arm rounds the corner and its speed
  minimum melts into the next movement; those 27 stroke ends (last stroke ends of a gesture
  whose side's next gesture starts at its end) were a median 94 ms from the script, p90
  238 ms, 11 of them over 120 ms (§6.6: the movement has no "time to reach the desired
  end-point before the control trajectory changes direction").

So each DOF's set point follows the planned curve at a warped instant τ(t), piecewise linear
through anchors (real time, planned time) per gesture of the DOF's side (the planner's tension
spans: preparation start to gesture end, and stroke start to last stroke end):

* preparation start and stroke start at τ − `corner_lead_s`;
* the last stroke end at τ − `stop_lead_s`, and the gesture's end at τ − `rest_lead_s`: the
  set point holds the end pose until the hold ends or the retraction starts, a rest lead
  early; retractions and rests are otherwise not led, so the arm relaxes on time;
* a turn too, a stroke end without a hold that the next gesture of the side follows at once:
  the end pose is reached a stop lead early and held until a rest lead early, where the next
  preparation starts (it plays faster up to its stroke start, at most `MAX_RATE`). That is
  §6.6's pause ("the pauses allow time for the motion to complete before a direction change
  begins") made by the lead rather than by shorter phases: the scripted durations stay.
  Stroke-end p90 / median on the evaluation scripts: 127 / 49 ms with the turns led as
  corners (the previous build), 120 / 49 ms held until the corner lead (the next preparation
  led as a corner), 115 / 46 ms so and with the high-tension strokes' measured lead
  (`animator.sim.dynamic.STROKE_LEAD_FIT`), 114 / 43 ms held until the rest lead (this
  build). Held only until the corner lead the turns stayed a signed median 64 to 80 ms early
  whatever the stop lead at their end (2.0 to 4.0 lags); the low-tension strokes' 25 ends,
  a median 77 ms and p90 200 ms then, are 48 and 148 ms now;
* every stroke end before the last of a stroke with after-strokes (§6.5: the main stroke's end
  and each after-stroke's but the last) at τ − `stop_lead_s`: each after-stroke begins with a
  hold of the previous end pose (Fig. 13), so each repetition ends in a stop. Without these
  anchors τ ran linearly from the stroke's start to its last end and the repetitions' ends
  took whatever lead fell between the corner and the stop lead (on the evaluation scripts,
  measured with the elbow at ζ 0.44, a tuning not shipped: the main stroke ends and the inner
  after-stroke ends of repeated strokes were a p90 138 and 141 ms from the script without
  these anchors, 98 and 103 ms with them; as corners, at the corner lead, worse).

A stroke runs at the lexicon's tension (Table VI), not the working one, and its PD lag scales
with it (`StrokeSpan`'s lag scale, 1/√1.8 for a high-tension stroke): its stroke ends are led
by its own lag times the stop gain and the measured `animator.sim.dynamic.STROKE_LEAD_FIT`
(with the working tension's lag instead, and the elbow at ζ 0.44, the high-tension strokes'
ends were a signed median 19 ms late and the low ones' 38 ms late; with their own, 5 and
18 ms). Preparation starts, stroke starts and gesture
ends keep the working tension's lag: the arm arrives there from a phase at the working tension.

Between anchors τ is linear: the stroke before a stop plays faster (§6.6 too shortens strokes
for the simulation), a rest before a preparation runs faster through a constant pose, which
changes nothing. τ never runs backwards nor faster than `MAX_RATE` (an anchor without room is
led less). DOFs in no span (spine, head, legs) keep the constant corner lead.

Arrays: N instants, D hinge DOFs in skeleton order.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator.quaternion import FloatArray

Span = tuple[float, float, tuple[int, ...]]
"""(start_s, end_s, DOF indices) of one of the planner's tension spans."""
StrokeSpan = tuple[float, float, tuple[int, ...], tuple[float, ...], float]
"""(start_s, end_s, DOF indices, inner stroke ends, lag scale) of a stroke span: its stroke ends
before the last (`TensionSpan.inner_stroke_ends_s`) and how its PD lag compares with the
working tension's (the stroke runs at the lexicon's tension)."""

MAX_RATE = 5.0
"""τ runs at most this many times as fast as real time: a stroke before a stop is played in no
less than a fifth of its time (on the evaluation scripts a limit of 3 made the stroke-end
p90 131 ms, 5 made it 128 ms); a preparation that starts less than a lead after the previous
gesture's end is led less (the next anchor leads it again)."""
_FAR_S = 1.0e4
"""Anchors this far outside the clip continue τ with slope 1 beyond the first and last."""


@dataclass(frozen=True)
class GesturePhases:
    """One gesture of one DOF set, from its two tension spans."""

    dofs: tuple[int, ...]
    start_s: float
    """Preparation start (the gesture span's start)."""
    stroke_start_s: float
    last_stroke_end_s: float
    end_s: float
    """The gesture's end (after its hold, if any)."""
    inner_stroke_ends_s: tuple[float, ...] = ()
    """The stroke ends before the last (main stroke and after-strokes, §6.5): each ends in a
    hold of its pose (Fig. 13), an anchor at the stop lead."""
    stroke_lag_scale: float = 1.0
    """The stroke's PD lag over the working tension's: its stroke ends' leads scale with it."""


def gesture_phases(
    spans_s: Iterable[Span], strokes_s: Iterable[StrokeSpan] = ()
) -> list[GesturePhases]:
    """The gestures of the planner's tension spans: per DOF set, a span inside another is the
    stroke span of that gesture (`key_collection`: gesture span, then its stroke span); a stroke
    span listed in `strokes_s` carries its inner stroke ends and lag scale."""
    stroke_of = {
        (start, end, tuple(sorted(dofs))): (ends, scale)
        for start, end, dofs, ends, scale in strokes_s
    }
    by_set: dict[tuple[int, ...], list[tuple[float, float]]] = {}
    for start, end, dofs in spans_s:
        by_set.setdefault(tuple(sorted(dofs)), []).append((start, end))
    found: list[tuple[tuple[int, ...], float, float, float, float, tuple[float, ...], float]] = []
    for dofs, spans in by_set.items():
        ordered = sorted(spans, key=lambda s: (s[0], -s[1]))
        gestures: list[tuple[float, float]] = []
        strokes: dict[int, tuple[float, float]] = {}
        for start, end in ordered:
            last = len(gestures) - 1
            if last >= 0 and start >= gestures[last][0] and end <= gestures[last][1] + 1e-9:
                strokes.setdefault(last, (start, end))
            else:
                gestures.append((start, end))
        for k, (start, end) in enumerate(gestures):
            stroke_start, stroke_end = strokes.get(k, (start, end))
            inner, scale = (
                stroke_of.get((stroke_start, stroke_end, dofs), ((), 1.0))
                if k in strokes
                else ((), 1.0)
            )
            found.append((dofs, start, stroke_start, stroke_end, end, inner, scale))
    out: list[GesturePhases] = []
    for dofs, start, stroke_start, stroke_end, end, inner, scale in found:
        inside = tuple(e for e in inner if stroke_start + 1e-6 < e < stroke_end - 1e-6)
        out.append(GesturePhases(dofs, start, stroke_start, stroke_end, end, inside, scale))
    return out


CORNER, STOP, REST = 0, 1, 2
"""Which lead an anchor takes."""


def _knots(gestures: list[GesturePhases]) -> tuple[FloatArray, NDArray[np.int64], FloatArray]:
    """(K,) planned times of a DOF's anchors, ascending, (K,) which lead each takes and (K,)
    the lag scale its lead is multiplied by (the stroke's at stroke ends, else 1)."""
    knots: list[tuple[float, int, float]] = []
    for g in sorted(gestures, key=lambda g: g.start_s):
        scale = g.stroke_lag_scale
        knots.append((g.start_s, CORNER, 1.0))
        knots.append((g.stroke_start_s, CORNER, 1.0))
        knots += [(e, STOP, scale) for e in g.inner_stroke_ends_s]
        # every last stroke end is a stop, a turn into the next gesture too (module doc)
        knots.append((g.last_stroke_end_s, STOP, scale))
        knots.append((g.end_s, REST, 1.0))
    knots.sort(key=lambda k: k[0])  # stable: a stop's end before the next gesture's start
    return (
        np.array([k[0] for k in knots], dtype=np.float64),
        np.array([k[1] for k in knots], dtype=np.int64),
        np.array([k[2] for k in knots], dtype=np.float64),
    )


def _anchor_times_s(
    planned: FloatArray, kind: NDArray[np.int64], scale: FloatArray, leads: FloatArray
) -> FloatArray:
    """(K, k) real times of the anchors at `planned` (K,) for k DOFs whose corner, stop and
    rest leads are the rows of `leads` (3, k), each scaled by the anchor's `scale` (K,):
    τ − lead, but never faster than `MAX_RATE` from the anchor before (where there is no
    room, the anchor is led less)."""
    real = planned[:, None] - leads[kind] * scale[:, None]
    for i in range(1, planned.shape[0]):
        floor = real[i - 1] + (planned[i] - planned[i - 1]) / MAX_RATE
        np.maximum(real[i], floor, out=real[i])
    return real


def warped_times_s(
    times_s: FloatArray,
    spans_s: Iterable[Span],
    corner_lead_s: FloatArray,
    stop_lead_s: FloatArray,
    rest_lead_s: FloatArray,
    strokes_s: Iterable[StrokeSpan] = (),
) -> FloatArray:
    """(N, D) τ(t): the planned instant each DOF's set point shows at `times_s` (N,), for
    per-DOF leads (D,) at corners and before stops (see the module doc); the inner stroke ends
    of `strokes_s` are anchors too, and its lag scales lead its stroke ends."""
    gestures = gesture_phases(spans_s, strokes_s)
    dof_count = corner_lead_s.shape[0]
    out = times_s[:, None] + corner_lead_s[None, :]
    # DOFs that share their gestures share the anchors' planned times
    per_dof: dict[int, list[int]] = {}
    for index, g in enumerate(gestures):
        for d in g.dofs:
            if d < dof_count:
                per_dof.setdefault(d, []).append(index)
    groups: dict[tuple[int, ...], list[int]] = {}
    for d, indices in per_dof.items():
        groups.setdefault(tuple(indices), []).append(d)
    leads = np.stack((corner_lead_s, stop_lead_s, rest_lead_s))  # (3, D)
    for shared, dofs in groups.items():
        planned, kind, scale = _knots([gestures[i] for i in shared])
        cols = np.array(dofs, dtype=np.int64)
        real = _anchor_times_s(planned, kind, scale, leads[:, cols])  # (K, k)
        # slope 1 beyond the first and last anchors
        planned_ext = np.concatenate(([planned[0] - _FAR_S], planned, [planned[-1] + _FAR_S]))
        for j, d in enumerate(dofs):
            real_ext = np.concatenate(([real[0, j] - _FAR_S], real[:, j], [real[-1, j] + _FAR_S]))
            out[:, d] = np.interp(times_s, real_ext, planned_ext)
    return np.asarray(out, dtype=np.float64)
