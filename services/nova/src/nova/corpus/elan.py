"""ELAN `.eaf` annotation files read with pympi-ling into a `RawDocument`.

The bytes are decoded and parsed with defusedxml first (no DTD, entities or external
references), checked for the attributes pympi relies on (so that a file pympi would trip over is
refused with a message naming the element), and only then handed to `pympi.Elan.Eaf`.

Times: ELAN stores milliseconds in time slots; a slot without a value (unaligned, inside a
time subdivision) gets the linear interpolation between its aligned neighbours in TIME_ORDER.
Alignable annotations take their slots' times; reference (symbolic) annotations take the times
of the alignable annotation their reference chain ends at.

Tiers map like ANVIL tracks. An element's `value` is its ANNOTATION_VALUE. Its attributes come
from other tiers: a child tier (PARENT_REF = this tier) or an independent tier whose name is the
attribute name prefixed with this tier's name (`phrase.lexeme`, `phrase_lexeme`, `phrase-lexeme`,
`phrase lexeme`) gives the attribute named by the rest of its name (a child tier may also be
named just `lexeme`). A reference child annotation gives its value to the element it refers to;
a time-aligned one to the element whose interval contains it.
"""

from __future__ import annotations

import bisect
import os
import tempfile
import warnings
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from xml.etree.ElementTree import Element, tostring

from pympi.Elan import Eaf

from nova.corpus.decoding import decode_xml_bytes
from nova.corpus.errors import CorpusStructureError, TimeOrderError
from nova.corpus.limits import DEFAULT_LIMITS, ImportLimits
from nova.corpus.safe_xml import parse_xml
from nova.corpus.tracks import RawDocument, RawElement, RawTrack

MS_PER_S = 1000.0
_XSI_LOCATION = "{http://www.w3.org/2001/XMLSchema-instance}noNamespaceSchemaLocation"
_NAME_SEPARATORS = (".", "_", "-", " ", ":")
_CONTAINMENT_SLACK_S = 1e-3
"""Slack in s when deciding that an aligned child annotation lies inside an element."""

_ISO639_3_TO_1 = {
    "eng": "en",
    "deu": "de",
    "ger": "de",
    "fra": "fr",
    "fre": "fr",
    "nld": "nl",
    "dut": "nl",
    "spa": "es",
    "ita": "it",
    "por": "pt",
    "swe": "sv",
    "dan": "da",
    "nor": "no",
    "pol": "pl",
    "rus": "ru",
    "jpn": "ja",
    "zho": "zh",
    "chi": "zh",
}
"""ELAN 3.0 LANGUAGE ids are ISO 639-3; the corpus contract uses ISO 639-1."""

# Required XML attributes per element, checked before pympi reads the file (pympi indexes them
# without checking and would fail with a bare KeyError).
_REQUIRED_ATTRIBUTES = {
    "TIME_SLOT": ("TIME_SLOT_ID",),
    "TIER": ("TIER_ID",),
    "ALIGNABLE_ANNOTATION": ("ANNOTATION_ID", "TIME_SLOT_REF1", "TIME_SLOT_REF2"),
    "REF_ANNOTATION": ("ANNOTATION_ID", "ANNOTATION_REF"),
    "LINGUISTIC_TYPE": ("LINGUISTIC_TYPE_ID",),
    "LOCALE": ("LANGUAGE_CODE",),
    "LANGUAGE": ("LANG_ID",),
    "CONSTRAINT": ("STEREOTYPE", "DESCRIPTION"),
    "CONTROLLED_VOCABULARY": ("CV_ID",),
    "CV_ENTRY_ML": ("CVE_ID",),
    "CVE_VALUE": ("LANG_REF",),
    "LEXICON_REF": ("LEX_REF_ID",),
    "EXTERNAL_REF": ("EXT_REF_ID", "TYPE", "VALUE"),
    "PROPERTY": ("NAME",),
    "LICENSE": ("LICENSE_URL",),
    "DESCRIPTION": ("LANG_REF",),
}
_IDS_WITH_DIGITS = {
    "TIME_SLOT": "TIME_SLOT_ID",
    "ALIGNABLE_ANNOTATION": "ANNOTATION_ID",
    "REF_ANNOTATION": "ANNOTATION_ID",
}


@dataclass(frozen=True)
class _Annotation:
    ident: str
    start_s: float
    end_s: float
    value: str
    parent_ref: str | None


def read_elan(data: bytes, *, limits: ImportLimits = DEFAULT_LIMITS) -> RawDocument:
    """Parse ELAN bytes into a RawDocument; raises only CorpusImportError subclasses."""
    limits.check_bytes(len(data))
    decoded = decode_xml_bytes(data)
    root = parse_xml(decoded.text, "ELAN file")
    return elan_document(root, limits=limits)


def elan_document(root: Element, *, limits: ImportLimits = DEFAULT_LIMITS) -> RawDocument:
    """The RawDocument of a parsed (and thereby defused) ELAN root element."""
    if root.tag != "ANNOTATION_DOCUMENT":
        raise CorpusStructureError(
            f"This is not an ELAN file: its root element is <{root.tag}>, expected "
            "<ANNOTATION_DOCUMENT>."
        )
    _precheck(root, limits)
    eaf = _read_with_pympi(root)
    slots_s = _slot_times(eaf)
    annotations = _annotations(eaf, slots_s)
    tracks = _tracks(eaf, annotations)
    return RawDocument(format="elan", tracks=tracks, language=_language(eaf))


def _precheck(root: Element, limits: ImportLimits) -> None:
    tiers = root.findall("TIER")
    elements = sum(len(tier) for tier in tiers)
    limits.check_counts(len(tiers), elements)
    for node in root.iter():
        required = _REQUIRED_ATTRIBUTES.get(str(node.tag))
        if required is None:
            continue
        missing = [name for name in required if node.get(name) is None]
        if missing:
            raise CorpusStructureError(
                f"An ELAN <{node.tag}> element ({_describe(node)}) lacks the attribute(s) "
                f"{', '.join(missing)}.",
                element=str(node.tag),
                missing=missing,
            )
        id_attribute = _IDS_WITH_DIGITS.get(str(node.tag))
        if id_attribute is not None and not any(c.isdigit() for c in node.get(id_attribute, "")):
            raise CorpusStructureError(
                f"ELAN <{node.tag}> id {node.get(id_attribute)!r} contains no digit; the reader "
                "(pympi) needs numbered ids like 'ts1' or 'a1'."
            )
        if node.tag in ("ALIGNABLE_ANNOTATION", "REF_ANNOTATION") and (
            node.find("ANNOTATION_VALUE") is None
        ):
            raise CorpusStructureError(
                f"ELAN annotation {node.get('ANNOTATION_ID')!r} has no <ANNOTATION_VALUE>."
            )
    slots = {node.get("TIME_SLOT_ID") for node in root.iter("TIME_SLOT")}
    ids = {
        node.get("ANNOTATION_ID")
        for tag in ("ALIGNABLE_ANNOTATION", "REF_ANNOTATION")
        for node in root.iter(tag)
    }
    for node in root.iter("ALIGNABLE_ANNOTATION"):
        for ref in ("TIME_SLOT_REF1", "TIME_SLOT_REF2"):
            if node.get(ref) not in slots:
                raise CorpusStructureError(
                    f"ELAN annotation {node.get('ANNOTATION_ID')!r} refers to time slot "
                    f"{node.get(ref)!r}, which TIME_ORDER does not define."
                )
    for node in root.iter("REF_ANNOTATION"):
        if node.get("ANNOTATION_REF") not in ids:
            raise CorpusStructureError(
                f"ELAN reference annotation {node.get('ANNOTATION_ID')!r} refers to annotation "
                f"{node.get('ANNOTATION_REF')!r}, which the file does not contain."
            )
    for node in root.iter("TIME_SLOT"):
        raw = node.get("TIME_VALUE")
        if raw is not None and not (raw.strip().isdigit()):
            raise TimeOrderError(
                f"ELAN time slot {node.get('TIME_SLOT_ID')!r} has TIME_VALUE={raw!r}; ELAN times "
                "are non-negative whole milliseconds."
            )
    names = [tier.get("TIER_ID", "") for tier in tiers]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise CorpusStructureError(f"The ELAN file has several tiers named {duplicates}.")
    parents = {tier.get("TIER_ID", ""): tier.get("PARENT_REF") for tier in tiers}
    for name in names:
        seen = [name]
        parent = parents.get(name)
        while parent:
            if parent not in parents:
                raise CorpusStructureError(
                    f"ELAN tier {name!r} has PARENT_REF {parent!r}, which is not a tier of the "
                    "file."
                )
            if parent in seen:
                raise CorpusStructureError(
                    f"ELAN tiers refer to each other in a cycle: {' -> '.join((*seen, parent))}."
                )
            seen.append(parent)
            parent = parents.get(parent)


def _describe(node: Element) -> str:
    named = [f"{k}={v!r}" for k, v in node.attrib.items() if k.endswith("ID")]
    return ", ".join(named) or "no id"


def _read_with_pympi(root: Element) -> Eaf:
    # pympi deletes this attribute unconditionally; a file without it is still valid ELAN.
    if _XSI_LOCATION not in root.attrib:
        root.set(_XSI_LOCATION, "http://www.mpi.nl/tools/elan/EAFv3.0.xsd")
    payload = tostring(root, encoding="utf-8")
    handle, name = tempfile.mkstemp(suffix=".eaf", prefix="nova-import-")
    path = Path(name)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(payload)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                return Eaf(str(path), suppress_version_warning=True)
            # pympi raises bare Exception, KeyError and ValueError on content it cannot read;
            # the precheck above covers the known cases, this turns the rest into our error.
            except Exception as error:
                raise CorpusStructureError(
                    f"pympi could not read the ELAN file: {type(error).__name__}: {error}"
                ) from None
    finally:
        path.unlink(missing_ok=True)


def _slot_times(eaf: Eaf) -> dict[str, float]:
    """Time slot id -> seconds, interpolating unaligned slots between aligned neighbours.

    Neighbours are found by bisection in the aligned positions, so a file of many unaligned
    slots costs O(n log n), not O(n²).
    """
    ids = list(eaf.timeslots)
    values: list[float | None] = [
        None if eaf.timeslots[i] is None else float(eaf.timeslots[i]) / MS_PER_S for i in ids
    ]
    known = [k for k, v in enumerate(values) if v is not None]
    out: dict[str, float] = {}
    for k, slot_id in enumerate(ids):
        value = values[k]
        if value is None:
            after_index = bisect.bisect_right(known, k)
            before = known[after_index - 1] if after_index > 0 else None
            after = known[after_index] if after_index < len(known) else None
            if before is None or after is None:
                # Only slots nobody aligns to can lack both neighbours; use the nearest one.
                nearest = before if before is not None else after
                if nearest is None:
                    continue
                value = values[nearest]
            else:
                v0, v1 = values[before], values[after]
                assert v0 is not None and v1 is not None
                value = v0 + (v1 - v0) * (k - before) / (after - before)
        assert value is not None
        out[slot_id] = value
    return out


def _annotations(eaf: Eaf, slots_s: dict[str, float]) -> dict[str, list[_Annotation]]:
    """Tier name -> annotations with resolved times, sorted by start time."""
    aligned_times: dict[str, tuple[float, float]] = {}
    for _tier, (aligned, _ref, _attrib, _ordinal) in eaf.tiers.items():
        for ident, (slot1, slot2, _value, _svg) in aligned.items():
            if slot1 not in slots_s or slot2 not in slots_s:
                raise TimeOrderError(
                    f"ELAN annotation {ident!r} uses a time slot without any time value."
                )
            aligned_times[ident] = (slots_s[slot1], slots_s[slot2])
    references = {
        ident: ref
        for _tier, (_aligned, refs, _attrib, _ordinal) in eaf.tiers.items()
        for ident, (ref, _value, _previous, _svg) in refs.items()
    }

    def times_of(ident: str) -> tuple[float, float]:
        seen: list[str] = []
        while ident not in aligned_times:
            if ident in seen or ident not in references:
                raise CorpusStructureError(
                    f"ELAN reference annotations {seen} do not lead to a time-aligned annotation."
                )
            seen.append(ident)
            ident = references[ident]
        return aligned_times[ident]

    out: dict[str, list[_Annotation]] = {}
    for tier, (aligned, refs, _attrib, _ordinal) in eaf.tiers.items():
        items: list[_Annotation] = []
        for ident, (_s1, _s2, value, _svg) in aligned.items():
            start_s, end_s = aligned_times[ident]
            items.append(_Annotation(ident, start_s, end_s, (value or "").strip(), None))
        for ident, (ref, value, _previous, _svg) in refs.items():
            start_s, end_s = times_of(ident)
            items.append(_Annotation(ident, start_s, end_s, (value or "").strip(), ref))
        for item in items:
            if item.end_s < item.start_s:
                raise TimeOrderError(
                    f"ELAN tier {tier!r}, annotation {item.ident!r} ends at {item.end_s} s "
                    f"before it starts at {item.start_s} s."
                )
        # ELAN's model is time-based, so annotations are ordered by time, not by file order.
        items.sort(key=lambda a: (a.start_s, a.end_s, a.ident))
        out[tier] = items
    return out


def _attribute_key(parent: str, child: str, is_child: bool) -> str | None:
    """The attribute a tier named `child` supplies to tier `parent`, or None."""
    lowered_parent, lowered_child = parent.lower(), child.lower()
    for separator in _NAME_SEPARATORS:
        prefix = lowered_parent + separator
        if lowered_child.startswith(prefix) and len(child) > len(prefix):
            return child[len(prefix) :]
    return child if is_child else None


def _tracks(eaf: Eaf, annotations: dict[str, list[_Annotation]]) -> tuple[RawTrack, ...]:
    parents = {name: attrib.get("PARENT_REF") for name, (_a, _r, attrib, _o) in eaf.tiers.items()}
    tracks: list[RawTrack] = []
    for name, items in annotations.items():
        attributes: dict[str, dict[str, list[str]]] = defaultdict(lambda: defaultdict(list))
        for other, other_items in annotations.items():
            if other == name:
                continue
            key = _attribute_key(name, other, parents.get(other) == name)
            if key is None:
                continue
            _attach(items, other_items, key, attributes)
        elements = tuple(
            RawElement(
                ident=item.ident,
                position=position,
                start_s=item.start_s,
                end_s=item.end_s,
                value=item.value or None,
                attributes={k: _joined(v) for k, v in sorted(attributes[item.ident].items())},
            )
            for position, item in enumerate(items)
        )
        attribute_names = tuple(sorted({k for e in elements for k in e.attributes}))
        kind = "reference" if any(item.parent_ref for item in items) else "aligned"
        tracks.append(RawTrack(name, kind, elements, attribute_names))
    return tuple(tracks)


def _attach(
    items: list[_Annotation],
    other_items: Iterable[_Annotation],
    key: str,
    attributes: dict[str, dict[str, list[str]]],
) -> None:
    """Give each annotation of `other_items` as attribute `key` to the item it belongs to.

    `items` are sorted by start and (one tier) do not overlap, so the only candidate container
    of a time-aligned child is the last item starting at or before the child's start.
    """
    by_ident = {item.ident: item for item in items}
    starts = [item.start_s for item in items]
    for child in other_items:
        if child.parent_ref is not None and child.parent_ref in by_ident:
            attributes[child.parent_ref][key].append(child.value)
            continue
        k = bisect.bisect_right(starts, child.start_s + _CONTAINMENT_SLACK_S) - 1
        if k < 0:
            continue
        item = items[k]
        if child.end_s <= item.end_s + _CONTAINMENT_SLACK_S:
            attributes[item.ident][key].append(child.value)


def _joined(values: list[str]) -> str:
    distinct = list(dict.fromkeys(v for v in values if v))
    return "; ".join(distinct)


def _language(eaf: Eaf) -> str | None:
    for lang_id in eaf.languages:
        code = str(lang_id).lower()
        if len(code) == 2:
            return code
        if code in _ISO639_3_TO_1:
            return _ISO639_3_TO_1[code]
    for code in eaf.locales:
        text = str(code).lower()
        if len(text) == 2:
            return text
    return None
