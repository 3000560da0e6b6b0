"""Praat TextGrid (long "ooTextFile" or short form) -> words of its words tier.

Parsed with praatio (`parseTextgridStr`), the tier chosen by `tiers.choose_tier` (request
option ``tier``), empty and pause intervals skipped. Montreal Forced Aligner's TextGrids
(tiers ``words`` and ``phones``, or ``"SPEAKER - words"``) are read the same way; the phones
tier beside the words tier (`tiers.choose_phone_tier`, request options ``phone_tier`` and
``phones``) gives the words their phonemes (`phone_tier.attach_phones`, source 'aligner').
"""

from __future__ import annotations

import math
from typing import Any

from praatio.utilities import errors as praatio_errors
from praatio.utilities.textgrid_io import parseTextgridStr

from nova.speech_input.errors import EmptyDocumentError, MalformedDocumentError
from nova.speech_input.phone_tier import attach_phones
from nova.speech_input.request import TextGridInput
from nova.speech_input.source_words import AdaptedDocument
from nova.speech_input.tiers import Interval, choose_phone_tier, choose_tier, interval_words

INTERVAL_TIER = "IntervalTier"


def _seconds(value: object, where: str) -> float:
    try:
        seconds = float(str(value))
    except ValueError:
        raise MalformedDocumentError(
            f"{where}: {value!r} is not a number", pointer="/document"
        ) from None
    if not math.isfinite(seconds):
        raise MalformedDocumentError(f"{where}: {value!r} is not finite", pointer="/document")
    return seconds


def textgrid_words(request: TextGridInput) -> AdaptedDocument:
    """The words of a TextGrid's words tier.

    Raises:
        EmptyDocumentError: an empty document.
        MalformedDocumentError: not a TextGrid praatio can read, or the tier is a point tier.
        UnknownTierError: no such tier (lists the tiers present).
    """
    if not request.document.strip():
        raise EmptyDocumentError("The TextGrid document is empty.", pointer="/document")
    try:
        grid = parseTextgridStr(request.document, includeEmptyIntervals=True)
    except (
        praatio_errors.PraatioException,
        ValueError,
        IndexError,
        KeyError,
        AttributeError,
    ) as error:
        raise MalformedDocumentError(
            f"The document is not a Praat TextGrid in long or short text form "
            f"({type(error).__name__}: {error})",
            pointer="/document",
        ) from None
    tiers = {str(t["name"]): t for t in grid["tiers"]}
    pointer = "/tier" if request.tier else "/document"
    name = choose_tier(list(tiers), request.tier, pointer=pointer)
    words = interval_words(_intervals(tiers[name], name, pointer), name)
    if not request.phones:
        return AdaptedDocument(words=tuple(words), tier=name)
    phone_pointer = "/phone_tier" if request.phone_tier else "/document"
    phone_tier = choose_phone_tier(list(tiers), name, request.phone_tier, pointer=phone_pointer)
    if phone_tier is None:
        return AdaptedDocument(words=tuple(words), tier=name)
    phones = _intervals(tiers[phone_tier], phone_tier, phone_pointer)
    attached = attach_phones(words, phones, phone_tier, request.language)
    return AdaptedDocument(words=attached.words, tier=name, notes=attached.notes)


def _intervals(tier: Any, name: str, pointer: str) -> list[Interval]:
    """The intervals of a praatio tier dictionary.

    Raises:
        MalformedDocumentError: a point tier, or a time that is not a finite number.
    """
    if tier["class"] != INTERVAL_TIER:
        raise MalformedDocumentError(
            f"Tier {name!r} is a point tier ({tier['class']}); words and phones need interval "
            "tiers",
            pointer=pointer,
        )
    return [
        Interval(
            number=k,
            start_s=_seconds(entry[0], f"interval {k} of tier {name!r}"),
            end_s=_seconds(entry[1], f"interval {k} of tier {name!r}"),
            label=str(entry[2]),
            pointer="/document",
        )
        for k, entry in enumerate(tier["entries"], start=1)
    ]
