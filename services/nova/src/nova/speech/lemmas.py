"""Lemmatization for English and German (§4.2: "striking→strike, won→win").

A lemma is always one lowercase token (no spaces). For one word the decisions are, in order:

1. A word without letters or digits has the lemma ``""``.
2. The language's override table ``data/speech/lemma_overrides.<language>.json`` wins. It holds
   the forms simplemma gets wrong or that the tag tables need as they are (``won`` → ``win``,
   ``felt`` → ``feel``, ``media`` → ``media``; German ``gedacht`` → ``denken``).
3. A numeral written in digits is its own lemma (``"1999"``).
4. Clitics. An English negative contraction has the lemma ``not`` (``don't``, ``can't``,
   ``won't``, ``isn't``; ``dont`` and ``cannot`` via the override table): the negation, not the
   auxiliary, is what the tag tables and the gesture profiles care about, and one word with one
   timing can carry one lemma only. Any other clitic (English ``'s 're 've 'll 'd 'm``, German
   ``'s``) is dropped and the host is lemmatized: ``I'm`` → ``i``, ``there's`` → ``there``,
   ``Empire's`` → ``empire``, ``gibt's`` → ``geben``. The phrase tables can still match the
   surface form (``there's`` → THERE_IS).
5. ``simplemma.lemmatize`` on the word with its case kept, lowercased afterwards. German needs
   the case: ``Bücher`` → ``buch`` but ``buch`` → ``buchen``, ``Liebe`` → ``liebe`` but ``liebe``
   → ``lieben``; text for German should therefore keep its capitalization. Where simplemma's
   German lexicon returns a pre-1996 spelling with ß for a word spelled with ss (``Prozess`` →
   ``Prozeß``), the lemma is respelled with ss.

Known limits: simplemma has no context, so homographs get one lemma (German ``sein`` for both
"his" and "to be", English ``lie`` for both "lie" and "lay"); the phrase tables work around the
cases that matter with surface-only elements.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from importlib.resources.abc import Traversable
from types import MappingProxyType
from typing import Annotated

from pydantic import Field

from nova.speech._data_files import (
    check_language,
    lemma_override_file,
    packaged_data_directory,
    read_json_model,
)
from nova.speech.errors import SpeechDataError
from nova.speech.languages import SUPPORTED_LANGUAGES, normalize_language
from nova.speech.tokens import clean_word, is_numeral, normalize_word, split_clitic
from service_common.authored_data import AuthoredModel

_CACHE_LIMIT = 200_000


class LemmaOverridesFile(AuthoredModel):
    """``lemma_overrides.<language>.json``: word (as normalized) -> its lemma."""

    language: str
    description: str
    overrides: dict[str, Annotated[str, Field(min_length=1)]]


def load_lemma_overrides(directory: Traversable, language: str) -> Mapping[str, str]:
    """Read and validate ``lemma_overrides.<language>.json`` from ``directory``.

    The file is ``{"language": ..., "description": ..., "overrides": {word: lemma}}``. Keys are
    normalized like words (so ``"Won"`` and ``"won"`` would be duplicates); a lemma is one
    lowercase token.

    Raises:
        SpeechDataError: naming the file and the offending entry.
    """
    file_name = lemma_override_file(language)
    document = read_json_model(directory, file_name, LemmaOverridesFile)
    check_language(document.language, file_name, language)
    overrides: dict[str, str] = {}
    for key, lemma in document.overrides.items():
        where = f"{file_name}: overrides[{key!r}]"
        token = normalize_word(key)
        if not token:
            raise SpeechDataError(f"{where}: the word is empty after normalization")
        if token in overrides:
            raise SpeechDataError(f"{where}: duplicates the entry {token!r} after normalization")
        if lemma != lemma.strip().lower() or any(character.isspace() for character in lemma):
            raise SpeechDataError(
                f"{where}: a lemma is one lowercase token without spaces, got {lemma!r}"
            )
        overrides[token] = lemma
    return MappingProxyType(overrides)


class Lemmatizer:
    """Maps words to lemmas for the supported languages; see the module docstring for the rules.

    Build it with :meth:`load`. Lemmas of words already seen are cached.
    """

    def __init__(self, overrides: Mapping[str, Mapping[str, str]]) -> None:
        """``overrides`` maps each language code to its override table (normalized word → lemma)."""
        self._overrides = {
            language: MappingProxyType(dict(table)) for language, table in overrides.items()
        }
        self._languages = tuple(sorted(self._overrides))
        self._cache: dict[tuple[str, str], str] = {}

    @classmethod
    def load(cls, data_dir: Traversable | None = None) -> Lemmatizer:
        """Read the override tables of all supported languages and warm up simplemma.

        Without ``data_dir`` the packaged tables are used and the instance is shared.
        """
        if data_dir is None:
            return _packaged_lemmatizer()
        lemmatizer = cls(
            {language: load_lemma_overrides(data_dir, language) for language in SUPPORTED_LANGUAGES}
        )
        lemmatizer.warm_up()
        return lemmatizer

    @property
    def languages(self) -> tuple[str, ...]:
        """Language codes this lemmatizer has override tables for, sorted."""
        return self._languages

    def overrides(self, language: str) -> Mapping[str, str]:
        """The override table of ``language`` (normalized word → lemma)."""
        return self._overrides[normalize_language(language, self._languages)]

    def warm_up(self) -> None:
        """Load simplemma's dictionaries now, so that the first request does not pay for it."""
        for language in self._languages:
            _simplemma_lemma("test", language)

    def lemmatize(self, word: str, language: str) -> str:
        """The lemma of one word as it appears in speech (any case, punctuation attached).

        Raises:
            UnsupportedLanguageError: for a language without an override table.
        """
        code = normalize_language(language, self._languages)
        return self._lemma(clean_word(word), code)

    def lemmatize_all(self, words: Sequence[str], language: str) -> tuple[str, ...]:
        """Lemmas of a sequence of words, one per word (``""`` for punctuation-only words)."""
        code = normalize_language(language, self._languages)
        return tuple(self._lemma(clean_word(word), code) for word in words)

    def _lemma(self, cleaned: str, language: str) -> str:
        key = (language, cleaned)
        cached = self._cache.get(key)
        if cached is not None:
            return cached
        lemma = self._compute(cleaned, language)
        if len(self._cache) >= _CACHE_LIMIT:
            self._cache.clear()
        self._cache[key] = lemma
        return lemma

    def _compute(self, cleaned: str, language: str) -> str:
        token = cleaned.lower()
        if not token:
            return ""
        override = self._overrides[language].get(token)
        if override is not None:
            return override
        if is_numeral(token):
            return token
        host, clitic = split_clitic(token, language)
        if clitic == "n't":
            return "not"
        if clitic:
            return self._lemma(cleaned[: len(host)], language)
        lemma = _simplemma_lemma(cleaned, language).lower()
        if language == "de":
            lemma = _modern_german_spelling(lemma, token)
        return lemma


def _simplemma_lemma(word: str, language: str) -> str:
    # Imported on first use, so that `import nova.speech` does not pay simplemma's ~70 ms.
    import simplemma

    lemma: str = simplemma.lemmatize(word, lang=language)
    return lemma


def _modern_german_spelling(lemma: str, token: str) -> str:
    """Respell simplemma's pre-1996 ß as ss where the word itself is written with ss.

    ``Prozess`` → ``prozeß`` → ``prozess``; ``gerissen`` → ``reißen`` stays, since ``reissen``
    is not a prefix of the word.
    """
    if "ß" in lemma and "ß" not in token:
        respelled = lemma.replace("ß", "ss")
        if token.startswith(respelled):
            return respelled
    return lemma


@functools.cache
def _packaged_lemmatizer() -> Lemmatizer:
    return Lemmatizer.load(packaged_data_directory())
