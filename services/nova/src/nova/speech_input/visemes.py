"""Vendor viseme marks -> phonemes inside the words (phoneme_source 'vendor').

Amazon Polly's `viseme` speech marks and Azure's `VisemeReceived` events give a mouth shape and
the time it begins. `nova/data/phonetics/visemes.json` maps each to an inventory symbol; a
silence viseme (Polly `sil`, Azure 0) is a pause. Rules, with `VISEME_TOLERANCE_S`:

* Every non-silence mark belongs to the word whose span contains its time (a mark up to the
  tolerance before a word's start belongs to it); a mark in no word is a `VisemeMismatchError`
  naming the mark and the nearest word.
* Every word gets at least one mark, else a `VisemeMismatchError` naming the word.
* A phoneme runs from its mark (or the word's start) to the next mark of any kind (or the
  word's end), clipped to the word.
* Stress: the word's lexical transcription (G2P) is transferred onto the visemes
  (`nova.phonetics.timing.transfer_stress`); without G2P for the language, stress is 0.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Final

from gesture_schemas.phonemes import Phoneme
from nova.phonetics.errors import PhoneticsError
from nova.phonetics.g2p import word_phones
from nova.phonetics.timing import TIME_DECIMALS, transfer_stress
from nova.speech_input.errors import VisemeMismatchError
from nova.speech_input.source_words import SourceWord

VISEME_TOLERANCE_S: Final = 0.02
"""A viseme may begin this much (s) before its word's start: vendors report the word's first
mouth shape a frame early (Azure's viseme offsets are on a coarser grid than its words')."""


@dataclass(frozen=True)
class VisemeMark:
    """One vendor viseme: its start (s), inventory symbol (None: silence), and how errors name
    it (`label`, `pointer` into the speech request)."""

    time_s: float
    symbol: str | None
    label: str
    pointer: str


def _nearest_word(words: Sequence[SourceWord], time_s: float) -> SourceWord:
    return min(words, key=lambda w: min(abs(w.start_s - time_s), abs(w.end_s - time_s)))


def attach_visemes(
    words: Sequence[SourceWord], marks: Sequence[VisemeMark], language: str
) -> tuple[SourceWord, ...]:
    """`words` with phonemes from `marks` (in time order); rules in the module docstring.

    Raises:
        VisemeMismatchError: a mark outside every word, or a word without a mark.
    """
    starts = [w.start_s for w in words]
    assigned: list[list[int]] = [[] for _ in words]
    for k, mark in enumerate(marks):
        if mark.symbol is None:
            continue
        index = bisect_right(starts, mark.time_s + VISEME_TOLERANCE_S) - 1
        word = words[index] if index >= 0 else None
        if not words:
            raise VisemeMismatchError(
                f"{mark.label} (viseme {mark.symbol!r} at {mark.time_s:g} s) lies in no word: "
                "the speech has no words. Send the viseme marks of the same synthesis as the "
                "words.",
                pointer=mark.pointer,
            )
        if word is None or mark.time_s > word.end_s + VISEME_TOLERANCE_S:
            near = _nearest_word(words, mark.time_s)
            raise VisemeMismatchError(
                f"{mark.label} (viseme {mark.symbol!r} at {mark.time_s:g} s) lies in no word; "
                f"the nearest is {near.label} ({near.text!r}, {near.start_s:g}–{near.end_s:g} s). "
                "Send the viseme marks of the same synthesis as the words.",
                pointer=mark.pointer,
            )
        assigned[index].append(k)
    result: list[SourceWord] = []
    for word, indices in zip(words, assigned, strict=True):
        if not indices:
            raise VisemeMismatchError(
                f"{word.label} ({word.text!r}, {word.start_s:g}–{word.end_s:g} s) has no viseme "
                "mark: the viseme stream does not cover the words. Send every viseme mark of "
                "the synthesis, or none.",
                pointer=word.pointer,
            )
        symbols: list[str] = []
        spans: list[tuple[float, float]] = []
        for k in indices:
            mark = marks[k]
            start_s = min(max(mark.time_s, word.start_s), word.end_s)
            following = marks[k + 1].time_s if k + 1 < len(marks) else word.end_s
            end_s = min(max(following, start_s), word.end_s)
            assert mark.symbol is not None  # silences were skipped above
            symbols.append(mark.symbol)
            spans.append((round(start_s, TIME_DECIMALS), round(end_s, TIME_DECIMALS)))
        try:
            lexical = word_phones(word.text, language)
        except PhoneticsError:
            lexical = ()
        stress = transfer_stress(symbols, [e - s for s, e in spans], lexical)
        phonemes = tuple(
            Phoneme(symbol=sym, start=s, end=e, stress=st)
            for sym, (s, e), st in zip(symbols, spans, stress, strict=True)
        )
        result.append(replace(word, phonemes=phonemes, phoneme_source="vendor"))
    return tuple(result)
