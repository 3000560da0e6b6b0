"""Affiliate slots: the tagged word spans that may carry a gesture's lexical affiliate.

A gesture's lexical affiliate must lie on a semantically tagged word (so that the profile's
P̂(l|s) of §4.2 is meaningful) whose tag some lexeme of the speaker accepts
(``lexeme_tags.json``). Each tag span of the analyzer is one slot; the slot remembers whether it
lies in a rheme, since §5.2.1 creates gestures from the tags of rhemes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from gesture_schemas.enums import InformationKind
from gesture_schemas.speech import InformationSpan, Word
from nova.speech.protocols import TagSpanLike


@dataclass(frozen=True)
class AffiliateSlot:
    """A tag span that can be a lexical affiliate.

    Attributes:
        tag: the semantic tag.
        start_word, end_word: the span (``end_word`` exclusive).
        start_s, end_s: start of its first word and end of its last word, in seconds.
        in_rheme: whether the span starts inside a rheme.
    """

    tag: str
    start_word: int
    end_word: int
    start_s: float
    end_s: float
    in_rheme: bool


def affiliate_slots(
    words: Sequence[Word],
    tags: Sequence[TagSpanLike],
    information: Sequence[InformationSpan],
    accepted_tags: Mapping[str, float],
) -> tuple[AffiliateSlot, ...]:
    """Slots for every tag span whose tag is in ``accepted_tags``, ordered by time.

    Args:
        words: the timed words.
        tags: the analyzer's tag spans (sorted, disjoint).
        information: theme/rheme/focus spans.
        accepted_tags: tags some lexeme of the speaker accepts (values unused here).
    """
    in_rheme = [False] * len(words)
    for span in information:
        if span.kind is InformationKind.RHEME:
            for i in range(span.start_word, span.end_word):
                in_rheme[i] = True
    return tuple(
        AffiliateSlot(
            tag=span.tag,
            start_word=span.start_word,
            end_word=span.end_word,
            start_s=words[span.start_word].start,
            end_s=words[span.end_word - 1].end,
            in_rheme=in_rheme[span.start_word],
        )
        for span in tags
        if span.tag in accepted_tags
    )
