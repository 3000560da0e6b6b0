"""G2P with espeak-ng's phonemizer, and phones spread over a word's measured span."""

from __future__ import annotations

from itertools import pairwise

import pytest

from gesture_schemas.phonemes import phoneme_inventory
from gesture_schemas.speech import TaggedSpeech
from nova.phonetics import UnsupportedPhoneticsLanguageError, phoneme_source_summary, with_phonemes
from nova.phonetics.errors import IpaError
from nova.phonetics.g2p import word_phones
from nova.phonetics.ipa import Phone, parse_phonemes, phone_symbols
from nova.phonetics.timing import spread


@pytest.mark.parametrize(
    ("word", "language", "symbols", "stressed"),
    [
        ("Bob", "en", ["b", "ɒ", "b"], "ɒ"),
        ("maybe", "en", ["m", "eɪ", "b", "iː"], "eɪ"),
        ("Pfanne", "de", ["pf", "a", "n", "ə"], "a"),
        ("heute", "de", ["h", "ɔø", "t", "ə"], "ɔø"),
        ("kurz", "de", ["k", "ʊ", "ɐ", "ts"], "ʊ"),
    ],
)
def test_words_get_their_phones_with_lexical_stress(
    word: str, language: str, symbols: list[str], stressed: str
) -> None:
    phones = word_phones(word, language)
    assert [p.symbol for p in phones] == symbols
    assert [p.symbol for p in phones if p.stress == 1] == [stressed]


def test_stress_goes_to_the_vowel_after_the_mark() -> None:
    phones = parse_phonemes("k|w|ˈɪ|k", "|", "en")
    assert phones == (Phone("k"), Phone("w"), Phone("ɪ", 1), Phone("k"))
    assert parse_phonemes("ˌʊ|ŋ", "|", "de")[0] == Phone("ʊ", 2)


def test_an_unknown_ipa_character_is_an_error_naming_it() -> None:
    with pytest.raises(IpaError, match=r"U\+0298"):
        phone_symbols("ʘ")  # a bilabial click: neither English nor German


def test_a_language_without_g2p_is_refused_with_the_supported_list() -> None:
    with pytest.raises(UnsupportedPhoneticsLanguageError, match="de, en"):
        word_phones("bonjour", "fr")


def test_spread_fills_the_span_exactly_and_gives_vowels_more_time() -> None:
    phones = word_phones("stressed", "en")
    phonemes = spread(phones, 1.0, 1.5)
    assert phonemes[0].start == 1.0 and phonemes[-1].end == 1.5
    for a, b in pairwise(phonemes):
        assert b.start == a.end
    inventory = phoneme_inventory()
    vowel = [p.end - p.start for p in phonemes if inventory.get(p.symbol).kind == "vowel"]
    consonant = [p.end - p.start for p in phonemes if inventory.get(p.symbol).kind != "vowel"]
    assert min(vowel) > max(consonant)


def test_with_phonemes_keeps_given_phonemes_and_fills_the_rest() -> None:
    speech = TaggedSpeech.model_validate(
        {
            "language": "en",
            "words": [
                {
                    "text": "Bob",
                    "start": 0.0,
                    "end": 0.3,
                    "phonemes": [{"symbol": "b", "start": 0.0, "end": 0.3}],
                    "phoneme_source": "vendor",
                },
                {"text": "pays", "start": 0.3, "end": 0.7},
                {"text": "—", "start": 0.7, "end": 0.8},
            ],
        }
    )
    done = with_phonemes(speech)
    assert done.words[0] == speech.words[0]
    assert done.words[1].phoneme_source == "g2p"
    assert [p.symbol for p in done.words[1].phonemes or ()] == ["p", "eɪ", "z"]
    assert done.words[2].phonemes is None  # punctuation has no phones
    assert phoneme_source_summary(done.words) == "mixed; vendor=1; g2p=1; none=1"
    assert phoneme_source_summary(done.words[1:2]) == "g2p"
