"""Accented words for the face (paper §6): the focus words of the generation graph.

The graph's focus arcs include its default (the last content word of an utterance without
information structure). With `content_words_only` (the face rules' choice), function words in
a focus span are not accented unless the span has no content word.
"""

from __future__ import annotations

from nova.planner.content_words import is_content_word
from nova.planner.graph import ArcKind, GenerationGraph


def accented_words(graph: GenerationGraph, *, content_words_only: bool) -> tuple[int, ...]:
    """Indices of the accented words, sorted."""
    accented: set[int] = set()
    for arc in graph.of(ArcKind.FOCUS):
        indices = range(arc.start_word, arc.end_word)
        content = [i for i in indices if is_content_word(graph.words[i].text, graph.language)]
        accented.update(content if content_words_only and content else indices)
    return tuple(sorted(accented))
