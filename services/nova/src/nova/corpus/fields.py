"""Reading one element's fields through a track spec, and naming the element in errors.

Shared by `assemble` (speech and gesture tracks) and `face` (the face track).
"""

from __future__ import annotations

from collections.abc import Sequence

from nova.corpus.errors import AnnotationValueError
from nova.corpus.mapping import (
    VALUE_FIELD,
    TrackMapping,
    TrackSpec,
    canonical_name,
    field_vocabulary,
    valid_values,
)
from nova.corpus.tracks import RawElement, RawTrack


def where(track: RawTrack, element: RawElement) -> str:
    return (
        f"track {track.name!r}, element {element.ident} "
        f"({element.start_s:.3f}–{element.end_s:.3f} s)"
    )


def lookup(element: RawElement, names: Sequence[str]) -> str | None:
    """The first of `names` the element has (attributes compare case-insensitively)."""
    canonical_attributes = {canonical_name(k): v for k, v in element.attributes.items()}
    for name in names:
        if name == VALUE_FIELD:
            if element.value is not None and element.value.strip():
                return element.value.strip()
            continue
        if name in element.attributes:
            return element.attributes[name].strip()
        value = canonical_attributes.get(canonical_name(name))
        if value is not None:
            return value.strip()
    return None


def field_value(
    track: RawTrack,
    element: RawElement,
    spec: TrackSpec,
    mapping: TrackMapping,
    field: str,
) -> str | None:
    """The raw value of `field` (fixed, else attribute, else default); None when absent."""
    if field in spec.fixed:
        return spec.fixed[field]
    names = spec.fields.get(field)
    value = lookup(element, names) if names else None
    if mapping.is_empty(value):
        value = spec.defaults.get(field)
    return value


def vocabulary_value(
    track: RawTrack,
    element: RawElement,
    spec: TrackSpec,
    mapping: TrackMapping,
    field: str,
    raw: str,
) -> str:
    vocabulary = field_vocabulary(spec.role, field)
    assert vocabulary is not None
    value = mapping.resolve(vocabulary, raw)
    if value is None:
        noun = "lexeme" if vocabulary == "lexeme" else f"{field} value"
        raise AnnotationValueError(
            f"In {where(track, element)}: unknown {noun} {raw!r}; valid {vocabulary} values: "
            f"{', '.join(valid_values(vocabulary))}. Add an alias under 'values.{vocabulary}' "
            "of a mapping file if this is another name for one of them.",
            track=track.name,
            element=element.ident,
            time_s=element.start_s,
            value=raw,
            valid=list(valid_values(vocabulary)),
        )
    return value
