"""Content words: what TaggedSpeech's default focus ("the last content word") means.

A content word has a letter or digit and is not in the language's stop-word list
(`nova/data/stop_words.json`). A language without a list treats every such word as content.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Annotated

from pydantic import Field

from nova.planner.data_files import read_data_text
from nova.planner.errors import PlannerDataError
from service_common.authored_data import AuthoredFile, parse_authored

STOP_WORDS_FILE = "stop_words.json"
_EDGE_PUNCTUATION = "\"'“”„‚‘’«»()[]{}.,;:!?¿¡-–—…"


def normalize_token(text: str) -> str:
    """Lower-case `text` without punctuation at its edges: `"You,"` -> `"you"`."""
    return text.strip().strip(_EDGE_PUNCTUATION).lower()


class StopWordsFile(AuthoredFile):
    """`nova/data/stop_words.json`: language (ISO 639-1) -> its function words, lower case."""

    languages: dict[str, tuple[Annotated[str, Field(min_length=1)], ...]]


def parse_stop_words(
    text: str, where: str = f"nova/data/{STOP_WORDS_FILE}"
) -> Mapping[str, frozenset[str]]:
    """Language -> stop words from `text`.

    Raises:
        PlannerDataError: a wrong type, an unknown key or a missing field (named), or a word
            that is not lower case.
    """
    document = parse_authored(StopWordsFile, text, where, PlannerDataError)
    for language, words in document.languages.items():
        if any(word != word.lower() for word in words):
            raise PlannerDataError(where, f"languages.{language}", "words must be lower case")
    return MappingProxyType(
        {language: frozenset(words) for language, words in document.languages.items()}
    )


@functools.cache
def stop_words() -> Mapping[str, frozenset[str]]:
    """Language (ISO 639-1) -> stop words, loaded once.

    Raises:
        PlannerDataError: the file is malformed (see `parse_stop_words`).
    """
    return parse_stop_words(read_data_text(STOP_WORDS_FILE))


def primary_language(code: str) -> str:
    """`"en-US"` -> `"en"`."""
    return code.split("-", 1)[0].lower()


def is_content_word(text: str, language: str) -> bool:
    """Whether `text` is a content word of `language` (see the module docstring)."""
    token = normalize_token(text)
    if not any(ch.isalnum() for ch in token):
        return False
    return token not in stop_words().get(primary_language(language), frozenset())


def last_content_word(texts: Sequence[str], language: str) -> int | None:
    """Index of the last content word in `texts`, or None when there is none."""
    for index in range(len(texts) - 1, -1, -1):
        if is_content_word(texts[index], language):
            return index
    return None
