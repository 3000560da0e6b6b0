"""The shared lexeme registry (paper §3.1): names, forms and whether the animator models them.

The registry is authored data (`data/lexemes.json`); this module loads and validates it once.
NOVA's gesture lexicon and the animator's animation lexicon must both cover it.
"""

from __future__ import annotations

from enum import StrEnum
from functools import cache
from importlib import resources

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from gesture_schemas.base import ContractModel


class LexemeCategory(StrEnum):
    """McNeill's gesture categories (McNeill 1992), plus adaptors."""

    DEICTIC = "deictic"
    METAPHORIC = "metaphoric"
    ICONIC = "iconic"
    EMBLEM = "emblem"
    BEAT = "beat"
    ADAPTOR = "adaptor"


class Lexeme(ContractModel):
    """One entry of the shared gesture lexicon."""

    name: str = Field(pattern=r"^[A-Z][A-Za-z]+$", description="Lexeme name, CamelCase.")
    description: str = Field(min_length=10, description="One line describing the gesture's form.")
    category: LexemeCategory = Field(description="Gesture category after McNeill (1992).")
    animated: bool = Field(description="Whether the animator's lexicon models this lexeme.")
    named_in_paper: bool = Field(description="Whether Neff et al. (2008) name this lexeme.")


class LexemeRegistry(ContractModel):
    """The registry document: every lexeme exactly once."""

    lexemes: tuple[Lexeme, ...]

    def names(self) -> tuple[str, ...]:
        return tuple(lexeme.name for lexeme in self.lexemes)

    def animated_names(self) -> tuple[str, ...]:
        return tuple(lexeme.name for lexeme in self.lexemes if lexeme.animated)

    def get(self, name: str) -> Lexeme:
        for lexeme in self.lexemes:
            if lexeme.name == name:
                return lexeme
        raise KeyError(f"unknown lexeme {name!r}; known lexemes: {', '.join(self.names())}")


REGISTRY_FILE = "gesture_schemas/data/lexemes.json"


class _StrictLexeme(Lexeme):
    model_config = ConfigDict(strict=True)


class LexemeRegistryFile(BaseModel):
    """`data/lexemes.json` as authored: strict types (no "false" for a bool), no unknown keys."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True, populate_by_name=True)

    comment: str | None = Field(default=None, alias="_comment")
    lexemes: tuple[_StrictLexeme, ...] = Field(min_length=1)


def parse_lexeme_registry(text: str, where: str = REGISTRY_FILE) -> LexemeRegistry:
    """The registry authored in `text` (the JSON of `data/lexemes.json`).

    Raises:
        ValueError: naming the file and the first field that is wrong (a wrong type, an unknown
            key, a missing field), or the lexemes listed more than once.
    """
    try:
        document = LexemeRegistryFile.model_validate_json(text)
    except ValidationError as error:
        first = error.errors(include_url=False)[0]
        field = "".join(
            f"[{part}]" if isinstance(part, int) else f".{part}" for part in first["loc"]
        ).lstrip(".")
        raise ValueError(f"{where}: {field or '(top level)'}: {first['msg']}") from None
    registry = LexemeRegistry(
        lexemes=tuple(Lexeme(**entry.model_dump()) for entry in document.lexemes)
    )
    names = registry.names()
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f"{where}: lexemes: {duplicates} are listed more than once")
    return registry


@cache
def lexeme_registry() -> LexemeRegistry:
    """Load the registry from package data (once per process)."""
    return parse_lexeme_registry(
        resources.files("gesture_schemas").joinpath("data/lexemes.json").read_text("utf-8")
    )


@cache
def lexeme_names() -> frozenset[str]:
    """All registered lexeme names."""
    return frozenset(lexeme_registry().names())


def check_lexeme(name: str) -> str:
    """Return `name` if it is a registered lexeme, else raise ValueError listing the valid ones."""
    if name not in lexeme_names():
        raise ValueError(
            f"unknown lexeme {name!r}; valid lexemes: {', '.join(sorted(lexeme_names()))}"
        )
    return name
