"""Errors raised while turning a backend's speech document into TaggedSpeech.

::

    SpeechInputError(ValueError)        root: the input cannot become TaggedSpeech; `pointer` is a
    │                                   JSON pointer into the speech request where one is known
    ├── EmptyDocumentError              the document holds no words
    ├── MalformedDocumentError          not of the vendor's documented shape: a JSON Lines line
    │   │                               that is not a JSON object, a TextGrid that does not parse,
    │   │                               arrays of different lengths (names the line/entry)
    │   └── MarkupError                 unbalanced ``[ ]`` or ``* *``, SSML that is not
    │                                   well-formed or uses a DTD/entities (names the position)
    ├── TextMismatchError               a mark's text differs from the input text at its offsets
    ├── TimeOrderError                  a time goes backwards, or an end precedes its start
    ├── OverlapError                    two words overlap in time
    ├── VisemeMismatchError             a vendor viseme stream does not fit the words: a mark
    │                                   outside every word, a word without a mark (names both)
    ├── PhoneTierMismatchError          an aligner's phones tier does not fit the words: a phone
    │                                   outside every word, an unknown label, a word without a
    │                                   phone (names the word and the interval)
    ├── UnknownTierError                no words tier of that name; lists the tiers present
    ├── UnsupportedLanguageError        no speaking rate / word lists; lists the languages known
    └── SpeechInputDataError            a packaged data file is invalid (a server fault, not the
                                        client's): names the file and the entry

The HTTP layer maps every class but `SpeechInputDataError` to 422 problem+json, with `pointer`
(prefixed by where the speech sits in the body) as the failing field.
"""

from __future__ import annotations

from collections.abc import Sequence


class SpeechInputError(ValueError):
    """Root of the speech-input errors. `detail` says what is wrong and what would be right."""

    def __init__(self, detail: str, *, pointer: str | None = None) -> None:
        super().__init__(detail)
        self.detail = detail
        self.pointer = pointer


class EmptyDocumentError(SpeechInputError):
    """The document has no words (or only pauses and punctuation)."""


class MalformedDocumentError(SpeechInputError):
    """The document is not of the documented vendor shape."""


class MarkupError(MalformedDocumentError):
    """Inline markup or SSML that cannot be read."""


class TextMismatchError(SpeechInputError):
    """A mark's value does not match the input text at the mark's offsets."""


class TimeOrderError(SpeechInputError):
    """A time goes backwards or an end lies before its start."""


class OverlapError(SpeechInputError):
    """Two consecutive words overlap in time."""


class VisemeMismatchError(SpeechInputError):
    """Vendor viseme marks that do not fit the words (a mark in no word, a word with none)."""


class PhoneTierMismatchError(SpeechInputError):
    """An aligner's phones tier that does not fit the words (a phone outside every word or
    across two, a label that is no known phone, a word without a phone)."""


class UnknownTierError(SpeechInputError):
    """No tier of the requested (or a known) words-tier name; the message lists the tiers."""

    def __init__(self, detail: str, *, tiers: Sequence[str], pointer: str | None = None) -> None:
        super().__init__(detail, pointer=pointer)
        self.tiers = tuple(tiers)


class UnsupportedLanguageError(SpeechInputError):
    """No packaged data for the language; the message lists the supported ones."""

    def __init__(self, language: str, supported: Sequence[str], *, needed_for: str) -> None:
        self.language = language
        self.supported = tuple(supported)
        super().__init__(
            f"No {needed_for} data for language {language!r}; supported languages: "
            f"{', '.join(self.supported)} (region subtags such as 'en-US' are accepted).",
            pointer="/language",
        )


class SpeechInputDataError(SpeechInputError):
    """A packaged data file under `nova/data/speech_input/` is invalid."""

    def __init__(self, file_name: str, entry: str, problem: str) -> None:
        super().__init__(f"nova/data/speech_input/{file_name}: {entry}: {problem}")
        self.file_name = file_name
        self.entry = entry
