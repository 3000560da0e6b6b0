"""Text spoken by espeak-ng -> words with measured times and phonemes (format "espeak").

espeak-ng synthesizes the text (`nova.phonetics.espeak_engine`); its events are the timings:

* The text's whitespace-separated tokens are the words (punctuation at their edges split off,
  as for every format). Each word event of espeak-ng belongs to the token its text position
  falls in; a token espeak-ng reads as several words ("42" -> "forty two") gets all their
  phonemes. A token espeak-ng does not voice (a lone dash) is no word; the report notes it.
* A word runs from its first phoneme's first sample to its last phoneme's last sample; a
  phoneme from its event's sample to the next phoneme or pause event's sample.
* Phoneme symbols are espeak-ng's IPA names mapped to the inventory (`nova.phonetics.ipa`); a
  name that stands for two symbols shares its samples equally between them. Stress comes from
  the word's own transcription (`nova.phonetics.timing.transfer_stress`). A word with a sound
  the inventory lacks keeps its times but no phonemes (noted).
* Utterances: a new sentence event of espeak-ng is a boundary; trailing punctuation and pauses
  as for the other measured formats.
"""

from __future__ import annotations

import re
from bisect import bisect_right
from dataclasses import dataclass

from gesture_schemas.phonemes import Phoneme
from nova.phonetics.errors import IpaError, UnsupportedPhoneticsLanguageError
from nova.phonetics.espeak_engine import EspeakPhone, EspeakSynthesis, synthesize
from nova.phonetics.g2p import word_phones
from nova.phonetics.ipa import voice_symbols
from nova.phonetics.timing import TIME_DECIMALS, transfer_stress
from nova.phonetics.voices import voice_for
from nova.speech_input.errors import EmptyDocumentError, UnsupportedLanguageError
from nova.speech_input.punctuation import split_token
from nova.speech_input.request import EspeakInput
from nova.speech_input.source_words import AdaptedDocument, SourceWord

_TOKEN = re.compile(r"\S+")


@dataclass(frozen=True)
class EspeakDocument:
    """The adapter's words and the synthesis they were read from (audio for /v1/speech)."""

    document: AdaptedDocument
    synthesis: EspeakSynthesis


def _voice(request: EspeakInput) -> str:
    try:
        return voice_for(request.language, needed_for="espeak-ng voice")
    except UnsupportedPhoneticsLanguageError as error:
        raise UnsupportedLanguageError(
            request.language, error.supported, needed_for="espeak-ng voice"
        ) from error


def _phonemes(
    phones: list[EspeakPhone], rate_hz: int, voice: str, lexical_word: str, language: str
) -> tuple[Phoneme, ...]:
    """Inventory phonemes of one word's phoneme events (raises IpaError)."""
    symbols: list[str] = []
    starts_s: list[float] = []
    ends_s: list[float] = []
    for phone in phones:
        parts = voice_symbols(phone.ipa, voice)
        step = (phone.end_sample - phone.start_sample) / len(parts)
        for k, symbol in enumerate(parts):
            symbols.append(symbol)
            starts_s.append(round((phone.start_sample + k * step) / rate_hz, TIME_DECIMALS))
            ends_s.append(round((phone.start_sample + (k + 1) * step) / rate_hz, TIME_DECIMALS))
    durations = [e - s for s, e in zip(starts_s, ends_s, strict=True)]
    stress = transfer_stress(symbols, durations, word_phones(lexical_word, language))
    return tuple(
        Phoneme(symbol=sym, start=s, end=e, stress=st)
        for sym, s, e, st in zip(symbols, starts_s, ends_s, stress, strict=True)
    )


def espeak_document(request: EspeakInput) -> EspeakDocument:
    """Synthesize the request's text and read its words (rules in the module docstring).

    Raises:
        UnsupportedLanguageError: no espeak-ng voice for the language (lists the supported).
        EmptyDocumentError: espeak-ng voiced no word of the text.
        EspeakUnavailableError: libespeak-ng is missing (a server fault).
    """
    voice = _voice(request)
    text = request.document
    synthesis = synthesize(text, voice, request.rate_wpm)
    rate_hz = synthesis.sample_rate_hz
    tokens = [(m.start(), m.end(), m.group()) for m in _TOKEN.finditer(text)]
    token_starts = [start for start, _, _ in tokens]
    phones_of: dict[int, list[EspeakPhone]] = {}
    sentence_of: dict[int, int] = {}
    for event in synthesis.words:
        index = bisect_right(token_starts, event.text_start) - 1
        if index < 0 or not event.phones:
            continue
        phones_of.setdefault(index, []).extend(event.phones)
        sentence_of.setdefault(index, event.sentence)
    notes: list[str] = []
    words: list[SourceWord] = []
    voiced = sorted(phones_of)
    for position, index in enumerate(voiced):
        start, _, token = tokens[index]
        split = split_token(token)
        core = split.core or token
        phones = phones_of[index]
        label = f"token {index} ({token!r}, character {start})"
        try:
            phonemes = _phonemes(phones, rate_hz, voice, core, request.language)
        except IpaError as error:
            phonemes = ()
            notes.append(f"{label}: no phonemes ({error.detail})")
        following = voiced[position + 1] if position + 1 < len(voiced) else None
        words.append(
            SourceWord(
                text=core,
                start_s=round(phones[0].start_sample / rate_hz, TIME_DECIMALS),
                end_s=round(phones[-1].end_sample / rate_hz, TIME_DECIMALS),
                pointer="/document",
                label=label,
                trailing=split.trailing,
                boundary_after=following is not None
                and sentence_of[following] != sentence_of[index],
                phonemes=phonemes,
                phoneme_source="espeak" if phonemes else None,
            )
        )
    silent = [tokens[i][2] for i in range(len(tokens)) if i not in phones_of]
    if silent:
        notes.append(f"espeak-ng voiced no sound for {len(silent)} token(s): {silent[:10]}")
    if not words:
        raise EmptyDocumentError(
            "espeak-ng voiced no word of the text; send words to speak", pointer="/document"
        )
    return EspeakDocument(AdaptedDocument(words=tuple(words), notes=tuple(notes)), synthesis)


def espeak_words(request: EspeakInput) -> AdaptedDocument:
    """The words of the request's text as espeak-ng speaks it (see `espeak_document`)."""
    return espeak_document(request).document
