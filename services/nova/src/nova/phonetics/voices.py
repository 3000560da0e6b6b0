"""Which espeak-ng voice speaks (and phonemizes) a language tag."""

from __future__ import annotations

from nova.phonetics.data_files import espeak_data
from nova.phonetics.errors import UnsupportedPhoneticsLanguageError


def supported_languages() -> tuple[str, ...]:
    """Primary subtags with an espeak-ng voice here (and so G2P), sorted: ('de', 'en')."""
    return espeak_data().languages()


def voice_for(language: str, *, needed_for: str = "espeak-ng voice or G2P") -> str:
    """The espeak-ng voice of a BCP 47 tag: the tag itself, else its primary subtag.

    Raises:
        UnsupportedPhoneticsLanguageError: neither has a voice; lists the supported languages.
    """
    voices = espeak_data().voices
    if language in voices:
        return voices[language]
    primary = language.split("-", 1)[0].lower()
    if primary in voices:
        return voices[primary]
    raise UnsupportedPhoneticsLanguageError(language, supported_languages(), needed_for=needed_for)
