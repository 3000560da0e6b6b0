"""Errors of corpus import: every way an uploaded annotation file can be refused.

The hierarchy (all `service_common.DomainError`s, without an HTTP status: NOVA's API layer maps
them onto RFC 9457 problems with the status shown, in `nova.api.problem_map`; the CLI prints
their one-line `detail`)::

    CorpusImportError                 422  root: the file cannot become an AnnotatedCorpus
    ├── CorpusTooLargeError           413  bytes or element counts over `ImportLimits`
    ├── CorpusFormatError             400  not a format we read (extension / sniffing failed)
    ├── CorpusEncodingError           400  bytes do not decode in the detected encoding
    ├── MalformedXmlError             400  not well-formed XML (truncated, mismatched tags)
    ├── UnsafeXmlError                400  DTD, entity declaration or external reference
    ├── MalformedJsonError            400  native JSON that does not parse
    ├── CorpusStructureError          422  well-formed but not ANVIL/ELAN (missing attributes…)
    ├── MissingTrackError             422  a required track/tier is absent
    ├── AnnotationValueError          422  an element's value is invalid (unknown lexeme…)
    ├── TimeOrderError                422  times negative, not finite, reversed or out of order
    ├── CorpusValidationError         422  the assembled corpus fails the contract's checks
    └── MappingError                  422  the track mapping file itself is invalid

Each error's `detail` says what was wrong and what would have been valid; structured facts
(required and found track names, the element index and time, valid values) are also problem
extension members.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from gesture_schemas.problem import FieldError
from service_common.domain_errors import DomainError


class CorpusImportError(DomainError):
    """Root of every corpus import failure."""


class CorpusTooLargeError(CorpusImportError):
    """Bytes or element counts over `ImportLimits`."""


class CorpusFormatError(CorpusImportError):
    """Not a format we read (the extension or sniffing failed)."""


class CorpusEncodingError(CorpusImportError):
    """The bytes do not decode in the detected encoding."""


class MalformedXmlError(CorpusImportError):
    """Not well-formed XML (truncated, mismatched tags)."""


class UnsafeXmlError(CorpusImportError):
    """A DTD, an entity declaration or an external reference."""


class MalformedJsonError(CorpusImportError):
    """Native JSON that does not parse."""


class CorpusStructureError(CorpusImportError):
    """Well-formed, but not ANVIL or ELAN (missing attributes, …)."""


class MissingTrackError(CorpusImportError):
    """A required track is absent; names what was required, what was found, how to map."""

    def __init__(
        self, detail: str, *, required: Sequence[str], found: Sequence[str], **extensions: Any
    ) -> None:
        super().__init__(detail, required=list(required), found=list(found), **extensions)
        self.required = tuple(required)
        self.found = tuple(found)


class AnnotationValueError(CorpusImportError):
    """An element's value is invalid (an unknown lexeme, …)."""


class TimeOrderError(CorpusImportError):
    """Times negative, not finite, reversed or out of order."""


class CorpusValidationError(CorpusImportError):
    """The corpus breaks a rule of the AnnotatedCorpus contract; `errors` point at fields."""

    def __init__(self, detail: str, *, errors: Sequence[FieldError] = ()) -> None:
        super().__init__(detail, errors=errors)


class MappingError(CorpusImportError):
    """The track mapping file itself is invalid."""
