"""Contract versions: which majors a reader accepts, and the check that says so."""

from __future__ import annotations

from typing import Any

SUPPORTED_MAJOR = 1
KNOWN_VERSIONS = ("1.0", "1.1")


class UnsupportedVersionError(ValueError):
    """A document's schema_version has a major this build does not read."""

    def __init__(self, found: object) -> None:
        self.found = found
        super().__init__(
            f"schema_version {found!r} is not supported: this service reads major version "
            f"{SUPPORTED_MAJOR} (every 1.x; known: {', '.join(KNOWN_VERSIONS)})"
        )


def check_schema_version(document: Any, field: str = "schema_version") -> None:
    """Raise UnsupportedVersionError if a raw JSON document declares a major other than 1.

    A document without the field is left to model validation (its default is the current
    version). Call this before pydantic validation so that the client hears about the version,
    not about fields a newer minor added.
    """
    if not isinstance(document, dict) or field not in document:
        return
    version = document[field]
    if not isinstance(version, str):
        raise UnsupportedVersionError(version)
    major, _, minor = version.partition(".")
    if major != str(SUPPORTED_MAJOR) or not minor.isdigit():
        raise UnsupportedVersionError(version)
