"""From a `RawDocument` (ANVIL or ELAN) and a track mapping to an `AnnotatedCorpus`.

Rules, in the order they are applied:

* Each track spec of the mapping finds its track by name; every required spec that finds none
  is listed in one `MissingTrackError` together with the file's track names.
* Within a track, elements must be in time order and must not overlap (ANVIL and ELAN both
  forbid overlap on one track); slack `TIME_SLACK_S`.
* Words come from the word track in order. Every other track element covers the words whose
  midpoint lies inside its interval (slack `TIME_SLACK_S`); an utterance, information span or
  monologue segment covering no word is an error.
* A phrase's lexical affiliate and co-occurrence are links to words, read by `links.parse_link`.
* Gesture phases and phrases keep their own times; the builder associates them by time.
* Positions: a location is present when any of its four dimensions is annotated; then height,
  distance and radial are required and the inclination defaults to `normal` (Table III).
* The optional face track (eyebrows, blinks) is read by `nova.corpus.face`; a corpus with one
  is AnnotatedCorpus 1.1.
* Errors name the track, the element (ANVIL `index`, ELAN annotation id), its times, and what
  would be valid.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from pydantic import ValidationError

from gesture_schemas.corpus import (
    ANNOTATED_CORPUS_FACE_VERSION,
    ANNOTATED_CORPUS_VERSION,
    SPEAKER_ID_PATTERN,
    AnnotatedCorpus,
    CorpusSource,
    PhaseAnnotation,
    PhaseKind,
    PhraseAnnotation,
    UnitAnnotation,
)
from gesture_schemas.enums import (
    Distance,
    Handedness,
    Height,
    Inclination,
    InformationKind,
    MonologueLabel,
    Radial,
    RestPose,
    Trajectory,
)
from gesture_schemas.position import Position
from gesture_schemas.speech import InformationSpan, MonologueSegment, Utterance, Word, WordSpan
from nova.corpus.errors import (
    AnnotationValueError,
    CorpusStructureError,
    CorpusValidationError,
    MissingTrackError,
    TimeOrderError,
)
from nova.corpus.face import face_track
from nova.corpus.fields import field_value as _field
from nova.corpus.fields import vocabulary_value as _vocabulary_value
from nova.corpus.fields import where as _where
from nova.corpus.links import WordIndex, parse_link
from nova.corpus.mapping import (
    LOCATION_DIMENSIONS,
    TrackMapping,
    TrackSpec,
    canonical_name,
)
from nova.corpus.tracks import RawDocument, RawElement, RawTrack

TIME_SLACK_S = 1e-3
"""Annotation tools store times to the millisecond; overlaps and containment allow this slack."""
MAX_STROKE_COUNT = 50
_SPEAKER_RE = re.compile(SPEAKER_ID_PATTERN)
_LANGUAGE_RE = re.compile(r"^[a-z]{2}(-[A-Z]{2})?$")


@dataclass(frozen=True)
class ImportOptions:
    """What the file may not say itself; values given here win over the file's."""

    speaker: str | None = None
    language: str | None = None
    media_duration_s: float | None = None
    file_name: str | None = None


def assemble_corpus(
    document: RawDocument, mapping: TrackMapping, options: ImportOptions | None = None
) -> AnnotatedCorpus:
    """Apply `mapping` to `document`; raises CorpusImportError subclasses only."""
    options = options or ImportOptions()
    found = _find_tracks(document, mapping)
    for track in found.values():
        _check_time_order(track)
    words_track = found[_key("words", 0)]
    words = _words(words_track, mapping.specs("words")[0], mapping)
    index = WordIndex(words, words_track, {t.name: t for t in document.tracks})
    utterances = tuple(
        Utterance(start_word=span.start_word, end_word=span.end_word)
        for span in _spans(found, "utterances", mapping, index)
    )
    information = _information(found, mapping, index)
    monologue = _monologue(found, mapping, index)
    phases = _phases(found, mapping)
    phrases = _phrases(found, mapping, index)
    units = _units(found, mapping)
    face = face_track(found, mapping, (_key("eyebrows", 0), _key("blinks", 0)))
    speaker = _speaker(document, options)
    language = _language(document, options)
    duration = _duration(document, options)
    try:
        return AnnotatedCorpus(
            schema_version=ANNOTATED_CORPUS_VERSION
            if face is None
            else ANNOTATED_CORPUS_FACE_VERSION,
            speaker=speaker,
            language=language,
            media_duration=duration,
            source=CorpusSource(
                format=document.format,
                file_name=(options.file_name or None) and options.file_name[:255],
                mapping=mapping.name,
            ),
            words=words,
            utterances=utterances,
            information_structure=information,
            monologue_segments=monologue,
            phases=phases,
            phrases=phrases,
            units=units,
            face=face,
        )
    except ValidationError as error:
        raise validation_problem(error, "The imported corpus") from None


def validation_problem(error: ValidationError, what: str) -> CorpusValidationError:
    """A CorpusValidationError listing pydantic's failures by JSON pointer."""
    from gesture_schemas.problem import FieldError

    fields = tuple(
        FieldError(
            pointer="".join(f"/{part}" for part in item["loc"]),
            detail=str(item["msg"]).removeprefix("Value error, "),
        )
        for item in error.errors()
    )
    shown = "; ".join(f"{f.pointer or '(top)'}: {f.detail}" for f in fields[:3])
    more = len(fields) - 3
    return CorpusValidationError(
        f"{what} fails validation: {shown}" + (f"; and {more} more" if more > 0 else "") + ".",
        errors=fields,
    )


def _key(role: str, k: int) -> str:
    return f"{role}#{k}"


def _find_tracks(document: RawDocument, mapping: TrackMapping) -> dict[str, RawTrack]:
    by_exact = {track.name: track for track in document.tracks}
    by_canonical: dict[str, list[RawTrack]] = {}
    for track in document.tracks:
        by_canonical.setdefault(canonical_name(track.name), []).append(track)
    found: dict[str, RawTrack] = {}
    missing: list[TrackSpec] = []
    roles_seen: dict[str, int] = {}
    for spec in mapping.tracks:
        k = roles_seen.get(spec.role, 0)
        roles_seen[spec.role] = k + 1
        matched = _match(spec, by_exact, by_canonical)
        if matched is not None:
            found[_key(spec.role, k)] = matched
        elif spec.required:
            missing.append(spec)
    if missing:
        required = [f"{spec.role} ({' | '.join(spec.names)})" for spec in missing]
        names = document.track_names()
        raise MissingTrackError(
            f"The {document.format.upper()} file lacks required track(s): "
            + "; ".join(required)
            + f". The file's tracks are: {', '.join(names) if names else 'none'}. "
            f"If your tracks are named differently, pass a mapping file (nova profile build "
            f"--mapping FILE, or a 'mapping' part in the upload) shaped like "
            f"nova/data/mappings/default.json ('{mapping.name}' was used).",
            required=[spec.role for spec in missing],
            found=names,
            accepted_names={spec.role: list(spec.names) for spec in missing},
            mapping=mapping.name,
        )
    return found


def _match(
    spec: TrackSpec, by_exact: Mapping[str, RawTrack], by_canonical: Mapping[str, list[RawTrack]]
) -> RawTrack | None:
    for name in spec.names:
        if name in by_exact:
            return by_exact[name]
        candidates = by_canonical.get(canonical_name(name), [])
        if len(candidates) == 1:
            return candidates[0]
        if len(candidates) > 1:
            raise CorpusStructureError(
                f"Track name {name!r} (role {spec.role}) matches several tracks when case is "
                f"ignored: {', '.join(t.name for t in candidates)}; name one exactly in a mapping."
            )
    return None


def _check_time_order(track: RawTrack) -> None:
    for element in track.elements:
        for t in (element.start_s, element.end_s):
            if not math.isfinite(t) or t < 0:
                raise TimeOrderError(
                    f"In {_where(track, element)} a time is not a finite number >= 0 s."
                )
        if element.end_s < element.start_s:
            raise TimeOrderError(
                f"In {_where(track, element)} the element ends before it starts.",
                track=track.name,
                element=element.ident,
            )
    for previous, current in zip(track.elements, track.elements[1:], strict=False):
        if current.start_s < previous.start_s:
            raise TimeOrderError(
                f"Times out of order on track {track.name!r}: element {current.ident} starts at "
                f"{current.start_s:.3f} s, before element {previous.ident} "
                f"({previous.start_s:.3f} s) that precedes it; elements must be in time order.",
                track=track.name,
                element=current.ident,
                time_s=current.start_s,
            )
        if current.start_s < previous.end_s - TIME_SLACK_S:
            raise TimeOrderError(
                f"Elements overlap on track {track.name!r}: element {current.ident} starts at "
                f"{current.start_s:.3f} s, before element {previous.ident} ends at "
                f"{previous.end_s:.3f} s; elements of one track must not overlap.",
                track=track.name,
                element=current.ident,
                time_s=current.start_s,
            )


def _missing(
    track: RawTrack, element: RawElement, spec: TrackSpec, fields: Sequence[str]
) -> AnnotationValueError:
    looked = "; ".join(
        f"{field}: {', '.join(spec.fields.get(field, ()) or ('(not mapped)',))}" for field in fields
    )
    have = ", ".join(sorted(element.attributes)) or "none"
    return AnnotationValueError(
        f"In {_where(track, element)} attribute(s) {', '.join(fields)} are missing (looked for "
        f"{looked}; '@value' is the element text). The element has attributes: {have}.",
        track=track.name,
        element=element.ident,
        missing=list(fields),
    )


def _words(track: RawTrack, spec: TrackSpec, mapping: TrackMapping) -> tuple[Word, ...]:
    words: list[Word] = []
    for element in track.elements:
        text = _field(track, element, spec, mapping, "text")
        if text is None or not text.strip():
            raise _missing(track, element, spec, ["text"])
        if len(text) > 200:
            raise AnnotationValueError(
                f"In {_where(track, element)} the word has {len(text)} characters; at most 200."
            )
        words.append(Word(text=text.strip(), start=element.start_s, end=element.end_s))
    if not words:
        raise AnnotationValueError(f"The word track {track.name!r} has no words.")
    return tuple(words)


def _span(track: RawTrack, element: RawElement, index: WordIndex) -> WordSpan:
    span = index.covering(element.start_s, element.end_s)
    if span is None:
        raise AnnotationValueError(
            f"In {_where(track, element)} the element covers no word of the word track "
            f"{index.words_track.name!r} (a word belongs to it when its midpoint lies inside).",
            track=track.name,
            element=element.ident,
        )
    return span


def _spans(
    found: Mapping[str, RawTrack], role: str, mapping: TrackMapping, index: WordIndex
) -> list[WordSpan]:
    found_track = found.get(_key(role, 0))
    if found_track is None:
        return []
    return [_span(found_track, element, index) for element in found_track.elements]


def _information(
    found: Mapping[str, RawTrack], mapping: TrackMapping, index: WordIndex
) -> tuple[InformationSpan, ...]:
    spans: list[InformationSpan] = []
    for k, spec in enumerate(mapping.specs("information_structure")):
        track = found.get(_key("information_structure", k))
        if track is None:
            continue
        for element in track.elements:
            raw = _field(track, element, spec, mapping, "kind")
            if raw is None:
                raise _missing(track, element, spec, ["kind"])
            kind = _vocabulary_value(track, element, spec, mapping, "kind", raw)
            span = _span(track, element, index)
            spans.append(
                InformationSpan(
                    kind=InformationKind(kind), start_word=span.start_word, end_word=span.end_word
                )
            )
    spans.sort(key=lambda s: (s.start_word, s.end_word, s.kind.value))
    return tuple(spans)


def _monologue(
    found: Mapping[str, RawTrack], mapping: TrackMapping, index: WordIndex
) -> tuple[MonologueSegment, ...]:
    track = found.get(_key("monologue", 0))
    if track is None:
        return ()
    spec = mapping.specs("monologue")[0]
    out: list[MonologueSegment] = []
    for element in track.elements:
        raw = _field(track, element, spec, mapping, "label")
        if raw is None:
            raise _missing(track, element, spec, ["label"])
        label = _vocabulary_value(track, element, spec, mapping, "label", raw)
        span = _span(track, element, index)
        out.append(
            MonologueSegment(
                label=MonologueLabel(label), start_word=span.start_word, end_word=span.end_word
            )
        )
    return tuple(out)


def _phases(found: Mapping[str, RawTrack], mapping: TrackMapping) -> tuple[PhaseAnnotation, ...]:
    track = found[_key("phases", 0)]
    spec = mapping.specs("phases")[0]
    out: list[PhaseAnnotation] = []
    for element in track.elements:
        raw_kind = _field(track, element, spec, mapping, "kind")
        if raw_kind is None:
            raise _missing(track, element, spec, ["kind"])
        kind = PhaseKind(_vocabulary_value(track, element, spec, mapping, "kind", raw_kind))
        raw_count = _field(track, element, spec, mapping, "stroke_count")
        count = 1 if raw_count is None else _stroke_count(track, element, raw_count)
        out.append(
            PhaseAnnotation(start=element.start_s, end=element.end_s, kind=kind, stroke_count=count)
        )
    return tuple(out)


def _stroke_count(track: RawTrack, element: RawElement, raw: str) -> int:
    try:
        number = float(raw.replace(",", "."))
    except ValueError:
        number = math.nan
    if not (math.isfinite(number) and number == int(number) and 1 <= number <= MAX_STROKE_COUNT):
        raise AnnotationValueError(
            f"In {_where(track, element)} the number of strokes {raw!r} is not a whole number "
            f"from 1 to {MAX_STROKE_COUNT}.",
            track=track.name,
            element=element.ident,
        )
    return int(number)


_NUMBER = re.compile(r"[-+]?\d+(?:[.,]\d+)?(?:[eE][-+]?\d+)?")


def _screen_distance(track: RawTrack, element: RawElement, field: str, raw: str) -> float:
    """A screen distance: one number, or two 2D points (x1 y1 x2 y2) whose distance it is.

    ANVIL's point attributes store the palm centres of §4.1.2 as two points; a number is the
    distance itself.
    """
    numbers = [float(n.replace(",", ".")) for n in _NUMBER.findall(raw)]
    if len(numbers) == 1:
        value = numbers[0]
    elif len(numbers) == 4:
        value = math.hypot(numbers[2] - numbers[0], numbers[3] - numbers[1])
    else:
        raise AnnotationValueError(
            f"In {_where(track, element)} {field} = {raw!r} is neither a number nor two 2D "
            "points (x1, y1, x2, y2).",
            track=track.name,
            element=element.ident,
        )
    if not math.isfinite(value) or value < 0:
        raise AnnotationValueError(
            f"In {_where(track, element)} {field} = {raw!r} must be a finite distance >= 0."
        )
    return value


def _position(
    track: RawTrack,
    element: RawElement,
    spec: TrackSpec,
    mapping: TrackMapping,
    k: int,
) -> Position | None:
    fields = [f"location_{k}.{dim}" for dim in LOCATION_DIMENSIONS]
    raw = {f: _field(track, element, spec, mapping, f) for f in fields}
    explicit = {f: v for f, v in raw.items() if v is not None and f not in spec.defaults}
    if not explicit:
        return None
    missing = [f for f in fields[:3] if raw[f] is None]
    if missing:
        raise _missing(track, element, spec, missing)
    values = {
        f: _vocabulary_value(track, element, spec, mapping, f, v)
        for f, v in raw.items()
        if v is not None
    }
    return Position(
        height=Height(values[fields[0]]),
        distance=Distance(values[fields[1]]),
        radial=Radial(values[fields[2]]),
        inclination=Inclination(values.get(fields[3], Inclination.NORMAL.value)),
    )


def _phrases(
    found: Mapping[str, RawTrack], mapping: TrackMapping, index: WordIndex
) -> tuple[PhraseAnnotation, ...]:
    track = found[_key("phrases", 0)]
    spec = mapping.specs("phrases")[0]
    out: list[PhraseAnnotation] = []
    for element in track.elements:
        raw_lexeme = _field(track, element, spec, mapping, "lexeme")
        raw_hand = _field(track, element, spec, mapping, "handedness")
        absent = [n for n, v in (("lexeme", raw_lexeme), ("handedness", raw_hand)) if v is None]
        if absent:
            raise _missing(track, element, spec, absent)
        assert raw_lexeme is not None and raw_hand is not None
        lexeme = _vocabulary_value(track, element, spec, mapping, "lexeme", raw_lexeme)
        hand = Handedness(_vocabulary_value(track, element, spec, mapping, "handedness", raw_hand))
        raw_trajectory = _field(track, element, spec, mapping, "trajectory")
        trajectory = (
            Trajectory.STRAIGHT
            if raw_trajectory is None
            else Trajectory(
                _vocabulary_value(track, element, spec, mapping, "trajectory", raw_trajectory)
            )
        )
        links: dict[str, WordSpan | None] = {}
        for name in ("lexical_affiliate", "co_occurrence"):
            raw_link = _field(track, element, spec, mapping, name)
            links[name] = (
                None
                if raw_link is None
                else parse_link(
                    raw_link,
                    index,
                    element,
                    where=f"{_where(track, element)} {name}",
                    window_s=mapping.link_window_s,
                )
            )
        distances: dict[str, float | None] = {}
        for name in ("shoulder_width", "hand_separation_1", "hand_separation_2"):
            raw_distance = _field(track, element, spec, mapping, name)
            distances[name] = (
                None
                if raw_distance is None
                else _screen_distance(track, element, name, raw_distance)
            )
        if distances["shoulder_width"] == 0:
            raise AnnotationValueError(
                f"In {_where(track, element)} shoulder_width is 0; it must be > 0 (it divides the "
                "hand separation, §4.1.2)."
            )
        try:
            out.append(
                PhraseAnnotation(
                    start=element.start_s,
                    end=element.end_s,
                    lexeme=lexeme,
                    handedness=hand,
                    lexical_affiliate=links["lexical_affiliate"],
                    co_occurrence=links["co_occurrence"],
                    trajectory=trajectory,
                    location_1=_position(track, element, spec, mapping, 1),
                    location_2=_position(track, element, spec, mapping, 2),
                    shoulder_width=distances["shoulder_width"],
                    hand_separation_1=distances["hand_separation_1"],
                    hand_separation_2=distances["hand_separation_2"],
                )
            )
        except ValidationError as error:
            raise validation_problem(error, f"In {_where(track, element)} the phrase") from None
    return tuple(out)


def _units(found: Mapping[str, RawTrack], mapping: TrackMapping) -> tuple[UnitAnnotation, ...]:
    track = found[_key("units", 0)]
    spec = mapping.specs("units")[0]
    out: list[UnitAnnotation] = []
    for element in track.elements:
        raw = _field(track, element, spec, mapping, "retraction")
        pose = (
            None
            if raw is None
            else RestPose(_vocabulary_value(track, element, spec, mapping, "retraction", raw))
        )
        out.append(UnitAnnotation(start=element.start_s, end=element.end_s, retraction=pose))
    return tuple(out)


def _speaker(document: RawDocument, options: ImportOptions) -> str:
    speaker = options.speaker or document.speaker
    if speaker is None and options.file_name:
        stem = options.file_name.rsplit("/", 1)[-1].rsplit(".", 1)[0]
        candidate = re.sub(r"[^a-z0-9-]+", "-", stem.lower()).strip("-")[:48]
        speaker = candidate if _SPEAKER_RE.match(candidate) else None
    if speaker is None or not _SPEAKER_RE.match(speaker):
        shown = "none" if speaker is None else repr(speaker)
        raise AnnotationValueError(
            f"The corpus needs a speaker id matching {SPEAKER_ID_PATTERN} (lowercase letters, "
            f"digits, hyphens; starts with a letter); got {shown}. Pass one (--speaker ID, or "
            "the 'speaker' field of the upload).",
            pattern=SPEAKER_ID_PATTERN,
        )
    return speaker


def _language(document: RawDocument, options: ImportOptions) -> str:
    language = options.language or document.language
    if language is None or not _LANGUAGE_RE.match(language):
        shown = "none" if language is None else repr(language)
        raise AnnotationValueError(
            f"The corpus needs a language like 'en' or 'de' (ISO 639-1); the file gives {shown}. "
            "Pass one (--language, or the 'language' field of the upload)."
        )
    return language


def _duration(document: RawDocument, options: ImportOptions) -> float:
    if options.media_duration_s is not None:
        return options.media_duration_s
    ends = [e.end_s for t in document.tracks for e in t.elements]
    latest = max(ends, default=0.0)
    if document.media_duration_s is not None:
        return max(document.media_duration_s, latest)
    return latest
