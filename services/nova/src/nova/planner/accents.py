"""Accented words for the face (paper §6): the focus words of the generation graph.

The graph's focus arcs include its default (the last content word of an utterance without
information structure). With `content_words_only` (the face rules' choice), function words in
a focus span are not accented unless the span has no content word.
"""

from __future__ import annotations

from functools import lru_cache

from nova.planner.content_words import is_content_word
from nova.planner.graph import ArcKind, GenerationGraph

CONTENT_CACHE_WORDS = 65_536
"""Distinct (word, language) pairs whose content-word test is kept (as the G2P lexicon)."""


@lru_cache(maxsize=CONTENT_CACHE_WORDS)
def _is_content(text: str, language: str) -> bool:
    # Per written word, not per request: the test strips, lower-cases and looks up the word,
    # which for every focus word of every request cost more than the rest of this function.
    return is_content_word(text, language)


def accented_words(graph: GenerationGraph, *, content_words_only: bool) -> tuple[int, ...]:
    """Indices of the accented words, sorted."""
    accented: set[int] = set()
    for arc in graph.of(ArcKind.FOCUS):
        indices = range(arc.start_word, arc.end_word)
        content = [i for i in indices if _is_content(graph.words[i].text, graph.language)]
        accented.update(content if content_words_only and content else indices)
    return tuple(sorted(accented))
