"""The face track of an ANVIL or ELAN file: eyebrow movements and blinks (AnnotatedCorpus 1.1).

The mapping's `eyebrows` spec finds a track (tier) such as `Face.eyebrows` or `brows`; each
element is one movement from onset to offset, its `kind` (`raise`, the default when the element
is empty, or `lower`; aliases such as "up" or "frown" in the mapping's `values.eyebrow_kind`),
and optionally its `amplitude` (a number from 0 to 1: the fraction of a full raise), `apex` and
`release` (absolute times in seconds inside the element). The `blinks` spec finds a track such
as `Face.blinks`; each element is one blink. ELAN gives attributes from child tiers
(`eyebrows.amplitude` or a child tier `amplitude`), ANVIL from `<attribute>`s.

A value that is not a number, a number out of its range, or a time outside its element is an
`AnnotationValueError` (422) naming the track and the element. A file with neither track has
no face track (`None`); a track that exists but is empty is an empty list (the speaker never
raised the brows), which is not the same.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from pydantic import ValidationError

from gesture_schemas.corpus_face import BlinkAnnotation, CorpusFaceTrack, EyebrowAnnotation
from nova.corpus.errors import AnnotationValueError
from nova.corpus.fields import field_value, vocabulary_value, where
from nova.corpus.mapping import TrackMapping, TrackSpec
from nova.corpus.tracks import RawElement, RawTrack

TIME_SLACK_S = 1e-3
"""Apex and release may lie this far outside their element (annotation tools round to 1 ms)."""
AMPLITUDE_RANGE = (0.0, 1.0)


def _number(
    track: RawTrack, element: RawElement, field: str, raw: str, what: str, valid: str
) -> float:
    try:
        value = float(raw)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise AnnotationValueError(
            f"In {where(track, element)}: {field} {raw!r} is not a number; {what} is {valid}.",
            track=track.name,
            element=element.ident,
            field=field,
            value=raw,
        )
    return value


def _amplitude(track: RawTrack, element: RawElement, raw: str) -> float:
    valid = "a number from 0 to 1 (the fraction of a full raise, e.g. 0.6)"
    value = _number(track, element, "amplitude", raw, "the amplitude", valid)
    low, high = AMPLITUDE_RANGE
    if not low <= value <= high:
        raise AnnotationValueError(
            f"In {where(track, element)}: amplitude {raw!r} is out of range; the amplitude is "
            f"{valid}.",
            track=track.name,
            element=element.ident,
            field="amplitude",
            value=raw,
        )
    return value


def _time_inside(track: RawTrack, element: RawElement, field: str, raw: str) -> float:
    valid = (
        f"an absolute time in seconds inside the element ({element.start_s:.3f}–"
        f"{element.end_s:.3f} s)"
    )
    value = _number(track, element, field, raw, f"the {field}", valid)
    if not element.start_s - TIME_SLACK_S <= value <= element.end_s + TIME_SLACK_S:
        raise AnnotationValueError(
            f"In {where(track, element)}: {field} {raw!r} s lies outside the element; the "
            f"{field} is {valid}.",
            track=track.name,
            element=element.ident,
            field=field,
            value=raw,
        )
    return min(max(value, element.start_s), element.end_s)


def _eyebrow(
    track: RawTrack, element: RawElement, spec: TrackSpec, mapping: TrackMapping
) -> EyebrowAnnotation:
    def raw(field: str) -> str | None:
        value = field_value(track, element, spec, mapping, field)
        return None if mapping.is_empty(value) else value

    kind_raw = raw("kind") or "raise"
    kind = vocabulary_value(track, element, spec, mapping, "kind", kind_raw)
    amplitude_raw, apex_raw, release_raw = raw("amplitude"), raw("apex"), raw("release")
    amplitude = None if amplitude_raw is None else _amplitude(track, element, amplitude_raw)
    apex = None if apex_raw is None else _time_inside(track, element, "apex", apex_raw)
    release = None if release_raw is None else _time_inside(track, element, "release", release_raw)
    if apex is not None and release is not None and release < apex:
        raise AnnotationValueError(
            f"In {where(track, element)}: release {release_raw!r} s comes before apex "
            f"{apex_raw!r} s; the brows reach their height (apex) before they begin to fall "
            "(release).",
            track=track.name,
            element=element.ident,
            field="release",
            value=release_raw,
        )
    try:
        return EyebrowAnnotation(
            start=element.start_s,
            end=element.end_s,
            kind=kind,  # resolved against the eyebrow_kind vocabulary: raise or lower
            amplitude=amplitude,
            apex=apex,
            release=release,
        )
    except ValidationError as error:  # times were checked above; kept as a safety net
        message = str(error.errors()[0]["msg"]).removeprefix("Value error, ")
        raise AnnotationValueError(
            f"In {where(track, element)}: {message}.", track=track.name, element=element.ident
        ) from None


def face_track(
    found: Mapping[str, RawTrack], mapping: TrackMapping, keys: tuple[str, str]
) -> CorpusFaceTrack | None:
    """The face track from the file's eyebrow and blink tracks (`found` by `keys`), or None.

    Raises:
        AnnotationValueError: a bad kind, amplitude, apex or release (names track, element).
    """
    eyebrow_key, blink_key = keys
    eyebrow_track, blink_track = found.get(eyebrow_key), found.get(blink_key)
    if eyebrow_track is None and blink_track is None:
        return None
    eyebrows = None
    if eyebrow_track is not None:
        spec = mapping.specs("eyebrows")[0]
        eyebrows = tuple(_eyebrow(eyebrow_track, e, spec, mapping) for e in eyebrow_track.elements)
    blinks = None
    if blink_track is not None:
        blinks = tuple(BlinkAnnotation(start=e.start_s, end=e.end_s) for e in blink_track.elements)
    return CorpusFaceTrack(
        eyebrows=eyebrows,
        blinks=blinks,
        eyebrow_track=None if eyebrow_track is None else eyebrow_track.name[:200],
        blink_track=None if blink_track is None else blink_track.name[:200],
    )
