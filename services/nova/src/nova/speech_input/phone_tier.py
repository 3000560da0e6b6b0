"""A forced aligner's phones tier -> phonemes inside the words (phoneme_source 'aligner').

Montreal Forced Aligner (and other Kaldi/HTK aligners) write a ``phones`` tier beside the
``words`` tier: one interval per phone, its label ARPAbet or IPA (`nova.phonetics.
aligner_labels`). Rules, with `PHONE_TOLERANCE_S`:

* A pause interval (tiers.json `pause_labels`: empty, ``sil``, ``sp``) is no phone.
* Every other interval lies inside one word's span (start and end within the tolerance), else
  a `PhoneTierMismatchError` naming the interval and the nearest word; its label is a known
  phone or spoken noise, else a `PhoneTierMismatchError` naming the word, the interval and
  what a label may be.
* Every word gets at least one phone or noise interval, else a `PhoneTierMismatchError`
  naming the word (the tier is not the alignment of these words). A word aligned only as
  noise (``spn``: a word the aligner's dictionary lacked) keeps no phonemes, and a note says
  so; planning's G2P gives it some.
* A phoneme runs over its interval, clipped to the word. Stress: as ARPAbet states it (a vowel
  without a digit and every consonant 0), else transferred from the word's lexical
  transcription (G2P, `nova.phonetics.timing.transfer_stress`); without G2P for the language 0.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Final

from gesture_schemas.phonemes import PHONEME_SPAN_TOLERANCE_S, Phoneme, Stress
from nova.phonetics.aligner_labels import accepted_labels_hint, aligner_phone, is_noise
from nova.phonetics.errors import PhoneticsError
from nova.phonetics.g2p import word_phones
from nova.phonetics.timing import TIME_DECIMALS, transfer_stress
from nova.speech_input.data_files import tier_data
from nova.speech_input.errors import PhoneTierMismatchError
from nova.speech_input.source_words import SourceWord
from nova.speech_input.tiers import Interval

MAX_PHONEMES_PER_WORD: Final = 64
"""The contract's limit (`Word.phonemes`)."""
PHONE_TOLERANCE_S: Final = PHONEME_SPAN_TOLERANCE_S
"""A phone may reach this far (s) past its word's edges: aligners write the shared boundary
of a word and its phones as the same rounded number, so they meet within a millisecond."""


@dataclass(frozen=True)
class AttachedPhones:
    """The words with their aligned phonemes, and a note per word aligned only as noise."""

    words: tuple[SourceWord, ...]
    notes: tuple[str, ...]


def _describe(interval: Interval, tier: str) -> str:
    return (
        f"interval {interval.number} of tier {tier!r} ({interval.label.strip()!r}, "
        f"{interval.start_s:g}–{interval.end_s:g} s)"
    )


def _word_of(words: Sequence[SourceWord], starts: Sequence[float], interval: Interval) -> int:
    """Index of the word whose span holds the interval, or -1."""
    index = bisect_right(starts, interval.start_s + PHONE_TOLERANCE_S) - 1
    if index < 0:
        return -1
    word = words[index]
    inside = (
        interval.start_s >= word.start_s - PHONE_TOLERANCE_S
        and interval.end_s <= word.end_s + PHONE_TOLERANCE_S
    )
    return index if inside else -1


def _nearest(words: Sequence[SourceWord], interval: Interval) -> SourceWord:
    middle_s = 0.5 * (interval.start_s + interval.end_s)
    return min(words, key=lambda w: min(abs(w.start_s - middle_s), abs(w.end_s - middle_s)))


def attach_phones(
    words: Sequence[SourceWord], phones: Sequence[Interval], tier: str, language: str
) -> AttachedPhones:
    """`words` (in time order) with phonemes from the phones tier `tier` (rules in the module
    docstring).

    Raises:
        PhoneTierMismatchError: a phone outside every word, an unknown label, a word without
            a phone.
    """
    pauses = tier_data().pause_labels
    starts = [w.start_s for w in words]
    assigned: list[list[Interval]] = [[] for _ in words]
    noise = [False] * len(words)
    for interval in phones:
        label = interval.label.strip()
        if label in pauses and not is_noise(label):
            continue
        index = _word_of(words, starts, interval) if words else -1
        if index < 0:
            if words:
                near = _nearest(words, interval)
                where = f"; the nearest word is {near.label} ({near.text!r}, {_span(near)})"
            else:
                where = ": the speech has no words"
            raise PhoneTierMismatchError(
                f"{_describe(interval, tier)} lies in no word's span{where}. Send the phones "
                "tier of the same alignment as the words tier.",
                pointer=interval.pointer,
            )
        if is_noise(label):
            noise[index] = True
            continue
        if aligner_phone(label) is None:
            word = words[index]
            raise PhoneTierMismatchError(
                f"{_describe(interval, tier)} in {word.label} ({word.text!r}) is no known phone "
                f"label; a phone label is {accepted_labels_hint()}.",
                pointer=interval.pointer,
            )
        assigned[index].append(interval)
    result: list[SourceWord] = []
    notes: list[str] = []
    for word, intervals, is_noisy in zip(words, assigned, noise, strict=True):
        if not intervals:
            if not is_noisy:
                raise PhoneTierMismatchError(
                    f"{word.label} ({word.text!r}, {_span(word)}) has no phone in tier "
                    f"{tier!r}: the phones tier does not cover the words. Send the phones tier "
                    "of the same alignment, or none.",
                    pointer=word.pointer,
                )
            notes.append(
                f"{word.label} ({word.text!r}) is aligned as spoken noise in tier {tier!r}: "
                "no aligned phonemes for it."
            )
            result.append(word)
            continue
        result.append(replace(word, phonemes=_phonemes(word, intervals, tier, language),
                              phoneme_source="aligner"))  # fmt: skip
    return AttachedPhones(tuple(result), tuple(notes))


def _span(word: SourceWord) -> str:
    return f"{word.start_s:g}–{word.end_s:g} s"


def _phonemes(
    word: SourceWord, intervals: Sequence[Interval], tier: str, language: str
) -> tuple[Phoneme, ...]:
    parsed = [aligner_phone(i.label.strip()) for i in intervals]
    symbols = [p.symbol for p in parsed if p is not None]
    if len(intervals) > MAX_PHONEMES_PER_WORD:
        raise PhoneTierMismatchError(
            f"{word.label} ({word.text!r}) has {len(intervals)} phones in tier {tier!r}, more "
            f"than a word may carry ({MAX_PHONEMES_PER_WORD}): is the words tier missing "
            "words?",
            pointer=word.pointer,
        )
    spans: list[tuple[float, float]] = []
    for k, interval in enumerate(intervals):
        if k and interval.start_s < intervals[k - 1].end_s - PHONE_TOLERANCE_S:
            raise PhoneTierMismatchError(
                f"{_describe(interval, tier)} in {word.label} ({word.text!r}) starts before "
                f"{_describe(intervals[k - 1], tier)} ends: phones must come in time order "
                "and not overlap",
                pointer=interval.pointer,
            )
        start_s = min(max(interval.start_s, word.start_s, spans[-1][1] if spans else 0.0),
                      word.end_s)  # fmt: skip
        end_s = min(max(interval.end_s, start_s), word.end_s)
        spans.append((round(start_s, TIME_DECIMALS), round(end_s, TIME_DECIMALS)))
    stated = [p.stress for p in parsed if p is not None]
    stress: list[Stress]
    if any(s is not None for s in stated):
        stress = [0 if s is None else s for s in stated]
    else:
        try:
            lexical = word_phones(word.text, language)
        except PhoneticsError:
            lexical = ()
        stress = transfer_stress(symbols, [e - s for s, e in spans], lexical)
    return tuple(
        Phoneme(symbol=symbol, start=s, end=e, stress=st)
        for symbol, (s, e), st in zip(symbols, spans, stress, strict=True)
    )
