"""Errors of the phonetics module (espeak-ng synthesis, G2P, viseme mapping).

::

    PhoneticsError(ValueError)          root
    ├── UnsupportedPhoneticsLanguageError  no G2P / voice for the language; lists the supported
    ├── EspeakUnavailableError          libespeak-ng cannot be loaded or initialized (a server
    │                                   fault: install the Debian package espeak-ng)
    ├── EspeakSynthesisError            espeak-ng refused the text or produced no words
    ├── IpaError                        espeak-ng produced a symbol outside the inventory
    └── PhoneticsDataError              a packaged data file is invalid (server fault)
"""

from __future__ import annotations

from collections.abc import Sequence


class PhoneticsError(ValueError):
    """Root of the phonetics errors; `detail` says what is wrong and what would be right."""

    def __init__(self, detail: str) -> None:
        super().__init__(detail)
        self.detail = detail


class UnsupportedPhoneticsLanguageError(PhoneticsError):
    """The language has no espeak-ng voice / G2P here; `supported` lists those that do."""

    def __init__(self, language: str, supported: Sequence[str], *, needed_for: str) -> None:
        self.language = language
        self.supported = tuple(supported)
        super().__init__(
            f"No {needed_for} for language {language!r}; supported languages: "
            f"{', '.join(self.supported)} (region subtags such as 'en-US' are accepted)."
        )


class EspeakUnavailableError(PhoneticsError):
    """libespeak-ng is missing or failed to initialize."""


class EspeakSynthesisError(PhoneticsError):
    """espeak-ng could not synthesize the text."""


class IpaError(PhoneticsError):
    """An IPA string with a symbol the contract's inventory lacks."""


class PhoneticsDataError(PhoneticsError):
    """A packaged data file under `nova/data/phonetics/` is invalid."""
