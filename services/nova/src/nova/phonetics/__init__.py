"""Phonemes with times for the face (contract 1.1), from espeak-ng and vendor visemes.

* `espeak_engine`: libespeak-ng through ctypes: synthesis with its own word and phoneme events
  (measured timings) and its phonemizer;
* `g2p`: one word -> phones with lexical stress (espeak-ng's phonemizer, offline);
* `ipa`: espeak-ng's IPA names -> the contract's inventory symbols;
* `timing`: phones spread over a word's measured span, stress transfer;
* `visemes`: Polly visemes / Azure viseme ids -> phonemes inside the words;
* `complete`: G2P for every word of a TaggedSpeech that has no phonemes yet.

Errors: `errors` (root `PhoneticsError`).
"""

from nova.phonetics.complete import phoneme_source_summary, with_phonemes
from nova.phonetics.errors import (
    EspeakSynthesisError,
    EspeakUnavailableError,
    IpaError,
    PhoneticsDataError,
    PhoneticsError,
    UnsupportedPhoneticsLanguageError,
)
from nova.phonetics.voices import supported_languages, voice_for

__all__ = [
    "EspeakSynthesisError",
    "EspeakUnavailableError",
    "IpaError",
    "PhoneticsDataError",
    "PhoneticsError",
    "UnsupportedPhoneticsLanguageError",
    "phoneme_source_summary",
    "supported_languages",
    "voice_for",
    "with_phonemes",
]
