"""Theme, rheme and focus per utterance (§4.1.1), by a documented heuristic.

The paper's coders annotated information structure by hand (Steedman 2000). For the demo
texts a reviewable rule stands in for them, one utterance at a time:

1. Leading connectives (``and``, ``but``, ``so``; ``und``, ``aber``, ...) link the utterance to
   the previous one and stay outside theme and rheme.
2. **Theme**: the words before the first finite verb of the closed list ``theme_verbs``, when
   that verb is the 2nd to 6th word after the connectives and at least two words follow it. This
   is the subject or topicalized phrase of a declarative clause (the German *Vorfeld*), which
   "links the utterance to the previous discourse". Questions starting with their verb, short
   utterances and verbless fragments get no theme.
3. **Rheme**: the rest of the utterance.
4. **Focus**: the word(s) the author marked as emphasized (``*word*``), which may lie in the
   theme or the rheme (§4.1.1: "the emphasized word or phrase is the rheme's focus"); else the
   last content word of the rheme (a word not in ``function_words``), the default nuclear accent
   of English and German and the default the contract names for unannotated speech.
"""

from __future__ import annotations

from gesture_schemas.enums import InformationKind
from gesture_schemas.speech import InformationSpan
from gesture_tools.demo.spec import LanguageModel
from gesture_tools.demo.texts import MonologueText, TextSpan

THEME_VERB_FIRST = 1
"""The theme verb may be at this word offset at the earliest (the theme has >= 1 word)."""
THEME_VERB_LAST = 5
"""... and at this offset at the latest (the theme has <= 5 words)."""
MIN_RHEME_AFTER_VERB = 2
"""The rheme starting at the theme verb has at least this many words."""


def _lower(text: str) -> str:
    return text.lower().replace("\u2019", "'")


def _utterance_structure(
    text: MonologueText, utterance: TextSpan, model: LanguageModel
) -> list[InformationSpan]:
    a, b = utterance.start_word, utterance.end_word
    lowered = [_lower(text.words[i].text) for i in range(a, b)]
    first = 0
    while first < len(lowered) - 1 and lowered[first] in model.connectives:
        first += 1
    spans: list[InformationSpan] = []
    rheme_start = a + first
    last_offset = min(first + THEME_VERB_LAST, len(lowered) - MIN_RHEME_AFTER_VERB)
    for offset in range(first + THEME_VERB_FIRST, last_offset + 1):
        if lowered[offset] in model.theme_verbs:
            spans.append(
                InformationSpan(
                    kind=InformationKind.THEME, start_word=a + first, end_word=a + offset
                )
            )
            rheme_start = a + offset
            break
    spans.append(InformationSpan(kind=InformationKind.RHEME, start_word=rheme_start, end_word=b))

    emphasized = [i for i in range(a, b) if text.words[i].emphasized]
    if emphasized:
        # Consecutive emphasized words form one focus phrase; the first phrase is the focus.
        end = emphasized[0] + 1
        while end < b and text.words[end].emphasized:
            end += 1
        spans.append(
            InformationSpan(kind=InformationKind.FOCUS, start_word=emphasized[0], end_word=end)
        )
    else:
        content = [
            i
            for i in range(rheme_start, b)
            if _lower(text.words[i].text) not in model.function_words
        ]
        focus = content[-1] if content else b - 1
        spans.append(
            InformationSpan(kind=InformationKind.FOCUS, start_word=focus, end_word=focus + 1)
        )
    return spans


def information_structure(text: MonologueText, model: LanguageModel) -> tuple[InformationSpan, ...]:
    """Theme (where the rule finds one), rheme and focus spans of every utterance, ordered by
    start word and then theme, rheme, focus."""
    order = {InformationKind.THEME: 0, InformationKind.RHEME: 1, InformationKind.FOCUS: 2}
    spans = [s for u in text.utterances for s in _utterance_structure(text, u, model)]
    return tuple(sorted(spans, key=lambda s: (s.start_word, order[s.kind], s.end_word)))
