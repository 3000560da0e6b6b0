"""A forced aligner's phones tier (TextGrid, MFA JSON) as the words' phonemes: labels, stress,
times, tier choice, and a 422-class error naming the word and the interval for a tier that
does not fit the words."""

from __future__ import annotations

import copy
from typing import Any

import pytest

from gesture_schemas.speech import TaggedSpeech
from nova.phonetics.aligner_labels import aligner_phone
from nova.speech_input import UnknownTierError
from nova.speech_input.errors import PhoneTierMismatchError

from .conftest import fixture_json, fixture_text, run


def _mfa(document: dict[str, Any], **extra: Any) -> dict[str, Any]:
    return {"format": "mfa-json", "language": "en", "document": document, **extra}


Entries = list[tuple[float, float, str]]


def _textgrid_short(words: Entries, phones: Entries, language: str = "en") -> dict[str, Any]:
    """A short-form TextGrid with tiers 'words' and 'phones' (as Praat writes it)."""
    end = max(e for _, e, _ in words + phones)
    lines = ['File type = "ooTextFile short"', '"TextGrid"', "", "0", str(end), "<exists>", "2"]
    for name, entries in (("words", words), ("phones", phones)):
        lines += ['"IntervalTier"', f'"{name}"', "0", str(end), str(len(entries))]
        for start, stop, label in entries:
            lines += [str(start), str(stop), f'"{label}"']
    return {"format": "textgrid", "language": language, "document": "\n".join(lines) + "\n"}


def _phonemes(speech: TaggedSpeech, index: int) -> list[tuple[str, float, float, int]]:
    phonemes = speech.words[index].phonemes or ()
    return [(p.symbol, p.start, p.end, p.stress) for p in phonemes]


def test_mfa_arpabet_phones_become_the_words_phonemes_with_their_stress_and_times() -> None:
    document = fixture_json("mfa_alignment.json")
    speech, _ = run(_mfa(document))
    assert {w.phoneme_source for w in speech.words} == {"aligner"}
    phones = [e for e in document["tiers"]["phones"]["entries"] if e[2] not in ("sil", "sp")]
    assert [(p.start, p.end) for w in speech.words for p in w.phonemes or ()] == [
        (a, b) for a, b, _ in phones
    ]
    # rebels: R EH1 B AH0 L Z; AH0 is schwa, EH1 carries the primary stress.
    assert [(s, st) for s, _, _, st in _phonemes(speech, 1)] == [
        ("ɹ", 0), ("ɛ", 1), ("b", 0), ("ə", 0), ("l", 0), ("z", 0)
    ]  # fmt: skip
    # empire: EH1 M P AY2 ER0 (secondary stress, unstressed r-coloured schwa).
    assert [(s, st) for s, _, _, st in _phonemes(speech, 4)] == [
        ("ɛ", 1), ("m", 0), ("p", 0), ("aɪ", 2), ("ɚ", 0)
    ]  # fmt: skip


def test_the_speakers_own_phones_tier_goes_with_the_speakers_words() -> None:
    grid = {"format": "textgrid", "language": "en",
            "document": fixture_text("mfa_two_speakers.TextGrid")}  # fmt: skip
    anna, _ = run(dict(grid, tier="anna - words"))
    ben, _ = run(dict(grid, tier="ben - words"))
    assert [s for s, *_ in _phonemes(anna, 0)] == ["h", "ə", "l", "oʊ"]
    assert [s for s, *_ in _phonemes(ben, 0)] == ["h", "aɪ"]
    without, _ = run(dict(grid, tier="ben - words", phones=False))
    assert all(w.phonemes is None for w in without.words)


def test_mfa_ipa_labels_map_to_the_inventory_and_take_the_lexical_stress() -> None:
    words = [(0.0, 0.1, ""), (0.1, 0.5, "hello"), (0.5, 0.9, "Straße")]
    phones = [(0.0, 0.1, "sil"), (0.1, 0.2, "h"), (0.2, 0.3, "ə"), (0.3, 0.4, "ɫ"),
              (0.4, 0.5, "ow"), (0.5, 0.6, "ʃ"), (0.6, 0.7, "tʰ"), (0.7, 0.8, "ʁ"),
              (0.8, 0.85, "aː"), (0.85, 0.9, "s")]  # fmt: skip
    speech, _ = run(_textgrid_short(words, phones))
    assert [s for s, *_ in _phonemes(speech, 0)] == ["h", "ə", "l", "oʊ"]
    # No digits in IPA labels: espeak-ng's lexical stress, hə'loʊ, is transferred.
    assert [st for *_, st in _phonemes(speech, 0)] == [0, 0, 0, 1]
    assert [s for s, *_ in _phonemes(speech, 1)] == ["ʃ", "t", "ʁ", "aː", "s"]


def test_a_word_aligned_as_spoken_noise_keeps_no_phonemes_and_a_note_says_so() -> None:
    words = [(0.0, 0.3, "Zorblax"), (0.3, 0.6, "said")]
    phones = [(0.0, 0.3, "spn"), (0.3, 0.4, "S"), (0.4, 0.5, "EH1"), (0.5, 0.6, "D")]
    speech, report = run(_textgrid_short(words, phones))
    assert speech.words[0].phonemes is None and speech.words[1].phoneme_source == "aligner"
    assert any("'Zorblax'" in note and "noise" in note for note in report.notes)


def test_every_arpabet_phoneme_has_an_inventory_symbol() -> None:
    arpabet = "AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S SH T TH"
    for label in [*arpabet.split(), "UH", "UW", "V", "W", "Y", "Z", "ZH"]:
        assert aligner_phone(label) is not None, label
    assert aligner_phone("QQ") is None and aligner_phone("AA3") is None


WORDS = [(0.0, 0.2, ""), (0.2, 0.5, "pay"), (0.5, 0.8, "me")]


@pytest.mark.parametrize(
    ("phones", "names"),
    [
        # A phone after the last word.
        ([(0.2, 0.35, "P"), (0.35, 0.5, "EY1"), (0.5, 0.65, "M"), (0.65, 0.8, "IY1"),
          (0.8, 0.9, "T")], ("interval 5 of tier 'phones'", "'T'", "nearest word", "'me'")),
        # A phone across two words.
        ([(0.2, 0.35, "P"), (0.35, 0.6, "EY1"), (0.6, 0.8, "IY1")],
         ("interval 2 of tier 'phones'", "'EY1'", "lies in no word", "'pay'")),
        # An unknown label.
        ([(0.2, 0.35, "P"), (0.35, 0.5, "QQ"), (0.5, 0.65, "M"), (0.65, 0.8, "IY1")],
         ("interval 2 of tier 'phones'", "'QQ'", "'pay'", "ARPAbet")),
        # A word without a phone: the tier of another alignment.
        ([(0.2, 0.35, "P"), (0.35, 0.5, "EY1"), (0.5, 0.8, "sil")],
         ("interval 3 of tier 'words'", "'me'", "no phone in tier 'phones'")),
    ],
)  # fmt: skip
def test_a_phones_tier_that_does_not_fit_the_words_names_the_word_and_the_mark(
    phones: list[tuple[float, float, str]], names: tuple[str, ...]
) -> None:
    with pytest.raises(PhoneTierMismatchError) as caught:
        run(_textgrid_short(WORDS, phones))
    for name in names:
        assert name in caught.value.detail, (name, caught.value.detail)


def test_a_named_phones_tier_must_exist_and_mfa_json_points_at_the_entry() -> None:
    document = fixture_json("mfa_alignment.json")
    with pytest.raises(UnknownTierError, match="No phones tier named 'phonemes'") as caught:
        run(_mfa(document, phone_tier="phonemes"))
    assert caught.value.pointer == "/phone_tier"
    broken = copy.deepcopy(document)
    broken["tiers"]["phones"]["entries"][3][2] = "XX"
    with pytest.raises(PhoneTierMismatchError, match="'rebels'") as bad:
        run(_mfa(broken))
    assert bad.value.pointer == "/document/tiers/phones/entries/3"
