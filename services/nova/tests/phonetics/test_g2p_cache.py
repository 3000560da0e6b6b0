"""The fast G2P path (lexicon cache, vectorized spreading, trusted construction) gives exactly
the phonemes of the definition: `transcribe` (espeak-ng, uncached) + `timing.spread` per word,
validated by pydantic. Property over a text set in both languages with random word spans."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from pydantic import ValidationError

from gesture_schemas.phonemes import Phoneme
from gesture_schemas.speech import TaggedSpeech, Word
from nova.phonetics import g2p, with_phonemes
from nova.phonetics.errors import IpaError
from nova.phonetics.rounding import round_like_python
from nova.phonetics.timing import TIME_DECIMALS, spread
from nova.phonetics.trusted import (
    PHONEME_FIELDS,
    WORD_FIELDS,
    trusted_phoneme,
    trusted_phonemes,
    trusted_word,
    trusted_words,
)
from nova.phonetics.voices import voice_for

TEXTS = {
    "en": (
        "Maybe Bob will pay, but the 42 sandwiches in Gloucester cost £3.50 — don't they? "
        "Psychology, rhythm and thoroughly unquestionable yacht-racing; the the THE. "
        "I said: 'Hello, world!' Worcestershire, colonel, queue, island, 1999, 7th."
    ),
    "de": (
        "Heute kaufen wir eine Pfanne, kurz vor Mitternacht; Straße, Bäume, Öl und Übermut! "
        "Die Donaudampfschifffahrtsgesellschaft hat 42 Schiffe. Qualität, Chirurg, Ärger."
    ),
}


def _speech(language: str, seed: int) -> TaggedSpeech:
    """The text's words with random spans: gaps, zero-length words, long words, late times."""
    rng = np.random.default_rng(seed)
    t = float(rng.uniform(0.0, 500.0))
    words = []
    for text in TEXTS[language].split():
        t += float(rng.choice([0.0, rng.uniform(0.0, 0.4)]))
        duration = float(rng.choice([0.0, rng.uniform(0.01, 1.2), rng.uniform(0.1, 0.5)]))
        words.append({"text": text, "start": t, "end": t + duration})
        t += duration
    return TaggedSpeech.model_validate({"language": language, "words": words})


def _reference(speech: TaggedSpeech) -> TaggedSpeech:
    """The definition: uncached espeak-ng per word, `spread`, every object validated."""
    voice = voice_for(speech.language)
    words = []
    for word in speech.words:
        if word.phonemes is not None:  # given phonemes are kept
            words.append(word)
            continue
        try:
            phones = g2p.transcribe(word.text, voice)
        except IpaError:
            phones = ()
        phonemes = spread(phones, word.start, word.end)
        if phonemes:
            word = Word.model_validate(
                {
                    "text": word.text,
                    "start": word.start,
                    "end": word.end,
                    "phonemes": [p.model_dump() for p in phonemes],
                    "phoneme_source": "g2p",
                }
            )
        words.append(word)
    return speech.model_copy(update={"words": tuple(words), "schema_version": "1.1"})


@pytest.mark.parametrize("language", sorted(TEXTS))
@pytest.mark.parametrize("seed", range(4))
def test_the_cached_vectorized_path_gives_the_definitions_phonemes(
    language: str, seed: int
) -> None:
    speech = _speech(language, seed)
    expected = _reference(speech)
    g2p.clear_cache()
    cold = with_phonemes(speech)
    warm = with_phonemes(speech)  # every word from the lexicon cache now
    assert g2p.pronunciation.cache_info().hits >= len(speech.words)
    for done in (cold, warm):
        assert done == expected
        assert done.model_dump_json() == expected.model_dump_json()
        for got, want in zip(done.words, expected.words, strict=True):
            assert got.model_fields_set == want.model_fields_set
            for a, b in zip(got.phonemes or (), want.phonemes or (), strict=True):
                assert (_bits(a.start), _bits(a.end)) == (_bits(b.start), _bits(b.end))
    assert sum(w.phonemes is not None for w in cold.words) > 0.8 * len(speech.words)


def _with_given_phonemes(speech: TaggedSpeech, every: int) -> TaggedSpeech:
    """`speech` with every `every`-th word carrying one vendor phoneme over its span."""
    words = [
        word.model_copy(
            update={
                "phonemes": (Phoneme(symbol="a", start=word.start, end=word.end),),
                "phoneme_source": "vendor",
            }
        )
        if i % every == 0
        else word
        for i, word in enumerate(speech.words)
    ]
    return speech.model_copy(update={"words": tuple(words)})


@pytest.mark.parametrize("language", sorted(TEXTS))
def test_words_with_given_phonemes_keep_them_and_the_others_get_the_definitions(
    language: str,
) -> None:
    for seed, every in ((0, 3), (1, 2), (2, 1)):
        speech = _with_given_phonemes(_speech(language, seed), every)
        done = with_phonemes(speech)
        expected = _reference(speech)
        assert done == expected
        assert done.model_dump_json() == expected.model_dump_json()
        kept = zip(done.words[::every], speech.words[::every], strict=True)
        assert all(got is given for got, given in kept)


def test_a_speech_of_words_without_phones_is_only_marked_1_1() -> None:
    words = [{"text": "—", "start": 0.0, "end": 0.1}, {"text": "…", "start": 0.1, "end": 0.2}]
    speech = TaggedSpeech.model_validate(
        {"schema_version": "1.0", "language": "en", "words": words}
    )
    done = with_phonemes(speech)
    assert done.schema_version == "1.1"
    assert done.words == speech.words
    assert all(word.phonemes is None for word in done.words)


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


def test_vectorized_rounding_is_pythons_round_bit_for_bit() -> None:
    rng = np.random.default_rng(7)
    values = np.concatenate(
        [
            rng.uniform(0.0, 3600.0, 20_000),
            rng.uniform(0.0, 1.0, 20_000),
            # exact and near ties at the 7th decimal, where rint(x * 1e6) may round otherwise
            np.arange(1, 4000) * 2.0**-7,
            np.arange(1, 4000) * 5e-7,
            np.nextafter(np.arange(1, 4000) * 5e-7, 0.0),
            np.nextafter(np.arange(1, 4000) * 5e-7, 1e9),
            np.array([0.0, -0.0, 1e-320, 1e17, 4.5e15]),
        ]
    )
    got = round_like_python(values, TIME_DECIMALS)
    want = [round(float(x), TIME_DECIMALS) for x in values]
    assert [_bits(x) for x in got] == [_bits(x) for x in want]


def test_trusted_objects_are_the_validated_objects() -> None:
    phoneme = trusted_phoneme("eɪ", 1.25, 1.5, 1)
    validated = Phoneme.model_validate({"symbol": "eɪ", "start": 1.25, "end": 1.5, "stress": 1})
    constructed = Phoneme.model_construct(symbol="eɪ", start=1.25, end=1.5, stress=1)
    for other in (validated, constructed):
        assert phoneme == other
        assert phoneme.model_fields_set == other.model_fields_set
        assert phoneme.model_dump_json() == other.model_dump_json()
    word = trusted_word("pay", 1.0, 1.5, (phoneme,), "g2p")
    validated_word = Word.model_validate(
        {"text": "pay", "start": 1.0, "end": 1.5, "phonemes": [validated.model_dump()],
         "phoneme_source": "g2p"}
    )  # fmt: skip
    assert word == validated_word
    assert word.model_fields_set == validated_word.model_fields_set
    assert word.model_dump_json() == validated_word.model_dump_json()
    assert word.model_copy(update={"end": 2.0}).end == 2.0 and word.end == 1.5


def test_the_batch_constructors_build_what_the_single_ones_do_and_share_no_state() -> None:
    symbols, starts, ends, stresses = ("p", "eɪ"), (1.0, 1.1), (1.1, 1.5), (0, 1)
    batch = trusted_phonemes(symbols, starts, ends, stresses)
    single = [trusted_phoneme(*args) for args in zip(symbols, starts, ends, stresses, strict=True)]
    assert batch == single
    assert [p.model_fields_set for p in batch] == [p.model_fields_set for p in single]
    words = trusted_words(["pay", "pay"], [1.0, 2.0], [1.5, 2.5], [tuple(batch), ()], "g2p")
    assert words[0] == trusted_word("pay", 1.0, 1.5, tuple(batch), "g2p")
    # The objects of one batch share their fields set; a copy with an update must not change
    # the others' (pydantic gives a copy its own set), and a frozen object refuses assignment.
    copied = batch[0].model_copy(update={"end": 1.05})
    assert copied.end == 1.05 and batch[0].end == 1.1
    assert batch[1].model_fields_set == set(PHONEME_FIELDS)
    assert words[1].model_fields_set == set(WORD_FIELDS)
    with pytest.raises(ValidationError):
        batch[0].start = 0.5  # type: ignore[misc]
    assert batch[1].model_fields_set == set(PHONEME_FIELDS)
