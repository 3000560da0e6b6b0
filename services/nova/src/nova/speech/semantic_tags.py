"""Semantic tagging by phrase look-up tables (§4.2: "phrases, consisting of lemmas and/or words,
are mapped to semantic tags").

A phrase table ``data/speech/semantic_tags.<language>.json`` maps, per tag of the registry, a
list of phrases. A phrase is a sequence of elements separated by spaces. An element matches a
word if it equals the word's lemma or its normalized surface form (token); an element written
with a leading ``=`` matches the surface form only (German ``=seine`` is the possessive, whereas
the lemma ``sein`` would also match ``ist``). So ``"there be"`` matches "there is", "there
were"; ``"crack down"`` matches "cracked down"; ``"death star"`` matches "Death Star".

Tagging runs left to right. At each word the longest phrase that matches from there wins; among
phrases of equal length the one matching more elements on the surface wins (``there's`` →
THERE_IS by its surface, not DEIC_THERE by its lemma ``there``), then the one listed first. The
words of a match are consumed, so each word lies in at most one tag span. A word in digits that
no phrase covers is tagged NUMBER (when the registry has NUMBER).

Tables are validated at load: every tag exists in the registry, no phrase or element is empty,
and no phrase appears twice within a language (under one tag or two).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib.resources.abc import Traversable
from types import MappingProxyType

from nova.speech._data_files import (
    check_language,
    phrase_table_file,
    read_json_model,
)
from nova.speech.errors import SpeechDataError
from nova.speech.tag_registry import TagRegistry
from nova.speech.tokens import is_numeral, normalize_word
from service_common.authored_data import AuthoredModel

NUMBER_TAG = "NUMBER"
"""The tag given to numerals written in digits that no phrase covers."""

SURFACE_ONLY_MARK = "="


@dataclass(frozen=True)
class TagSpan:
    """A semantic tag over words ``start_word`` to ``end_word - 1`` (``end_word`` exclusive,
    like a Python slice and like the spans of ``TaggedSpeech``)."""

    tag: str
    start_word: int
    end_word: int

    def __post_init__(self) -> None:
        if not 0 <= self.start_word < self.end_word:
            raise ValueError(
                f"TagSpan {self.tag}: need 0 <= start_word < end_word, "
                f"got {self.start_word}..{self.end_word}"
            )

    @property
    def length(self) -> int:
        """Number of words covered."""
        return self.end_word - self.start_word


@dataclass(frozen=True)
class PhraseElement:
    """One element of a phrase: a lowercase lemma or word; ``surface_only`` for ``=word``."""

    text: str
    surface_only: bool = False

    def __str__(self) -> str:
        return SURFACE_ONLY_MARK + self.text if self.surface_only else self.text


@dataclass(frozen=True)
class Phrase:
    """A phrase of a table and the tag it maps to; ``origin`` locates it for error messages."""

    elements: tuple[PhraseElement, ...]
    tag: str
    origin: str

    def __post_init__(self) -> None:
        if not self.elements:
            raise ValueError(f"{self.origin}: a phrase needs at least one element")

    @property
    def text(self) -> str:
        """The phrase as written in a table, normalized: ``"crack down"``, ``"=seine"``."""
        return " ".join(str(element) for element in self.elements)

    def __len__(self) -> int:
        return len(self.elements)


@dataclass(frozen=True)
class PhraseTable:
    """All phrases of one language, in file order."""

    language: str
    phrases: tuple[Phrase, ...]

    def __len__(self) -> int:
        return len(self.phrases)

    def by_tag(self) -> Mapping[str, tuple[Phrase, ...]]:
        """Phrases grouped by tag, in file order."""
        grouped: dict[str, list[Phrase]] = {}
        for phrase in self.phrases:
            grouped.setdefault(phrase.tag, []).append(phrase)
        return MappingProxyType({tag: tuple(phrases) for tag, phrases in grouped.items()})


def parse_phrase(text: str, tag: str, origin: str) -> Phrase:
    """Parse one authored phrase: elements separated by spaces, ``=`` marking surface-only.

    Raises:
        SpeechDataError: the phrase or one of its elements is empty, or an element contains
            characters that normalized words never carry (``"civil, war"``).
    """
    parts = text.split()
    if not parts:
        raise SpeechDataError(f"{origin}: empty phrase")
    elements: list[PhraseElement] = []
    for part in parts:
        surface_only = part.startswith(SURFACE_ONLY_MARK)
        word = part[1:] if surface_only else part
        normalized = normalize_word(word)
        if not normalized:
            raise SpeechDataError(f"{origin}: phrase {text!r} has an empty element {part!r}")
        if normalized != word.lower():
            raise SpeechDataError(
                f"{origin}: element {part!r} of phrase {text!r} normalizes to {normalized!r};"
                " write the word as the normalizer produces it"
            )
        elements.append(PhraseElement(normalized, surface_only))
    return Phrase(tuple(elements), tag, origin)


class PhraseTableFile(AuthoredModel):
    """``semantic_tags.<language>.json``: semantic tag -> the phrases that carry it."""

    language: str
    description: str
    phrases: dict[str, tuple[str, ...]]


def load_phrase_table(directory: Traversable, language: str, registry: TagRegistry) -> PhraseTable:
    """Read and validate ``semantic_tags.<language>.json`` from ``directory``.

    The file is ``{"language": ..., "description": ..., "phrases": {TAG: [phrase, ...]}}``.

    Raises:
        SpeechDataError: naming the file and the entry, for an unknown tag, an empty phrase or
            element, or a phrase that appears twice.
    """
    file_name = phrase_table_file(language)
    document = read_json_model(directory, file_name, PhraseTableFile)
    check_language(document.language, file_name, language)
    phrases: list[Phrase] = []
    first_seen: dict[tuple[str, ...], Phrase] = {}
    for tag, entries in document.phrases.items():
        if tag not in registry:
            raise SpeechDataError(
                f"{file_name}: phrases.{tag}: unknown tag {tag!r}, not in the registry "
                f"semantic_tags.json{registry.suggest(tag)}"
            )
        for index, entry in enumerate(entries):
            origin = f"{file_name}: phrases.{tag}[{index}]"
            phrase = parse_phrase(entry, tag, origin)
            key = tuple(element.text for element in phrase.elements)
            earlier = first_seen.get(key)
            if earlier is not None:
                raise SpeechDataError(
                    f"{origin}: phrase {entry!r} duplicates {earlier.origin} ({earlier.text!r});"
                    " a phrase maps to one tag only"
                )
            first_seen[key] = phrase
            phrases.append(phrase)
    return PhraseTable(language, tuple(phrases))


@dataclass(frozen=True)
class _CompiledPhrase:
    length: int
    texts: tuple[str, ...]
    surface_only: tuple[bool, ...]
    tag: str
    order: int


class SemanticTagger:
    """Longest-match-first tagging of one language's words; see the module docstring."""

    def __init__(self, table: PhraseTable, registry: TagRegistry) -> None:
        for phrase in table.phrases:
            if phrase.tag not in registry:
                raise SpeechDataError(f"{phrase.origin}: unknown tag {phrase.tag!r}")
        index: dict[str, list[_CompiledPhrase]] = {}
        for order, phrase in enumerate(table.phrases):
            compiled = _CompiledPhrase(
                len(phrase.elements),
                tuple(element.text for element in phrase.elements),
                tuple(element.surface_only for element in phrase.elements),
                phrase.tag,
                order,
            )
            index.setdefault(compiled.texts[0], []).append(compiled)
        # Longest first, so that shorter candidates are skipped once a longer one matched.
        self._index = {
            first: tuple(sorted(candidates, key=lambda phrase: (-phrase.length, phrase.order)))
            for first, candidates in index.items()
        }
        self._table = table
        self._number_tag = NUMBER_TAG if NUMBER_TAG in registry else None

    @property
    def language(self) -> str:
        """Language code of the phrase table."""
        return self._table.language

    @property
    def table(self) -> PhraseTable:
        """The phrase table this tagger looks phrases up in."""
        return self._table

    def tag(
        self,
        tokens: Sequence[str],
        lemmas: Sequence[str],
        fixed: Mapping[int, str] | None = None,
    ) -> tuple[TagSpan, ...]:
        """Tag spans over words given as normalized tokens and their lemmas (equal lengths).

        ``fixed`` maps word indices to tags decided beforehand by a rule outside the tables
        (German formal address); such a word gets a one-word span of its tag and no phrase may
        cover it. Spans are sorted, non-overlapping, and each covers at least one word.
        """
        if len(tokens) != len(lemmas):
            raise ValueError(f"{len(tokens)} tokens but {len(lemmas)} lemmas")
        fixed = fixed or {}
        count = len(tokens)
        spans: list[TagSpan] = []
        position = 0
        while position < count:
            fixed_tag = fixed.get(position)
            if fixed_tag is not None:
                spans.append(TagSpan(fixed_tag, position, position + 1))
                position += 1
                continue
            best = self._best_match(tokens, lemmas, position, fixed)
            if best is not None:
                spans.append(TagSpan(best.tag, position, position + best.length))
                position += best.length
                continue
            if self._number_tag is not None and is_numeral(tokens[position]):
                spans.append(TagSpan(self._number_tag, position, position + 1))
            position += 1
        return tuple(spans)

    def _best_match(
        self,
        tokens: Sequence[str],
        lemmas: Sequence[str],
        position: int,
        fixed: Mapping[int, str],
    ) -> _CompiledPhrase | None:
        token, lemma = tokens[position], lemmas[position]
        candidates = self._index.get(token, ())
        if lemma != token:
            candidates = candidates + self._index.get(lemma, ())
        best: _CompiledPhrase | None = None
        best_score = (0, -1, 0)
        remaining = len(tokens) - position
        for phrase in candidates:
            if phrase.length > remaining or phrase.length < best_score[0]:
                continue
            if fixed and any(position + offset in fixed for offset in range(1, phrase.length)):
                continue
            surface_hits = _match(phrase, tokens, lemmas, position)
            if surface_hits < 0:
                continue
            score = (phrase.length, surface_hits, -phrase.order)
            if score > best_score:
                best, best_score = phrase, score
        return best


def _match(
    phrase: _CompiledPhrase, tokens: Sequence[str], lemmas: Sequence[str], position: int
) -> int:
    """Number of elements matched on the surface, or -1 if the phrase does not match here."""
    surface_hits = 0
    for offset, text in enumerate(phrase.texts):
        if tokens[position + offset] == text:
            surface_hits += 1
        elif phrase.surface_only[offset] or lemmas[position + offset] != text:
            return -1
    return surface_hits
