"""Re-creation (paper §1, Fig. 2 bottom path; §4.1, §7): an annotated segment to a GestureScript.

The annotated gestures of every unit overlapping [start_s, end_s) become the script, unchanged
in what the annotation says:

* lexeme, handedness, trajectory as annotated; handshape is the lexeme's default in NOVA's
  gesture lexicon (`nova/data/gesture_lexicon.json`, §5.2.2; handshape is not annotated, §4.1.2),
  `open-rlx` for a lexeme the lexicon lacks;
* positions: location 1 is the stroke start (or the independent hold's position), location 2 the
  stroke end; hand separation divided by shoulder width (2H only); without location 2 the stroke
  ends where it starts (noted in the gesture's provenance);
* timing from the phase track (`nova.profile.gestures`): gesture start/end are its first and last
  non-retraction phase, the main stroke is the first part of the first stroke phase, after-strokes
  end at the equal divisions of multi-stroke phases, holds as annotated;
* phase structure from the phases; shapes the script cannot express are mapped and noted: a
  pre-stroke hold becomes part of the preparation, an independent hold without preparation gets
  a zero-length one (prep+hold starting at the hold);
* units and retraction poses from the unit track; the retraction starts at the unit's annotated
  retraction phase, else at the end of its last gesture; a unit without a pose (video ends
  mid-unit) retracts to at-side (noted).

Times: with `time_origin="segment"` (default) every time is shifted so that the script starts at
t0 = the earliest of start_s, the selected units' starts and the start of the first word
overlapping the range; `"corpus"` keeps corpus times. The script's words are the corpus words
overlapping the window [t0, t1], t1 the latest of end_s, the selected units' ends and the end of
the last word overlapping the range. Every gesture's provenance says `source="recreated"`,
`sample_choice="annotated"` and `sample` = the phrase's corpus index (= its GestureDB index).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from importlib.metadata import version
from typing import Literal

from pydantic import ValidationError

from gesture_schemas.corpus import AnnotatedCorpus, PhaseAnnotation, PhaseKind
from gesture_schemas.enums import Handshape, PhaseStructure, RestPose
from gesture_schemas.position import Position
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import (
    Generator,
    Gesture,
    GestureScript,
    GestureUnit,
    Hold,
    Provenance,
    Retraction,
    Stroke,
)
from gesture_schemas.speech import Word
from nova.profile.builder import corpus_sha256
from nova.profile.errors import ProfileBuildError
from nova.profile.gesture_db import affiliate_text, normalized_position
from nova.profile.gestures import TIME_SLACK_S, AnnotatedGesture, annotated_gestures
from service_common.domain_errors import DomainError

GENERATOR_NAME = "nova-recreation"
FALLBACK_HANDSHAPE = Handshape.OPEN_RELAXED
"""Handshape for a lexeme NOVA's gesture lexicon lacks (the paper's appendix default)."""
DEFAULT_RETRACTION = RestPose.AT_SIDE
"""Pose for a unit whose retraction is not annotated (the video ends mid-unit, §4.1.2)."""
TimeOrigin = Literal["segment", "corpus"]


class RecreationError(DomainError):
    """The segment cannot be re-created (bad range, incomplete annotation)."""


def default_handshape(lexeme: str) -> tuple[Handshape, str | None]:
    """(handshape, note): the lexicon default of `lexeme`, else FALLBACK_HANDSHAPE and why."""
    from nova.planner.lexicon import gesture_lexicon

    lexicon = gesture_lexicon()
    if lexeme in lexicon:
        return lexicon.default(lexeme), None
    return (
        FALLBACK_HANDSHAPE,
        f"lexeme not in NOVA's gesture lexicon: handshape {FALLBACK_HANDSHAPE}",
    )


def recreate(
    corpus: AnnotatedCorpus,
    *,
    start_s: float,
    end_s: float,
    speaker_profile: GestureProfile | None = None,
    time_origin: TimeOrigin = "segment",
) -> GestureScript:
    """The GestureScript re-creating the annotated units overlapping [start_s, end_s).

    `speaker_profile` (optional) names the script's speaker and, when it was built from this
    very corpus (same corpus SHA-256), supplies each gesture's semantic tag from its GestureDB.
    Raises RecreationError.
    """
    _check_range(corpus, start_s, end_s)
    if not corpus.units:
        raise RecreationError(
            "The corpus has no unit track; re-creation reproduces g-units and needs it."
        )
    try:
        gestures = annotated_gestures(corpus)
    except ProfileBuildError as error:
        raise RecreationError(error.detail) from None
    selected = [k for k, u in enumerate(corpus.units) if u.start < end_s and u.end > start_s]
    by_unit: dict[int, list[AnnotatedGesture]] = {}
    for g in gestures:
        if g.unit_index is not None:
            by_unit.setdefault(g.unit_index, []).append(g)
    t0, t1 = _window(corpus, selected, start_s, end_s, by_unit)
    offset = t0 if time_origin == "segment" else 0.0
    tags = _profile_tags(corpus, speaker_profile)
    retractions = _RetractionPhases(corpus)
    units = tuple(_unit(corpus, k, by_unit.get(k, []), offset, tags, retractions) for k in selected)
    words = tuple(
        Word(text=w.text, start=w.start - offset, end=w.end - offset)
        for w in corpus.words
        if w.start >= t0 - TIME_SLACK_S and w.end <= t1 + TIME_SLACK_S
    )
    try:
        return GestureScript(
            speaker=speaker_profile.speaker if speaker_profile else corpus.speaker,
            generator=Generator(name=GENERATOR_NAME, version=version("nova")),
            language=corpus.language,
            duration=t1 - offset,
            words=words,
            units=units,
        )
    except ValidationError as error:
        raise RecreationError(
            f"The re-created script is invalid: {error.errors()[0]['msg']}"
        ) from None


def _check_range(corpus: AnnotatedCorpus, start_s: float, end_s: float) -> None:
    if not (math.isfinite(start_s) and math.isfinite(end_s)) or start_s < 0 or end_s <= start_s:
        raise RecreationError(
            f"The range [{start_s}, {end_s}) s is not valid: need finite 0 <= start < end."
        )
    if start_s >= corpus.media_duration:
        raise RecreationError(
            f"The range starts at {start_s} s, after the corpus ends "
            f"({corpus.media_duration} s); choose a range within [0, {corpus.media_duration}] s."
        )


def _window(
    corpus: AnnotatedCorpus,
    selected: Sequence[int],
    start_s: float,
    end_s: float,
    by_unit: Mapping[int, Sequence[AnnotatedGesture]],
) -> tuple[float, float]:
    """[t0, t1]: the range, its units, the words overlapping it and the lexical affiliates of
    the units' gestures (an affiliate may begin before its unit; its words must be in the
    script, and its trigger time must not fall before the script's start)."""
    starts = [start_s, *(corpus.units[k].start for k in selected)]
    ends = [end_s, *(corpus.units[k].end for k in selected)]
    for k in selected:
        for g in by_unit.get(k, ()):
            span = g.phrase.lexical_affiliate
            if span is not None:
                starts.append(corpus.words[span.start_word].start)
                ends.append(corpus.words[span.end_word - 1].end)
    overlapping = [w for w in corpus.words if w.start < end_s and w.end > start_s]
    if overlapping:
        starts.append(overlapping[0].start)
        ends.append(overlapping[-1].end)
    return min(starts), max(ends)


def _profile_tags(corpus: AnnotatedCorpus, profile: GestureProfile | None) -> dict[int, str | None]:
    if profile is None or profile.provenance.corpus_sha256 != corpus_sha256(corpus):
        return {}
    return {sample.index: sample.semantic_tag for sample in profile.gesture_db}


def _position(
    location: Position | None, separation: float | None, g: AnnotatedGesture
) -> Position | None:
    if location is None:
        return None
    try:
        return normalized_position(
            location, separation, g.phrase.shoulder_width, g.phrase.handedness, g.describe()
        )
    except ProfileBuildError as error:
        raise RecreationError(error.detail) from None


def _gesture(
    corpus: AnnotatedCorpus, g: AnnotatedGesture, offset: float, tags: dict[int, str | None]
) -> Gesture:
    phrase = g.phrase
    notes: list[str] = []
    handshape, note = default_handshape(phrase.lexeme)
    if note:
        notes.append(note)
    start_position = _position(phrase.location_1, phrase.hand_separation_1, g)
    if start_position is None:
        raise RecreationError(
            f"{g.describe()} has no location 1; re-creation needs the position at the start of "
            "the stroke or hold (Table IV)."
        )
    structure = g.phase_structure
    if structure is None:
        if g.kind == "h":
            structure = PhaseStructure.PREP_HOLD
            notes.append("independent hold without preparation: zero-length preparation")
        else:
            hold = g.hold_start_s is not None
            structure = PhaseStructure.PREP_STROKE_HOLD if hold else PhaseStructure.PREP_STROKE
            notes.append("pre-stroke hold folded into the preparation")
    stroke: Stroke | None = None
    hold_part: Hold | None = None
    span = phrase.lexical_affiliate
    affiliate_end = corpus.words[span.end_word - 1].end if span else None
    if g.kind == "s":
        assert g.main_stroke_start_s is not None and g.main_stroke_end_s is not None
        end_position = _position(phrase.location_2, phrase.hand_separation_2, g)
        if end_position is None:
            end_position = start_position
            notes.append("location 2 not annotated: the stroke ends at location 1")
        stroke = Stroke(
            end=g.main_stroke_end_s - offset,
            duration=g.main_stroke_end_s - g.main_stroke_start_s,
            count=g.stroke_count,
            after_stroke_ends=tuple(t - offset for t in g.stroke_ends_s[1:]),
            trajectory=phrase.trajectory,
            start_position=start_position,
            end_position=end_position,
        )
        if g.hold_start_s is not None and g.hold_end_s is not None:
            hold_part = Hold(start=g.hold_start_s - offset, duration=g.hold_end_s - g.hold_start_s)
    else:
        assert g.hold_start_s is not None and g.hold_end_s is not None
        hold_part = Hold(
            start=g.hold_start_s - offset,
            duration=g.hold_end_s - g.hold_start_s,
            position=start_position,
        )
    stroke_end_offset = (
        g.main_stroke_end_s - affiliate_end
        if g.main_stroke_end_s is not None and affiliate_end is not None
        else None
    )
    return Gesture(
        lexeme=phrase.lexeme,
        handedness=phrase.handedness,
        handshape=handshape,
        phase_structure=structure,
        start=g.start_s - offset,
        end=g.end_s - offset,
        stroke=stroke,
        hold=hold_part,
        provenance=Provenance(
            source="recreated",
            trigger_words=affiliate_text(corpus, g),
            trigger_start=corpus.words[span.start_word].start - offset if span else None,
            trigger_end=affiliate_end - offset if affiliate_end is not None else None,
            semantic_tag=tags.get(g.index),
            sample=g.index,
            sample_choice="annotated",
            stroke_end_offset=stroke_end_offset,
            note="; ".join(notes)[:500] or None,
        ),
    )


class _RetractionPhases:
    """The corpus's retraction phases indexed by midpoint, for one bisection per unit."""

    def __init__(self, corpus: AnnotatedCorpus) -> None:
        phases = [p for p in corpus.phases if p.kind is PhaseKind.RETRACTION]
        # Sorted by midpoint (a JSON corpus may have overlapping phases, whose midpoints need
        # not follow their start order); each entry remembers its corpus order.
        self._by_mid = sorted(((p.start + p.end) / 2, order, p) for order, p in enumerate(phases))
        self._mids_s = [mid for mid, _, _ in self._by_mid]

    def starting_after(
        self, unit_start_s: float, unit_end_s: float, after_s: float
    ) -> list[PhaseAnnotation]:
        """Retraction phases whose midpoint lies in the unit and that start at or after
        `after_s` (all with slack `TIME_SLACK_S`), in corpus order."""
        low = bisect.bisect_left(self._mids_s, unit_start_s - TIME_SLACK_S)
        high = bisect.bisect_right(self._mids_s, unit_end_s + TIME_SLACK_S)
        inside = sorted(self._by_mid[low:high], key=lambda entry: entry[1])
        return [p for _, _, p in inside if p.start >= after_s - TIME_SLACK_S]


def _unit(
    corpus: AnnotatedCorpus,
    k: int,
    gestures: Sequence[AnnotatedGesture],
    offset: float,
    tags: dict[int, str | None],
    retractions: _RetractionPhases,
) -> GestureUnit:
    unit = corpus.units[k]
    where = f"units[{k}] ({unit.start:.3f}–{unit.end:.3f} s)"
    if not gestures:
        raise RecreationError(f"{where} contains no gesture phrase; a unit needs one (§3, rule 6).")
    built = [_gesture(corpus, g, offset, tags) for g in gestures]
    last_end = max(g.end_s for g in gestures)
    retraction_phases = retractions.starting_after(unit.start, unit.end, last_end)
    retraction_start = retraction_phases[0].start if retraction_phases else last_end
    pose = unit.retraction
    if pose is None:
        pose = DEFAULT_RETRACTION
        last = built[-1]
        note = "; ".join(
            n for n in (last.provenance.note, f"unit retraction not annotated: {pose}") if n
        )
        built[-1] = last.model_copy(
            update={"provenance": last.provenance.model_copy(update={"note": note[:500]})}
        )
    try:
        return GestureUnit(
            gestures=tuple(built),
            retraction=Retraction(pose=pose, start=max(retraction_start, last_end) - offset),
        )
    except ValidationError as error:
        reason = str(error.errors()[0]["msg"]).removeprefix("Value error, ")
        raise RecreationError(f"{where} cannot be re-created: {reason}") from None
