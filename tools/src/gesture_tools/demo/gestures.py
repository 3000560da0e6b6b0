"""The gesture tracks of a demo corpus: units, gestures (phrases) and phases (§4.1.2, Fig. 6).

The steps, each in its own module, all drawing from the one seeded Generator in this order:

1. :mod:`~gesture_tools.demo.slots` — candidate affiliates: tag spans whose tag a lexeme
   accepts.
2. :mod:`~gesture_tools.demo.layout` — Table I's unit sizes in random order, spread over the
   speech.
3. :mod:`~gesture_tools.demo.lexemes` — Table II's lexeme counts fitted to the slots' tags.
   While the slots cannot host the counts (:mod:`~gesture_tools.demo.matching`),
   :mod:`~gesture_tools.demo.repair` swaps a slot no lexeme can take for a nearby one the
   bottleneck needs (at most :data:`MAX_REPAIRS` swaps); if no swap is possible, the weights
   of its tags are raised by :data:`BOOST` and the layout is drawn again (same seeds, so
   deterministic); if the boosted layout no longer fits the text, the boost is softened. At
   most :data:`MAX_LAYOUT_ATTEMPTS` layouts.
4. :mod:`~gesture_tools.demo.handedness` — the Fig. 9 chain conditioned on the lexemes.
5. Per gesture: s- or h-gesture, number of strokes (``strokes_mean``), and the anchor words —
   the affiliate, or with ``focus_sync_probability`` the focus of its utterance when that keeps
   the gestures in order (§5.2.1's copy "on the nearest focus").
6. :mod:`~gesture_tools.demo.phases` — phases with Table V's count;
   :mod:`~gesture_tools.demo.forms` — positions; :mod:`~gesture_tools.demo.retraction` — rest
   poses by the gap to the next unit.
"""

from __future__ import annotations

import bisect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from gesture_schemas.corpus import PhaseAnnotation, PhaseKind, PhraseAnnotation, UnitAnnotation
from gesture_schemas.enums import Handedness, InformationKind
from gesture_schemas.position import Position
from gesture_schemas.speech import InformationSpan, Utterance, Word, WordSpan
from gesture_tools.demo.errors import DemoBuildError
from gesture_tools.demo.forms import GestureForm, draw_form
from gesture_tools.demo.handedness import sample_handedness
from gesture_tools.demo.layout import UnitLayout, layout_units, slot_weights
from gesture_tools.demo.lexemes import assign_lexemes
from gesture_tools.demo.matching import max_matching
from gesture_tools.demo.phases import GestureTiming, PlannedGesture, UnitTiming, time_units
from gesture_tools.demo.repair import swap_in_slot
from gesture_tools.demo.retraction import draw_retraction_pose
from gesture_tools.demo.sampling import draw_stroke_count
from gesture_tools.demo.slots import AffiliateSlot, affiliate_slots
from gesture_tools.demo.spec import LexemeForm, SpeakerSpec
from nova.speech.protocols import TagSpanLike

MAX_LAYOUT_ATTEMPTS = 40
MAX_REPAIRS = 60
BOOST = 3.0
TIME_DECIMALS = 3


@dataclass(frozen=True)
class GestureTracks:
    """The three gesture tracks and what the generator did to meet its targets.

    Attributes:
        layout_attempts: layouts drawn until the lexeme counts fitted.
        gap_scale: the rest scale α of the accepted layout.
        focus_synced: gestures timed on the focus rather than on their affiliate.
    """

    phases: tuple[PhaseAnnotation, ...]
    phrases: tuple[PhraseAnnotation, ...]
    units: tuple[UnitAnnotation, ...]
    layout_attempts: int
    gap_scale: float
    focus_synced: int


def _ms(value: float) -> float:
    return round(value, TIME_DECIMALS)


def _boost(
    slots: Sequence[AffiliateSlot],
    short: Mapping[str, int],
    affinity: Mapping[str, Mapping[str, float]],
    factor: float,
) -> np.ndarray:
    """Factor per slot, shape ``(M,)``: ``factor`` for tags of the lexemes that lacked slots."""
    boosted = {tag for lexeme in short for tag in affinity[lexeme]}
    return np.array([factor if s.tag in boosted else 1.0 for s in slots])


def _fit_lexemes(
    slots: Sequence[AffiliateSlot],
    spec: SpeakerSpec,
    affinity: Mapping[str, Mapping[str, float]],
    rng: np.random.Generator,
) -> tuple[UnitLayout, tuple[str, ...], int]:
    sizes = [int(s) for s in rng.permutation(np.array(spec.unit_size_list))]
    weights = slot_weights(slots, spec.lexeme_counts, affinity, spec.layout.theme_weight)
    layout_seed, lexeme_seed = (int(x) for x in rng.integers(2**62, size=2))
    short: dict[str, int] = {}
    accepted_weights: np.ndarray | None = None
    boost = BOOST
    for attempt in range(1, MAX_LAYOUT_ATTEMPTS + 1):
        try:
            layout = layout_units(
                slots,
                sizes,
                weights,
                spec.layout,
                spec.phases,
                spec.table_v.duration_s,
                np.random.default_rng(layout_seed),
            )
        except DemoBuildError:
            if accepted_weights is None:
                raise
            # The boost spread the units too far: retry from the last fitting weights with a
            # gentler boost.
            boost = float(np.sqrt(boost))
            weights = accepted_weights * _boost(slots, short, affinity, boost)
            continue
        units = layout.units
        for _ in range(MAX_REPAIRS):
            flat = [i for unit in units for i in unit]
            matching = max_matching([slots[i].tag for i in flat], spec.lexeme_counts, affinity)
            short = dict(matching.deficit)
            if not short:
                break
            removable = {i for i, lex in zip(flat, matching.lexeme_of, strict=True) if lex is None}
            repaired = swap_in_slot(units, slots, removable, matching.wanted_tags, spec.layout)
            if repaired is None:
                break
            units = repaired
        if short:
            accepted_weights = weights
            boost = BOOST
            weights = weights * _boost(slots, short, affinity, boost)
            continue
        tags = [slots[i].tag for unit in units for i in unit]
        lexemes = assign_lexemes(
            tags, spec.lexeme_counts, affinity, np.random.default_rng(lexeme_seed)
        )
        layout = UnitLayout(units, layout.gap_scale)
        return layout, lexemes, attempt
    raise DemoBuildError(
        f"{spec.corpus_id}: after {MAX_LAYOUT_ATTEMPTS} layouts the lexemes {short} still lack "
        "slots with fitting tags; add tags to lexeme_tags.json or words with those tags to the text"
    )


def _anchors(
    gesture_slots: Sequence[AffiliateSlot],
    words: Sequence[Word],
    utterances: Sequence[Utterance],
    information: Sequence[InformationSpan],
    spec: SpeakerSpec,
    rng: np.random.Generator,
) -> tuple[list[tuple[float, float]], int]:
    """(start, end) of the words each gesture is timed on, and how many use the focus."""
    utterance_starts = [u.start_word for u in utterances]
    focus_of: dict[int, InformationSpan] = {}
    for span in information:
        if span.kind is InformationKind.FOCUS:
            u = bisect.bisect_right(utterance_starts, span.start_word) - 1
            focus_of.setdefault(u, span)
    anchors = [(s.start_s, s.end_s) for s in gesture_slots]
    synced = 0
    spacing = spec.layout.gesture_spacing_s.low
    for i, slot in enumerate(gesture_slots):
        if rng.random() >= spec.layout.focus_sync_probability:
            continue
        focus = focus_of.get(bisect.bisect_right(utterance_starts, slot.start_word) - 1)
        if focus is None or (focus.start_word < slot.end_word and slot.start_word < focus.end_word):
            continue
        start, end = words[focus.start_word].start, words[focus.end_word - 1].end
        after_previous = i == 0 or end >= anchors[i - 1][1] + spacing
        before_next = i + 1 == len(anchors) or end <= anchors[i + 1][1] - spacing
        if after_previous and before_next:
            anchors[i] = (start, end)
            synced += 1
    return anchors, synced


def _co_occurrence(
    words: Sequence[Word], starts: Sequence[float], core: tuple[float, float]
) -> WordSpan:
    """The words overlapping the core phase; the nearest word if it falls in a pause."""
    lo = bisect.bisect_right(starts, core[0]) - 1
    lo = max(lo, 0)
    if words[lo].end <= core[0] and lo + 1 < len(words):
        lo += 1
    hi = lo
    while hi < len(words) and words[hi].start < core[1]:
        hi += 1
    if hi == lo:
        hi = lo + 1
    return WordSpan(start_word=lo, end_word=min(hi, len(words)))


def _phases(timing: GestureTiming) -> list[PhaseAnnotation]:
    phases: list[PhaseAnnotation] = []
    if timing.preparation:
        phases.append(
            PhaseAnnotation(
                kind=PhaseKind.PREPARATION,
                start=_ms(timing.preparation[0]),
                end=_ms(timing.preparation[1]),
            )
        )
    phases.append(
        PhaseAnnotation(
            kind=PhaseKind.HOLD if timing.hold_gesture else PhaseKind.STROKE,
            start=_ms(timing.core[0]),
            end=_ms(timing.core[1]),
            stroke_count=timing.stroke_count,
        )
    )
    if timing.hold:
        phases.append(
            PhaseAnnotation(kind=PhaseKind.HOLD, start=_ms(timing.hold[0]), end=_ms(timing.hold[1]))
        )
    return phases


def generate_gesture_tracks(
    spec: SpeakerSpec,
    words: Sequence[Word],
    utterances: Sequence[Utterance],
    information: Sequence[InformationSpan],
    tags: Sequence[TagSpanLike],
    affinity: Mapping[str, Mapping[str, float]],
    forms: Mapping[str, LexemeForm],
    rng: np.random.Generator,
) -> GestureTracks:
    """Units, gestures and phases for one speaker (module docstring).

    Raises:
        DemoBuildError: a target cannot be met with this text, tagging and seed.
    """
    missing = sorted(set(spec.lexeme_counts) - set(affinity))
    if missing:
        raise DemoBuildError(f"lexeme_tags.json has no tags for {missing}")
    accepted = {tag: 1.0 for lexeme in spec.lexeme_counts for tag in affinity[lexeme]}
    slots = affiliate_slots(words, tags, information, accepted)
    layout, lexemes, attempts = _fit_lexemes(slots, spec, affinity, rng)
    tendency = {lexeme: forms[lexeme].handedness for lexeme in spec.lexeme_counts}
    hands = sample_handedness(lexemes, spec.handedness, tendency, rng)
    gesture_slots = [slots[i] for unit in layout.units for i in unit]
    anchors, synced = _anchors(gesture_slots, words, utterances, information, spec, rng)

    planned: list[list[PlannedGesture]] = []
    index = 0
    for unit in layout.units:
        planned.append([])
        for _ in unit:
            lexeme = lexemes[index]
            hold = bool(rng.random() < forms[lexeme].hold_gesture)
            strokes = 1 if hold else draw_stroke_count(rng, spec.strokes_for(lexeme))
            planned[-1].append(PlannedGesture(hold, strokes, *anchors[index]))
            index += 1
    timed: tuple[UnitTiming, ...] = time_units(planned, spec, spec.table_v.duration_s, rng)

    starts = [w.start for w in words]
    phases: list[PhaseAnnotation] = []
    phrases: list[PhraseAnnotation] = []
    units: list[UnitAnnotation] = []
    index = 0
    for k, unit_timing in enumerate(timed):
        previous_end: Position | None = None
        for timing in unit_timing.gestures:
            lexeme, hand, slot = lexemes[index], hands[index], gesture_slots[index]
            form: GestureForm = draw_form(
                forms[lexeme],
                hand,
                timing.hold_gesture,
                None if timing.preparation else previous_end,
                spec.shoulder_width_screen,
                rng,
            )
            previous_end = form.location_2 or form.location_1
            phases.extend(_phases(timing))
            phrases.append(
                PhraseAnnotation(
                    start=_ms(timing.start),
                    end=_ms(timing.end),
                    lexeme=lexeme,
                    handedness=Handedness(hand),
                    lexical_affiliate=WordSpan(start_word=slot.start_word, end_word=slot.end_word),
                    co_occurrence=_co_occurrence(
                        words, starts, (_ms(timing.core[0]), _ms(timing.core[1]))
                    ),
                    trajectory=form.trajectory,
                    location_1=form.location_1,
                    location_2=form.location_2,
                    shoulder_width=form.shoulder_width,
                    hand_separation_1=form.hand_separation_1,
                    hand_separation_2=form.hand_separation_2,
                )
            )
            index += 1
        phases.append(
            PhaseAnnotation(
                kind=PhaseKind.RETRACTION,
                start=_ms(unit_timing.retraction[0]),
                end=_ms(unit_timing.retraction[1]),
            )
        )
        following = timed[k + 1].start if k + 1 < len(timed) else spec.table_v.duration_s
        pose = draw_retraction_pose(following - unit_timing.end, spec.retraction, rng)
        units.append(
            UnitAnnotation(start=_ms(unit_timing.start), end=_ms(unit_timing.end), retraction=pose)
        )
    return GestureTracks(
        tuple(phases), tuple(phrases), tuple(units), attempts, layout.gap_scale, synced
    )
