"""Lemmatization: simplemma for English and German, with override tables that win."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import simplemma

from nova.speech import Lemmatizer, SpeechDataError, UnsupportedLanguageError

EditJson = Callable[[str, Callable[[dict[str, Any]], None]], None]


@pytest.fixture(scope="module")
def lemmatizer() -> Lemmatizer:
    return Lemmatizer.load()


@pytest.mark.parametrize(
    ("word", "lemma"),
    [
        ("won", "win"),  # §4.2's example; simplemma leaves it as "won"
        ("striking", "strike"),  # §4.2's example
        ("went", "go"),
        ("managed", "manage"),
        ("spies", "spy"),
        ("Empire's", "empire"),
        ("better", "good"),
        ("felt", "feel"),
        ("thought", "think"),
        ("I", "i"),
        ("Tuesday", "tuesday"),
        ("don't", "not"),
        ("dont", "not"),
        ("can't", "not"),
        ("cannot", "not"),
        ("won't", "not"),
        ("I'm", "i"),
        ("there's", "there"),
        ("you're", "you"),
        ("1999", "1999"),
        ("—", ""),
    ],
)
def test_english_lemmas(lemmatizer: Lemmatizer, word: str, lemma: str) -> None:
    assert lemmatizer.lemmatize(word, "en") == lemma


@pytest.mark.parametrize(
    ("word", "lemma"),
    [
        ("ging", "gehen"),
        ("Bücher", "buch"),
        ("bücher", "buch"),
        ("Romane", "roman"),
        ("schrieb", "schreiben"),
        ("ist", "sein"),
        ("Leser", "leser"),
        ("großartigen", "großartig"),
        ("gedacht", "denken"),  # override: simplemma says "gedenken"
        ("gefällt", "gefallen"),  # override
        ("nächsten", "nächst"),  # override: simplemma says "nah"
        ("gesamt", "gesamt"),  # override: simplemma says "samen"
        ("Prozess", "prozess"),  # simplemma's pre-1996 "Prozeß", respelled
        ("gerissen", "reißen"),  # a legitimate ß stays
        ("gibt's", "geben"),
        ("Liebe", "liebe"),  # the noun, because the case is kept
        ("liebe", "lieben"),  # the verb form
        ("Straße", "straße"),
    ],
)
def test_german_lemmas(lemmatizer: Lemmatizer, word: str, lemma: str) -> None:
    assert lemmatizer.lemmatize(word, "de") == lemma


def test_german_lemmatization_depends_on_case(lemmatizer: Lemmatizer) -> None:
    # Why text for German must keep its capitalization: "buch" alone reads as a verb form.
    assert lemmatizer.lemmatize("Buch", "de") == "buch"
    assert lemmatizer.lemmatize("buch", "de") == "buchen"


@pytest.mark.parametrize(
    ("word", "language"),
    [("won", "en"), ("gedacht", "de"), ("nächste", "de"), ("felt", "en")],
)
def test_overrides_win_over_simplemma(lemmatizer: Lemmatizer, word: str, language: str) -> None:
    override = lemmatizer.overrides(language)[word]
    assert simplemma.lemmatize(word, lang=language).lower() != override
    assert lemmatizer.lemmatize(word, language) == override


def test_an_authored_override_wins(data_copy: Path, edit_json: EditJson) -> None:
    def add_override(document: dict[str, Any]) -> None:
        document["overrides"]["ging"] = "laufen"

    edit_json("lemma_overrides.de.json", add_override)
    lemmatizer = Lemmatizer.load(data_copy)
    assert lemmatizer.lemmatize("Ging", "de") == "laufen"
    assert lemmatizer.lemmatize("gegangen", "de") == "gehen"


def test_every_override_lemma_is_one_lowercase_token(lemmatizer: Lemmatizer) -> None:
    for language in lemmatizer.languages:
        for word, lemma in lemmatizer.overrides(language).items():
            assert lemma == lemma.lower() and " " not in lemma, (language, word, lemma)


def test_lemmatize_all_gives_one_lemma_per_word(lemmatizer: Lemmatizer) -> None:
    words = ["During", "the", "battle", "rebel", "spies", "managed", "—"]
    lemmas = lemmatizer.lemmatize_all(words, "en-US")
    assert lemmas == ("during", "the", "battle", "rebel", "spy", "manage", "")


def test_unsupported_language(lemmatizer: Lemmatizer) -> None:
    with pytest.raises(UnsupportedLanguageError, match="supported languages: de, en"):
        lemmatizer.lemmatize("bonjour", "fr")


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"won": "win it"}, r"lemma_overrides\.en\.json: overrides\['won'\]: a lemma is one"),
        ({"won": ""}, r"lemma_overrides\.en\.json: overrides\.won: String should have at least"),
        ({"Won": "win", "won": "win"}, r"overrides\['won'\]: duplicates the entry 'won'"),
        ({"...": "x"}, r"overrides\['...'\]: the word is empty"),
    ],
)
def test_bad_override_tables_name_file_and_entry(
    data_copy: Path, edit_json: EditJson, overrides: dict[str, str], message: str
) -> None:
    edit_json("lemma_overrides.en.json", lambda document: document.update(overrides=overrides))
    with pytest.raises(SpeechDataError, match=message):
        Lemmatizer.load(data_copy)
