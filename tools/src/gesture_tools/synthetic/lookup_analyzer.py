"""A minimal phrase-lookup analyzer for tests and benchmarks (not the production one).

It satisfies `nova.planner.analysis.Analyzer`: lemmas are the words lower-cased without edge
punctuation, and tags come from a phrase table, longest match first, left to right. Production
code uses `nova.speech.SpeechAnalyzer`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from nova.planner.content_words import normalize_token, primary_language


@dataclass(frozen=True)
class LookupTagSpan:
    tag: str
    start_word: int
    end_word: int


@dataclass(frozen=True)
class LookupAnalysis:
    lemmas: tuple[str, ...]
    tags: tuple[LookupTagSpan, ...]


class UnsupportedLookupLanguageError(ValueError):
    """The lookup analyzer has no table for the language."""


class LookupAnalyzer:
    """Tags phrases of a table `phrase -> tag` (phrases lower-case, words separated by
    spaces)."""

    def __init__(self, phrases: Mapping[str, str], languages: Sequence[str] = ("de", "en")):
        self._phrases = {tuple(p.split()): tag for p, tag in phrases.items()}
        self._longest = max((len(p) for p in self._phrases), default=0)
        self.supported_languages = tuple(sorted(languages))

    def analyze(self, words: Sequence[str], language: str) -> LookupAnalysis:
        if primary_language(language) not in self.supported_languages:
            raise UnsupportedLookupLanguageError(
                f"unsupported language {language!r}; supported languages: "
                f"{', '.join(self.supported_languages)}"
            )
        tokens = tuple(normalize_token(w) for w in words)
        spans: list[LookupTagSpan] = []
        i = 0
        while i < len(tokens):
            for length in range(min(self._longest, len(tokens) - i), 0, -1):
                tag = self._phrases.get(tokens[i : i + length])
                if tag is not None:
                    spans.append(LookupTagSpan(tag, i, i + length))
                    i += length
                    break
            else:
                i += 1
        return LookupAnalysis(tokens, tuple(spans))
