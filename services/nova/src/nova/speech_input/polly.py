"""Amazon Polly speech marks -> words.

Polly returns one JSON object per line: ``time`` (ms from the audio start), ``type`` (sentence,
word, viseme, ssml), ``start``/``end`` (UTF-8 *byte* offsets into the input text, not characters;
absent for visemes) and ``value``. Rules:

* Every word mark's value must equal the input text's bytes ``[start, end)`` (for SSML input,
  also after unescaping ``&amp;`` and kin); else `TextMismatchError` naming the line.
* A word starts at its mark's time and ends at the next non-viseme mark's time (word, ssml
  ``<mark>``, sentence, or a ``<break>`` Polly reports as a word), or earlier at a ``sil``
  viseme; the document's last word ends at its last viseme (a ``sil`` viseme's time, else that
  time plus `polly_last_viseme_s`). Without visemes, the last word's end comes from the duration
  model and the report lists it as filled in.
* Viseme marks give the words their phonemes (`nova.speech_input.visemes`: each mark inside
  a word, each word with a mark, else 422 naming them); a viseme value Polly does not document
  counts as the inventory's IPA symbol of that name, else it is a `MalformedDocumentError`
  listing the known ones.
* Word marks whose value is an SSML tag (``<break time="300ms"/>``) are pauses, not words.
* A sentence mark between two words is an utterance boundary; the text between a word and the
  next supplies its trailing punctuation; SSML ``<emphasis>`` around a word marks it emphasized.
  ``<mark name=...>`` marks are listed in the report's notes.
"""

from __future__ import annotations

import html
import json
import re
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import accumulate, pairwise

from pydantic import ValidationError

from gesture_schemas.phonemes import canonical_symbol
from nova.phonetics.data_files import viseme_data
from nova.speech_input.data_files import timing_data
from nova.speech_input.duration_model import TIME_DECIMALS, word_duration_s
from nova.speech_input.errors import (
    EmptyDocumentError,
    MalformedDocumentError,
    TextMismatchError,
    TimeOrderError,
)
from nova.speech_input.punctuation import split_token
from nova.speech_input.request import PollyInput, PollyMark
from nova.speech_input.source_words import AdaptedDocument, SourceWord
from nova.speech_input.ssml import check_well_formed, element_ranges
from nova.speech_input.visemes import VisemeMark, attach_visemes

MS_PER_S = 1000.0
SILENCE_VISEME = "sil"
_TAG = re.compile(r"<[^>]*>")


@dataclass(frozen=True)
class _Mark:
    mark: PollyMark
    pointer: str
    label: str


def _parse_lines(document: str) -> list[_Mark]:
    marks: list[_Mark] = []
    for number, line in enumerate(document.splitlines(), start=1):
        if not line.strip():
            continue
        label = f"line {number}"
        try:
            raw = json.loads(line)
        except json.JSONDecodeError as error:
            raise MalformedDocumentError(
                f"{label} of the speech marks is not JSON ({error.msg} at column {error.colno}); "
                "Polly returns one JSON object per line",
                pointer="/document",
            ) from None
        try:
            mark = PollyMark.model_validate(raw)
        except ValidationError as error:
            first = error.errors()[0]
            field = ".".join(str(p) for p in first["loc"]) or "(line)"
            raise MalformedDocumentError(
                f"{label} of the speech marks: {field}: {first['msg']} (a mark has time, type "
                "sentence|word|viseme|ssml, start, end and value)",
                pointer="/document",
            ) from None
        marks.append(_Mark(mark, "/document", label))
    return marks


def _marks(request: PollyInput) -> list[_Mark]:
    if isinstance(request.document, str):
        return _parse_lines(request.document)
    return [_Mark(mark, f"/document/{i}", f"mark {i}") for i, mark in enumerate(request.document)]


def _check_times_ordered(marks: Sequence[_Mark]) -> None:
    for previous, current in pairwise(marks):
        if current.mark.time < previous.mark.time:
            raise TimeOrderError(
                f"{current.label} ({current.mark.type} {current.mark.value!r}) at "
                f"{current.mark.time:g} ms comes after {previous.label} at "
                f"{previous.mark.time:g} ms: times go backwards",
                pointer=current.pointer,
            )


def _slice(text_bytes: bytes, item: _Mark) -> str:
    start, end = item.mark.start, item.mark.end
    if start is None or end is None:
        raise MalformedDocumentError(
            f"{item.label}: a {item.mark.type} mark needs start and end byte offsets",
            pointer=item.pointer,
        )
    if not start <= end <= len(text_bytes):
        raise TextMismatchError(
            f"{item.label} ({item.mark.value!r}): bytes {start}..{end} lie outside the input "
            f"text of {len(text_bytes)} UTF-8 bytes; send the exact text given to Polly",
            pointer=item.pointer,
        )
    try:
        return text_bytes[start:end].decode("utf-8")
    except UnicodeDecodeError:
        raise TextMismatchError(
            f"{item.label} ({item.mark.value!r}): bytes {start}..{end} cut a character of the "
            "input text; Polly's offsets are UTF-8 byte offsets into the exact text it was sent",
            pointer=item.pointer,
        ) from None


def _between(text_bytes: bytes, start: int, end: int) -> str:
    written = text_bytes[start:end].decode("utf-8", errors="replace")
    return html.unescape(_TAG.sub("", written))


def _word_ends(
    marks: Sequence[_Mark], word_items: Sequence[int], language: str
) -> tuple[list[float], list[bool]]:
    """End time of each word (seconds) and whether it was estimated; one backward pass."""
    n = len(marks)
    next_timing: list[int | None] = [None] * n  # next non-viseme mark after i
    next_silence: list[int | None] = [None] * n  # next 'sil' viseme after i
    last_viseme: int | None = None
    timing_index: int | None = None
    silence_index: int | None = None
    for i in range(n - 1, -1, -1):
        next_timing[i], next_silence[i] = timing_index, silence_index
        mark = marks[i].mark
        if mark.type == "viseme":
            last_viseme = i if last_viseme is None else last_viseme
            if mark.value == SILENCE_VISEME:
                silence_index = i
        else:
            timing_index = i
    hold_s = timing_data().polly_last_viseme_s
    ends_s: list[float] = []
    estimated: list[bool] = []
    for index in word_items:
        start_ms = marks[index].mark.time
        candidates = [
            j
            for j in (next_timing[index], next_silence[index])
            if j is not None and (marks[j].mark.type != "viseme" or marks[j].mark.time > start_ms)
        ]
        if candidates:
            ends_s.append(marks[min(candidates)].mark.time / MS_PER_S)
            estimated.append(False)
        elif last_viseme is not None and last_viseme > index:
            viseme = marks[last_viseme].mark
            ends_s.append(
                viseme.time / MS_PER_S + (0.0 if viseme.value == SILENCE_VISEME else hold_s)
            )
            estimated.append(False)
        else:
            start_s = marks[index].mark.time / MS_PER_S
            duration_s = word_duration_s(marks[index].mark.value, language)
            ends_s.append(round(start_s + duration_s, TIME_DECIMALS))
            estimated.append(True)
    return ends_s, estimated


def _inside(offset: int, ranges: Sequence[tuple[int, int]], starts: Sequence[int]) -> bool:
    """Whether ``offset`` lies in one of the sorted, disjoint ``ranges`` (binary search)."""
    index = bisect_right(starts, offset) - 1
    return index >= 0 and offset < ranges[index][1]


def polly_words(request: PollyInput) -> AdaptedDocument:
    """The words of a Polly speech-marks document (rules in the module docstring).

    Raises:
        MalformedDocumentError, TextMismatchError, TimeOrderError, EmptyDocumentError,
        MarkupError: see the module docstring; each names the line or mark.
    """
    marks = _marks(request)
    if not marks:
        raise EmptyDocumentError("The Polly document holds no speech marks.", pointer="/document")
    _check_times_ordered(marks)
    text = request.text
    text_bytes = text.encode("utf-8")
    is_ssml = text.lstrip().startswith("<")
    emphasis: list[tuple[int, int]] = []
    if is_ssml:
        check_well_formed(text, pointer="/text")
        byte_at = [0, *accumulate(len(ch.encode("utf-8")) for ch in text)]
        emphasis = [(byte_at[a], byte_at[b]) for a, b in element_ranges(text, "emphasis")]
    notes: list[str] = []
    # Indices (into marks) of the words, and of every mark that ends a preceding word.
    word_items: list[int] = []
    tag_words = 0
    for index, item in enumerate(marks):
        mark = item.mark
        if mark.type in ("word", "sentence", "ssml"):
            written = _slice(text_bytes, item)
            if mark.type == "word":
                if mark.value.startswith("<"):
                    tag_words += 1
                    continue
                if written != mark.value and not (is_ssml and html.unescape(written) == mark.value):
                    raise TextMismatchError(
                        f"{item.label} (word {mark.value!r}): bytes {mark.start}..{mark.end} "
                        f"of the input text read {written!r}; Polly's start/end are UTF-8 byte "
                        "offsets into the exact text it was sent",
                        pointer=item.pointer,
                    )
                word_items.append(index)
            elif mark.type == "ssml":
                notes.append(f"SSML mark {mark.value!r} at {mark.time / MS_PER_S:g} s")
    if tag_words:
        notes.append(f"{tag_words} SSML tag(s) Polly reported as words (breaks) were dropped")
    ends_s, estimated = _word_ends(marks, word_items, request.language)
    emphasis_starts = [a for a, _ in emphasis]
    # sentences_before[i]: sentence marks among marks[:i]; a change between two words is a
    # sentence boundary.
    sentences_before = [0, *accumulate(int(m.mark.type == "sentence") for m in marks)]
    words: list[SourceWord] = []
    for position, index in enumerate(word_items):
        item = marks[index]
        mark = item.mark
        assert mark.start is not None and mark.end is not None  # checked by _slice
        following = word_items[position + 1] if position + 1 < len(word_items) else None
        next_start = marks[following].mark.start if following is not None else None
        between = _between(
            text_bytes, mark.end, next_start if next_start is not None else len(text_bytes)
        )
        split = split_token(mark.value)
        if estimated[position]:
            notes.append(
                f"{item.label}: the last word's end is estimated (request viseme marks too "
                "for a measured end)"
            )
        words.append(
            SourceWord(
                text=split.core or mark.value,
                start_s=mark.time / MS_PER_S,
                end_s=ends_s[position],
                pointer=item.pointer,
                label=item.label,
                trailing=split.trailing + between.strip(),
                boundary_after=following is not None
                and sentences_before[following] > sentences_before[index],
                emphasized=_inside(mark.start, emphasis, emphasis_starts),
                interpolated=estimated[position],
            )
        )
    viseme_marks = _viseme_marks(marks)
    if viseme_marks:
        return AdaptedDocument(
            words=attach_visemes(words, viseme_marks, request.language), notes=tuple(notes)
        )
    return AdaptedDocument(words=tuple(words), notes=tuple(notes))


def _viseme_marks(marks: Sequence[_Mark]) -> list[VisemeMark]:
    table = viseme_data().polly
    found: list[VisemeMark] = []
    for item in marks:
        mark = item.mark
        if mark.type != "viseme":
            continue
        if mark.value == table.silence:
            symbol = None
        elif mark.value in table.symbols:
            symbol = table.symbols[mark.value]
        else:
            # Some voices report visemes beyond the documented English set ('n'); one that is
            # an inventory symbol is taken as that symbol.
            try:
                symbol = canonical_symbol(mark.value)
            except ValueError:
                known = ", ".join([table.silence, *table.symbols])
                raise MalformedDocumentError(
                    f"{item.label}: viseme {mark.value!r} is neither one of Polly's visemes "
                    f"({known}) nor an IPA symbol of the inventory",
                    pointer=item.pointer,
                ) from None
        found.append(VisemeMark(mark.time / MS_PER_S, symbol, item.label, item.pointer))
    return found
