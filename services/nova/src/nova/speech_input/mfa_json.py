"""Montreal Forced Aligner JSON (``--output_format json``) -> words of its words tier.

MFA writes ``{"start": 0, "end": D, "tiers": {"words": {"type": "interval", "entries":
[[start, end, label], ...]}, "phones": {...}}}``, with tiers ``"SPEAKER - words"`` when a file
has several speakers. The tier is chosen by `tiers.choose_tier`; pause labels are skipped. The
phones tier beside it gives the words their phonemes (`phone_tier.attach_phones`), as for a
TextGrid.
"""

from __future__ import annotations

from collections.abc import Mapping

from nova.speech_input.phone_tier import attach_phones
from nova.speech_input.request import MfaJsonInput, MfaTier
from nova.speech_input.source_words import AdaptedDocument, pointer_token
from nova.speech_input.tiers import Interval, choose_phone_tier, choose_tier, interval_words


def mfa_json_words(request: MfaJsonInput) -> AdaptedDocument:
    """The words of an MFA JSON alignment.

    Raises:
        UnknownTierError: no such tier (lists the tiers present).
    """
    tiers = request.document.tiers
    name = choose_tier(
        list(tiers), request.tier, pointer="/tier" if request.tier else "/document/tiers"
    )
    words = interval_words(_intervals(tiers, name), name)
    if not request.phones:
        return AdaptedDocument(words=tuple(words), tier=name)
    phone_tier = choose_phone_tier(
        list(tiers),
        name,
        request.phone_tier,
        pointer="/phone_tier" if request.phone_tier else "/document/tiers",
    )
    if phone_tier is None:
        return AdaptedDocument(words=tuple(words), tier=name)
    attached = attach_phones(words, _intervals(tiers, phone_tier), phone_tier, request.language)
    return AdaptedDocument(words=attached.words, tier=name, notes=attached.notes)


def _intervals(tiers: Mapping[str, MfaTier], name: str) -> list[Interval]:
    base = f"/document/tiers/{pointer_token(name)}/entries"
    return [
        Interval(number=k + 1, start_s=start, end_s=end, label=label, pointer=f"{base}/{k}")
        for k, (start, end, label) in enumerate(tiers[name].entries)
    ]
