"""Choosing the words tier of a TextGrid or MFA alignment, and reading its intervals.

Without a requested name: the first of `tiers.json`'s `word_tier_names` that is present, else
the only tier whose name ends in a speaker suffix (MFA writes ``"SPEAKER - words"`` per speaker
when a file has several). The phones tier beside it, likewise (`choose_phone_tier`). Intervals
whose label is a pause label (empty, ``sil``, ``sp``, ...) are pauses and are skipped.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from nova.speech_input.data_files import tier_data
from nova.speech_input.errors import UnknownTierError
from nova.speech_input.punctuation import split_token
from nova.speech_input.source_words import SourceWord


def choose_tier(names: Sequence[str], requested: str | None, *, pointer: str) -> str:
    """The name of the words tier among ``names``.

    Raises:
        UnknownTierError: the requested name is absent, no known name is present, or several
            speaker tiers are (the message lists the tiers present).
    """
    listed = ", ".join(repr(n) for n in names) or "none"
    if requested is not None:
        if requested in names:
            return requested
        raise UnknownTierError(
            f"No tier named {requested!r}; the tiers present are {listed}",
            tiers=names,
            pointer=pointer,
        )
    data = tier_data()
    for candidate in data.word_tier_names:
        if candidate in names:
            return candidate
    speakers = [n for n in names if n.endswith(data.speaker_tier_suffixes)]
    if len(speakers) == 1:
        return speakers[0]
    if speakers:
        raise UnknownTierError(
            f"Several speakers' word tiers ({', '.join(repr(n) for n in speakers)}); name one "
            "with the request's 'tier'",
            tiers=names,
            pointer=pointer,
        )
    raise UnknownTierError(
        f"No words tier: looked for {', '.join(data.word_tier_names)} or '<speaker> - words'; "
        f"the tiers present are {listed}; name one with the request's 'tier'",
        tiers=names,
        pointer=pointer,
    )


def choose_phone_tier(
    names: Sequence[str], words_tier: str, requested: str | None, *, pointer: str
) -> str | None:
    """The name of the phones tier beside `words_tier`, or None when there is none.

    Without a requested name: the speaker's own (``"A - phones"`` beside ``"A - words"``),
    else the first of `tiers.json`'s `phone_tier_names` that is present.

    Raises:
        UnknownTierError: the requested name is absent (the message lists the tiers present).
    """
    if requested is not None:
        if requested in names:
            return requested
        listed = ", ".join(repr(n) for n in names) or "none"
        raise UnknownTierError(
            f"No phones tier named {requested!r}; the tiers present are {listed}",
            tiers=names,
            pointer=pointer,
        )
    data = tier_data()
    for suffix in data.speaker_tier_suffixes:
        if words_tier.endswith(suffix):
            speaker = words_tier.removesuffix(suffix)
            for phone_suffix in data.speaker_phone_tier_suffixes:
                if speaker + phone_suffix in names:
                    return speaker + phone_suffix
    return next((n for n in data.phone_tier_names if n in names), None)


@dataclass(frozen=True)
class Interval:
    """One interval of a tier: 1-based index as Praat counts, times in seconds, label."""

    number: int
    start_s: float
    end_s: float
    label: str
    pointer: str


def interval_words(intervals: Sequence[Interval], tier: str) -> list[SourceWord]:
    """Words from a tier's intervals; pauses skipped, edge punctuation split off."""
    pauses = tier_data().pause_labels
    words: list[SourceWord] = []
    for interval in intervals:
        label = interval.label.strip()
        if label in pauses:
            continue
        split = split_token(label)
        words.append(
            SourceWord(
                text=split.core or label,
                start_s=interval.start_s,
                end_s=interval.end_s,
                pointer=interval.pointer,
                label=f"interval {interval.number} of tier {tier!r}",
                trailing=split.trailing,
            )
        )
    return words
