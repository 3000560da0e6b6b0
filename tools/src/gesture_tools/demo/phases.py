"""Phase structure and timing of every gesture: preparation, stroke (with after-strokes) or
independent hold, hold, and the unit's retraction (rules (3)–(6) of §3, §4.1.2, §5.2.4).

Per gesture the *core* is fixed first: an s-gesture's main stroke ends ``Δ`` before its anchor
word ends (``delta_t_end_s``; strokes end with or slightly before their word, §4.2/§5.2.4) and is
followed by its after-strokes, each as long as the main stroke (the builder divides a stroke
phase into ``stroke_count`` equal strokes); an h-gesture's independent hold starts ``Δ``
before its anchor word starts. Then every *gap* between consecutive cores of a unit gets one
of these fillings:

=============  ======  =====================================================================
filling        phases  meaning
=============  ======  =====================================================================
none           0       the next stroke starts at once (gap below :data:`NONE_MAX_GAP_S`)
prep           1       the hands move straight to the next stroke (gap up to the longest prep)
hold           1       the hands hold after the stroke, the next stroke starts from there
hold+prep      2       hold, then a preparation
extend         0       after an independent hold: the hold lasts until the next stroke
extend+prep    1       after an independent hold: hold, then a preparation
=============  ======  =====================================================================

and the last gesture of a unit may end in a hold before the retraction. The first gesture of a
unit always has a preparation and every unit ends with a retraction (§5.2.4). The fillings are
drawn with gap-dependent preferences (:data:`FILLING_PREFERENCES`) and then adjusted, one phase
at a time at the smallest loss of preference, until the corpus has Table V's phase count
exactly. A multi-stroke is one stroke phase with ``stroke_count > 1`` (the contract's rule).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from gesture_tools.demo.errors import DemoBuildError
from gesture_tools.demo.sampling import draw_lognormal, draw_normal
from gesture_tools.demo.spec import PhaseDurations, SpeakerSpec

NONE_MAX_GAP_S = 0.15
"""Gaps up to this long may stay unfilled: the next stroke simply starts earlier."""
FINAL_HOLD_PREFERENCE = 0.35
"""Preference for a hold before the retraction at the end of a unit."""
ADJUSTMENT_NOISE = 0.3
"""Gumbel noise on the preference losses when the phase count is adjusted."""
MIN_REST_S = 0.05
"""Shortest rest between a retraction and the next unit's preparation."""
REST_TARGET_S = 0.3
"""Rest kept between two units when their retraction and preparation must be shortened."""
TIME_EPSILON_S = 1e-9
"""Slack for comparing sums of floating-point times."""


class Filling(StrEnum):
    """How the time between two consecutive cores of a unit is filled (module docstring)."""

    NONE = "none"
    PREP = "prep"
    HOLD = "hold"
    HOLD_PREP = "hold+prep"
    EXTEND = "extend"
    EXTEND_PREP = "extend+prep"


PHASES_OF: dict[Filling, int] = {
    Filling.NONE: 0,
    Filling.PREP: 1,
    Filling.HOLD: 1,
    Filling.HOLD_PREP: 2,
    Filling.EXTEND: 0,
    Filling.EXTEND_PREP: 1,
}

FILLING_PREFERENCES: tuple[tuple[float, dict[Filling, float]], ...] = (
    (NONE_MAX_GAP_S, {Filling.NONE: 1.0, Filling.PREP: 0.2, Filling.HOLD: 0.2}),
    (0.5, {Filling.PREP: 0.5, Filling.HOLD: 0.45, Filling.HOLD_PREP: 0.05}),
    (1.0, {Filling.PREP: 0.3, Filling.HOLD: 0.3, Filling.HOLD_PREP: 0.4}),
    (np.inf, {Filling.HOLD: 0.45, Filling.HOLD_PREP: 0.55}),
)
"""After a stroke: preferences by gap length (upper bound in s → filling → weight)."""
AFTER_HOLD_PREFERENCES: dict[Filling, float] = {
    Filling.EXTEND: 0.5,
    Filling.PREP: 0.3,
    Filling.EXTEND_PREP: 0.2,
}
"""After an independent hold, for any gap."""


@dataclass(frozen=True)
class PlannedGesture:
    """A gesture before timing: what it is and which words it is timed on.

    Attributes:
        hold_gesture: an h-gesture (independent hold) rather than an s-gesture.
        stroke_count: strokes wanted (main stroke plus after-strokes); 1 for h-gestures.
        anchor_start_s, anchor_end_s: the words the core is timed on (the affiliate, or the
            nearest focus, §5.2.1).
    """

    hold_gesture: bool
    stroke_count: int
    anchor_start_s: float
    anchor_end_s: float


@dataclass(frozen=True)
class GestureTiming:
    """The phases of one gesture, times in seconds.

    Attributes:
        preparation: ``(start, end)`` or ``None``.
        core: the stroke phase (main stroke and after-strokes) or the independent hold.
        stroke_count: strokes in the stroke phase (1 for h-gestures).
        hold: the hold after the stroke, or ``None``.
    """

    hold_gesture: bool
    preparation: tuple[float, float] | None
    core: tuple[float, float]
    stroke_count: int
    hold: tuple[float, float] | None

    @property
    def start(self) -> float:
        """Gesture (phrase) begin."""
        return self.preparation[0] if self.preparation else self.core[0]

    @property
    def end(self) -> float:
        """Gesture (phrase) end."""
        return self.hold[1] if self.hold else self.core[1]

    @property
    def phase_count(self) -> int:
        """Phase-track elements of this gesture."""
        return 1 + (self.preparation is not None) + (self.hold is not None)


@dataclass(frozen=True)
class UnitTiming:
    """A timed g-unit: its gestures and the retraction ``(start, end)``."""

    gestures: tuple[GestureTiming, ...]
    retraction: tuple[float, float]

    @property
    def start(self) -> float:
        return self.gestures[0].start

    @property
    def end(self) -> float:
        return self.retraction[1]


@dataclass
class _Core:
    hold_gesture: bool
    start: float
    end: float
    main_end: float
    after_s: float
    strokes: int


def _cores(
    unit: Sequence[PlannedGesture], spec: SpeakerSpec, rng: np.random.Generator
) -> list[_Core]:
    durations = spec.phases
    cores: list[_Core] = []
    for gesture in unit:
        if gesture.hold_gesture:
            start = gesture.anchor_start_s - draw_normal(rng, spec.delta_t_start_s)
            end = start + draw_lognormal(rng, durations.independent_hold_s)
            cores.append(_Core(True, start, end, end, 0.0, 1))
        else:
            main_end = gesture.anchor_end_s - draw_normal(rng, spec.delta_t_end_s)
            after = draw_lognormal(rng, durations.stroke_s)
            start = main_end - after
            end = main_end + (gesture.stroke_count - 1) * after
            cores.append(_Core(False, start, end, main_end, after, gesture.stroke_count))
    minimum = durations.min_phase_s
    for previous, core in itertools.pairwise(cores):
        while previous.strokes > 1 and previous.end > core.start:
            previous.strokes -= 1
            previous.end = previous.main_end + (previous.strokes - 1) * previous.after_s
        if previous.hold_gesture and previous.end > core.start:
            previous.end = max(previous.start + minimum, core.start)
        if core.start < previous.end:
            core.start = previous.end
            core.end = max(core.end, core.start + minimum)
            core.main_end = max(core.main_end, core.start + minimum)
    return cores


def _between_units_s(minimum: float) -> float:
    """Least time between two units' cores: a retraction, a rest and a preparation."""
    return 2 * minimum + MIN_REST_S


def _make_room_between_units(
    cores: list[list[_Core]], media_duration_s: float, minimum: float
) -> list[float]:
    """Shorten the last core of a unit (fewer after-strokes, a shorter hold) where the next
    unit starts too soon for a retraction and a preparation; return the free time after each
    unit's last core, shape ``(U,)``.

    Raises:
        DemoBuildError: the cores of two units are too close even then.
    """
    needed = _between_units_s(minimum)
    free: list[float] = []
    for k, unit_cores in enumerate(cores):
        last = unit_cores[-1]
        limit = cores[k + 1][0].start if k + 1 < len(cores) else media_duration_s + MIN_REST_S
        while last.strokes > 1 and limit - last.end < needed:
            last.strokes -= 1
            last.end = last.main_end + (last.strokes - 1) * last.after_s
        if last.hold_gesture and limit - last.end < needed:
            last.end = max(last.start + minimum, limit - needed)
        if limit - last.end < needed:
            raise DemoBuildError(
                f"unit {k} ends its last stroke at {last.end:.3f} s, {limit - last.end:.3f} s "
                f"before the next unit: no room for a retraction and a preparation; raise the "
                "layout's min_unit_gap_s"
            )
        free.append(limit - last.end)
    return free


def _share_between_units(
    available_s: float, retraction_s: float, preparation_s: float, minimum: float, unit: int
) -> tuple[float, float]:
    """Retraction of one unit and preparation of the next within ``available_s``: as drawn if
    they leave a rest of :data:`REST_TARGET_S`, else both shrunk in proportion so that the rest
    is as close to it as possible (at least :data:`MIN_REST_S`).

    Raises:
        DemoBuildError: not even a minimal retraction, rest and preparation fit.
    """
    if retraction_s + preparation_s + REST_TARGET_S <= available_s:
        return retraction_s, preparation_s
    rest = max(MIN_REST_S, min(REST_TARGET_S, available_s - 2 * minimum))
    budget = available_s - rest
    share = retraction_s * budget / (retraction_s + preparation_s)
    retraction = min(max(minimum, share), budget - minimum)
    preparation = budget - retraction
    if preparation < minimum - TIME_EPSILON_S:
        raise DemoBuildError(
            f"unit {unit} leaves {available_s:.3f} s before the next unit: no room for a "
            "retraction, a rest and a preparation; raise the layout's min_unit_gap_s"
        )
    return retraction, preparation


def _options(
    gap: float, after_hold: bool, before_hold: bool, durations: PhaseDurations
) -> dict[Filling, float]:
    """Fillings allowed for a gap of ``gap`` seconds, with their preferences. An independent
    hold is always prepared (the hands travel to the held pose), so before an h-gesture only
    fillings ending in a preparation are allowed when the gap leaves room for one."""
    minimum = durations.min_phase_s
    if after_hold:
        options = dict(AFTER_HOLD_PREFERENCES)
    else:
        options = next(dict(table) for bound, table in FILLING_PREFERENCES if gap <= bound)
    if before_hold and gap >= minimum:
        options = {f: w for f, w in options.items() if f.value.endswith("prep")} or {
            Filling.EXTEND_PREP if after_hold else Filling.HOLD_PREP: 1.0
        }
    allowed = {
        Filling.NONE: gap <= NONE_MAX_GAP_S,
        Filling.PREP: minimum <= gap <= durations.preparation_s.high,
        Filling.HOLD: gap >= minimum,
        Filling.HOLD_PREP: gap >= 2 * minimum,
        Filling.EXTEND: True,
        Filling.EXTEND_PREP: gap >= 2 * minimum,
    }
    options = {f: w for f, w in options.items() if allowed[f]}
    if not options:
        options = {Filling.EXTEND if after_hold else Filling.NONE: 1.0}
    return options


def _choose_fillings(
    choices: list[dict[Filling | bool, float]], extra_target: int, rng: np.random.Generator
) -> list[Filling | bool]:
    """One option per decision, with exactly ``extra_target`` phases in total."""

    def phases(option: Filling | bool) -> int:
        return int(option) if isinstance(option, bool) else PHASES_OF[option]

    chosen: list[Filling | bool] = []
    for options in choices:
        keys = list(options)
        p = np.array([options[k] for k in keys])
        chosen.append(keys[int(rng.choice(len(keys), p=p / p.sum()))])
    total = sum(phases(c) for c in chosen)
    while total != extra_target:
        step = 1 if total < extra_target else -1
        best: tuple[float, int, Filling | bool] | None = None
        noise = rng.gumbel(size=len(choices))
        for index, options in enumerate(choices):
            current = chosen[index]
            for option, weight in options.items():
                if phases(option) - phases(current) != step:
                    continue
                loss = np.log(options[current]) - np.log(weight) + ADJUSTMENT_NOISE * noise[index]
                if best is None or loss < best[0]:
                    best = (float(loss), index, option)
        if best is None:
            raise DemoBuildError(
                f"cannot reach the phase count: {total} optional phases, {extra_target} wanted "
                "and no filling can change by one; adjust the gesture spacing or phase durations"
            )
        chosen[best[1]] = best[2]
        total += step
    return chosen


def time_units(
    units: Sequence[Sequence[PlannedGesture]],
    spec: SpeakerSpec,
    media_duration_s: float,
    rng: np.random.Generator,
) -> tuple[UnitTiming, ...]:
    """Phases of every gesture and unit with Table V's phase count (module docstring).

    Raises:
        DemoBuildError: the phase count cannot be reached, or two units leave no time for a
            retraction and a preparation.
    """
    durations = spec.phases
    minimum = durations.min_phase_s
    cores = [_cores(unit, spec, rng) for unit in units]
    room = _make_room_between_units(cores, media_duration_s, minimum)
    choices: list[dict[Filling | bool, float]] = []
    for unit_cores, free_s in zip(cores, room, strict=True):
        for previous, core in itertools.pairwise(unit_cores):
            options = _options(
                core.start - previous.end, previous.hold_gesture, core.hold_gesture, durations
            )
            choices.append(dict(options.items()))
        if not unit_cores[-1].hold_gesture and free_s >= _between_units_s(minimum) + minimum:
            choices.append({True: FINAL_HOLD_PREFERENCE, False: 1.0 - FINAL_HOLD_PREFERENCE})
        else:
            choices.append({False: 1.0})
    n_gestures = sum(len(u) for u in units)
    extra = spec.table_v.phases - n_gestures - 2 * len(units)
    fillings = iter(_choose_fillings(choices, extra, rng))

    first_preps = [draw_lognormal(rng, durations.preparation_s) for _ in cores]
    retractions = [draw_lognormal(rng, durations.retraction_s) for _ in cores]
    first_preps[0] = min(first_preps[0], cores[0][0].start)
    timed: list[UnitTiming] = []
    for k, unit_cores in enumerate(cores):
        gestures: list[GestureTiming] = []
        first = unit_cores[0]
        preparation: tuple[float, float] | None = (first.start - first_preps[k], first.start)
        for index, core in enumerate(unit_cores):
            hold: tuple[float, float] | None = None
            next_preparation: tuple[float, float] | None = None
            core_end = core.end
            if index + 1 < len(unit_cores):
                following = unit_cores[index + 1]
                filling = next(fillings)
                if filling is Filling.NONE:
                    following.start = core_end
                elif filling is Filling.PREP:
                    next_preparation = (core_end, following.start)
                elif filling is Filling.HOLD:
                    hold = (core_end, following.start)
                elif filling is Filling.EXTEND:
                    core_end = following.start
                else:
                    gap = following.start - core_end
                    prep = min(draw_lognormal(rng, durations.preparation_s), gap - minimum)
                    next_preparation = (following.start - prep, following.start)
                    if filling is Filling.HOLD_PREP:
                        hold = (core_end, following.start - prep)
                    else:
                        core_end = following.start - prep
            elif next(fillings) is True:
                hold = (core_end, core_end + draw_lognormal(rng, durations.hold_s))
            gestures.append(
                GestureTiming(
                    core.hold_gesture, preparation, (core.start, core_end), core.strokes, hold
                )
            )
            preparation = next_preparation
        next_start = cores[k + 1][0].start if k + 1 < len(cores) else None
        last = gestures[-1]
        limit = media_duration_s if next_start is None else next_start - _between_units_s(minimum)
        if last.hold is not None and last.hold[1] > limit:
            # A final hold that runs into the next unit is shortened first.
            gestures[-1] = GestureTiming(
                last.hold_gesture,
                last.preparation,
                last.core,
                last.stroke_count,
                (last.hold[0], max(last.hold[0] + minimum, limit)),
            )
        end = gestures[-1].end
        if next_start is None:
            retraction = min(retractions[k], media_duration_s - end)
        else:
            retraction, first_preps[k + 1] = _share_between_units(
                next_start - end, retractions[k], first_preps[k + 1], minimum, k
            )
        timed.append(UnitTiming(tuple(gestures), (end, end + retraction)))
    return tuple(timed)
