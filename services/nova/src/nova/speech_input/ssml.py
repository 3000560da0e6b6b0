"""Reading SSML safely: defusedxml only (no DTDs, no entity expansion, no external references).

`read_ssml` turns a ``<speak>`` document into a flat text with, per character, whether it lies
inside ``<emphasis>`` (levels other than ``reduced`` and ``none``), plus the pauses of
``<break>`` elements and the sentence/paragraph ends (``</s>``, ``</p>``) at text positions. The
text of every other element (``<prosody>``, ``<say-as>``, ``<sub>``, ``<lang>``, vendor
extensions) is read as written; their names are reported.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import NamedTuple
from xml.etree.ElementTree import Element, ParseError

import defusedxml.ElementTree as safe_ElementTree
from defusedxml import DefusedXmlException

from nova.speech_input.data_files import duration_model_data
from nova.speech_input.errors import MarkupError

_TIME = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*(ms|s)\s*$")
_TAG = re.compile(r"<(/?)([A-Za-z_][\w:.\-]*)[^>]*?(/?)>")
_NOT_EMPHASIS_LEVELS = frozenset({"reduced", "none"})
_KNOWN = frozenset(
    {
        "speak",
        "p",
        "s",
        "emphasis",
        "break",
        "prosody",
        "say-as",
        "sub",
        "lang",
        "mark",
        "phoneme",
        "w",
        "voice",
        "audio",
        "desc",
    }
)


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1].split(":")[-1] if "}" in tag or ":" in tag else tag


def parse_xml(text: str, *, pointer: str) -> Element:
    """The root element of ``text``, parsed with defusedxml (DTDs and entities forbidden).

    Raises:
        MarkupError: not well-formed, a DTD or entity declaration, or a root other than
            ``<speak>``.
    """
    try:
        root: Element = safe_ElementTree.fromstring(text, forbid_dtd=True)
    except ParseError as error:
        line, column = error.position
        raise MarkupError(
            f"The SSML is not well-formed XML at line {line}, column {column + 1}: {error}",
            pointer=pointer,
        ) from None
    except DefusedXmlException as error:
        raise MarkupError(
            f"The SSML uses a DTD, an entity declaration or an external reference, which are "
            f"not accepted ({type(error).__name__})",
            pointer=pointer,
        ) from None
    if _local(root.tag) != "speak":
        raise MarkupError(
            f"The SSML root element is <{_local(root.tag)}>; it must be <speak>",
            pointer=pointer,
        )
    return root


def check_well_formed(text: str, *, pointer: str) -> None:
    """Raise `MarkupError` unless ``text`` is a well-formed ``<speak>`` document."""
    parse_xml(text, pointer=pointer)


def element_ranges(text: str, name: str) -> list[tuple[int, int]]:
    """Character ranges ``[start, end)`` of the contents of every ``<name>`` element in
    ``text``, outermost only. ``text`` must already be well-formed (`check_well_formed`)."""
    ranges: list[tuple[int, int]] = []
    depth, opened = 0, 0
    for match in _TAG.finditer(text):
        closing, tag, self_closing = match.group(1), _local(match.group(2)), match.group(3)
        if tag != name or self_closing:
            continue
        if not closing:
            if depth == 0:
                opened = match.end()
            depth += 1
        else:
            depth -= 1
            if depth == 0:
                ranges.append((opened, match.start()))
    return ranges


def break_duration_s(element: Element, *, pointer: str) -> float:
    """The pause of a ``<break>`` in seconds: its ``time`` ("500ms", "1.5s") or ``strength``.

    Raises:
        MarkupError: an unreadable time or strength, or a time above `max_break_s`.
    """
    data = duration_model_data()
    time = element.get("time")
    if time is not None:
        match = _TIME.match(time)
        if match is None:
            raise MarkupError(
                f'<break time="{time}">: a time is a number with ms or s, e.g. "500ms" or "1.5s"',
                pointer=pointer,
            )
        seconds = float(match.group(1)) / (1000.0 if match.group(2) == "ms" else 1.0)
        if seconds > data.max_break_s:
            raise MarkupError(
                f'<break time="{time}"> is longer than {data.max_break_s:g} s, the longest '
                "break SSML engines accept",
                pointer=pointer,
            )
        return seconds
    strength = element.get("strength", "medium")
    if strength not in data.break_strengths_s:
        raise MarkupError(
            f'<break strength="{strength}">: valid strengths are '
            f"{', '.join(data.break_strengths_s)}",
            pointer=pointer,
        )
    return data.break_strengths_s[strength]


@dataclass
class SsmlText:
    """A ``<speak>`` document read as text.

    Attributes:
        text: the character data in document order.
        emphasized: per character of ``text``, whether it is inside ``<emphasis>``.
        breaks_s: text position -> pause (s) of the ``<break>`` elements there (summed).
        boundaries: text positions where an ``<s>`` or ``<p>`` ends.
        unknown_elements: names of elements read only for their text, sorted.
    """

    text: str = ""
    emphasized: list[bool] = field(default_factory=list)
    breaks_s: dict[int, float] = field(default_factory=dict)
    boundaries: set[int] = field(default_factory=set)
    unknown_elements: list[str] = field(default_factory=list)


class _Visit(NamedTuple):
    """One step of the iterative walk over the SSML tree."""

    element: Element
    inside: bool
    """The element's own text is emphasized."""
    around: bool
    """The text around it (its tail) is emphasized."""
    entering: bool
    """True on the way down, False on the way back up (after the children)."""


def read_ssml(text: str, *, pointer: str) -> SsmlText:
    """Read a ``<speak>`` document (see the module docstring), iteratively (no recursion).

    Raises:
        MarkupError: see `parse_xml` and `break_duration_s`.
    """
    root = parse_xml(text, pointer=pointer)
    parts: list[str] = []
    flags: list[bool] = []
    result = SsmlText()
    unknown: set[str] = set()
    length = 0

    def add(chunk: str | None, emphasized: bool) -> None:
        nonlocal length
        if chunk:
            parts.append(chunk)
            flags.extend([emphasized] * len(chunk))
            length += len(chunk)

    stack = [_Visit(root, inside=False, around=False, entering=True)]
    while stack:
        element, inside, around, entering = stack.pop()
        name = _local(str(element.tag))
        if entering:
            if name == "break":
                result.breaks_s[length] = result.breaks_s.get(length, 0.0) + break_duration_s(
                    element, pointer=pointer
                )
            elif name not in _KNOWN:
                unknown.add(name)
            add(element.text, inside)
            stack.append(_Visit(element, inside, around, entering=False))
            for child in reversed(list(element)):
                child_inside = inside or (
                    _local(str(child.tag)) == "emphasis"
                    and child.get("level", "moderate") not in _NOT_EMPHASIS_LEVELS
                )
                stack.append(_Visit(child, child_inside, inside, entering=True))
        else:
            if name in ("s", "p"):
                # A sentence or paragraph end also separates words: "plan.</s><s>It".
                result.boundaries.add(length)
                add(" ", around)
            add(element.tail, around)
    result.text = "".join(parts)
    result.emphasized = flags
    result.unknown_elements = sorted(unknown)
    return result
