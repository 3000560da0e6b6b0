"""Azure Speech `WordBoundary` events -> words.

The SDK raises a `WordBoundary` event for each spoken word, punctuation mark and (on request)
sentence: ``audioOffset`` and ``duration`` in ticks of 100 ns, ``boundaryType``
Word/Punctuation/Sentence (the JS SDK writes ``WordBoundary``..., .NET serializes 0/1/2),
``text``, ``textOffset`` and ``wordLength``. Only the JS SDK gives ``duration`` in ticks: .NET's
is a `TimeSpan` and Python's a `timedelta`, read from their string forms by
`request.duration_ticks`. Rules:

* A Word event is a word from ``audioOffset`` to ``audioOffset + duration``; without a
  duration (SDKs before 1.21) it ends where the next event starts, and the last such word's
  end comes from the duration model (listed in the report).
* A Punctuation event's text is trailing punctuation of the word before it, so ``.``, ``?``
  or ``!`` end an utterance and ``,`` adds a pause mark; a Sentence event starts a new
  utterance.
* Offsets must not go backwards (events in the order they fired).
* `visemes` (VisemeReceived events, optional) give the words their phonemes
  (`nova.speech_input.visemes`); their offsets must not go backwards either.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

from nova.phonetics.data_files import viseme_data
from nova.speech_input.duration_model import word_duration_s
from nova.speech_input.errors import MalformedDocumentError, TimeOrderError
from nova.speech_input.punctuation import split_token
from nova.speech_input.request import AzureBoundary, AzureInput
from nova.speech_input.source_words import AdaptedDocument, SourceWord
from nova.speech_input.visemes import VisemeMark, attach_visemes

TICKS_PER_S = 10_000_000
"""Azure's audio offsets and durations count 100-nanosecond ticks."""

BoundaryKind = Literal["Word", "Punctuation", "Sentence"]
_KINDS: dict[str | int, BoundaryKind] = {
    "word": "Word",
    "wordboundary": "Word",
    0: "Word",
    "punctuation": "Punctuation",
    "punctuationboundary": "Punctuation",
    1: "Punctuation",
    "sentence": "Sentence",
    "sentenceboundary": "Sentence",
    2: "Sentence",
}


def boundary_kind(event: AzureBoundary, index: int) -> BoundaryKind:
    """Word / Punctuation / Sentence of an event, from any of the SDKs' spellings.

    Raises:
        MalformedDocumentError: an unknown boundary type; lists the valid ones.
    """
    raw = event.boundary_type
    key: str | int = raw.rsplit(".", 1)[-1].lower() if isinstance(raw, str) else raw
    kind = _KINDS.get(key)
    if kind is None:
        raise MalformedDocumentError(
            f"event {index}: boundaryType {raw!r} is not one of Word, Punctuation, Sentence "
            "(or WordBoundary, PunctuationBoundary, SentenceBoundary, or 0, 1, 2)",
            pointer=f"/document/{index}/boundaryType",
        )
    return kind


def azure_words(request: AzureInput) -> AdaptedDocument:
    """The words of a list of Azure `WordBoundary` events (rules in the module docstring).

    Raises:
        MalformedDocumentError: an unknown boundary type.
        TimeOrderError: an offset before the previous event's.
    """
    events = request.document
    words: list[SourceWord] = []
    notes: list[str] = []
    open_end: int | None = None  # index in words of a word still waiting for its end
    for index, event in enumerate(events):
        kind = boundary_kind(event, index)
        start_s = event.audio_offset / TICKS_PER_S
        if index and event.audio_offset < events[index - 1].audio_offset:
            raise TimeOrderError(
                f"event {index} ({event.text!r}) at audioOffset {event.audio_offset} ticks comes "
                f"after event {index - 1} at {events[index - 1].audio_offset} ticks: times go "
                "backwards; send the events in the order they fired",
                pointer=f"/document/{index}/audioOffset",
            )
        if open_end is not None:
            words[open_end] = replace(words[open_end], end_s=start_s)
            open_end = None
        if kind == "Punctuation":
            if words:
                last = words[-1]
                words[-1] = replace(last, trailing=last.trailing + event.text.strip())
            continue
        if kind == "Sentence":
            if words:
                words[-1] = replace(words[-1], boundary_after=True)
            continue
        split = split_token(event.text.strip())
        if not split.core:
            if words:
                words[-1] = replace(words[-1], trailing=words[-1].trailing + event.text.strip())
            continue
        end_s = (
            (event.audio_offset + event.duration) / TICKS_PER_S
            if event.duration is not None
            else start_s
        )
        words.append(
            SourceWord(
                text=split.core,
                start_s=start_s,
                end_s=end_s,
                pointer=f"/document/{index}",
                label=f"event {index}",
                trailing=split.trailing,
            )
        )
        if event.duration is None:
            open_end = len(words) - 1
    if open_end is not None:
        word = words[open_end]
        estimated = round(word.start_s + word_duration_s(word.text, request.language), 3)
        words[open_end] = replace(word, end_s=estimated, interpolated=True)
        notes.append(f"{word.label}: no duration; its end is estimated")
    if request.visemes:
        marks = _viseme_marks(request)
        return AdaptedDocument(
            words=attach_visemes(words, marks, request.language), notes=tuple(notes)
        )
    return AdaptedDocument(words=tuple(words), notes=tuple(notes))


def _viseme_marks(request: AzureInput) -> list[VisemeMark]:
    table = viseme_data().azure
    marks: list[VisemeMark] = []
    events = request.visemes or []
    for index, event in enumerate(events):
        pointer = f"/visemes/{index}"
        if index and event.audio_offset < events[index - 1].audio_offset:
            raise TimeOrderError(
                f"viseme event {index} (id {event.viseme_id}) at audioOffset "
                f"{event.audio_offset} ticks comes after viseme event {index - 1} at "
                f"{events[index - 1].audio_offset} ticks: times go backwards",
                pointer=f"{pointer}/audioOffset",
            )
        symbol = None if event.viseme_id == table.silence else table.symbols[str(event.viseme_id)]
        marks.append(
            VisemeMark(event.audio_offset / TICKS_PER_S, symbol, f"viseme event {index}", pointer)
        )
    return marks
