"""The registry of language-independent semantic tags (§4.2, Table VII).

The paper uses 87 semantic tags and lists 28 frequent ones in Table VII. The registry
``data/speech/semantic_tags.json`` holds, for each tag, its name (as in the paper where the paper
names it), a description, whether it is one of Table VII's 28, and example words per language.
Phrase tables (:mod:`nova.speech.semantic_tags`) may only use tags of the registry.
"""

from __future__ import annotations

import difflib
import functools
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from importlib.resources.abc import Traversable
from types import MappingProxyType
from typing import Annotated

from pydantic import Field

from nova.speech._data_files import REGISTRY_FILE, packaged_data_directory, read_json_model
from nova.speech.errors import SpeechDataError
from service_common.authored_data import AuthoredModel

_TAG_NAME = re.compile(r"[A-Z][A-Z0-9]*(?:_[A-Z0-9]+)*")


@dataclass(frozen=True)
class TagDefinition:
    """One semantic tag.

    Attributes:
        name: upper-case identifier, e.g. ``"AGGRESSION"``.
        description: what the tag subsumes, for the people who extend the phrase tables.
        in_table_vii: whether the tag is one of the 28 listed in the paper's Table VII.
        examples: language code → example words or phrases (Table VII's words for English).
    """

    name: str
    description: str
    in_table_vii: bool
    examples: Mapping[str, tuple[str, ...]] = field(default_factory=dict, hash=False)

    def __post_init__(self) -> None:
        if not _TAG_NAME.fullmatch(self.name):
            raise ValueError(f"tag name {self.name!r} must be upper case with underscores")
        if not self.description.strip():
            raise ValueError(f"tag {self.name}: the description is empty")


@dataclass(frozen=True)
class TagRegistry:
    """All semantic tags, in the order of the registry file; names are unique."""

    tags: tuple[TagDefinition, ...]
    _by_name: Mapping[str, TagDefinition] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        by_name: dict[str, TagDefinition] = {}
        for tag in self.tags:
            if tag.name in by_name:
                raise ValueError(f"tag {tag.name} is defined twice")
            by_name[tag.name] = tag
        object.__setattr__(self, "_by_name", MappingProxyType(by_name))

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def __iter__(self) -> Iterator[TagDefinition]:
        return iter(self.tags)

    def __len__(self) -> int:
        return len(self.tags)

    @property
    def names(self) -> tuple[str, ...]:
        """Tag names in registry order."""
        return tuple(tag.name for tag in self.tags)

    @property
    def table_vii(self) -> tuple[TagDefinition, ...]:
        """The tags that the paper lists in Table VII."""
        return tuple(tag for tag in self.tags if tag.in_table_vii)

    def get(self, name: str) -> TagDefinition:
        """The tag called ``name``.

        Raises:
            KeyError: with the closest names, if there is no such tag.
        """
        try:
            return self._by_name[name]
        except KeyError:
            raise KeyError(f"unknown semantic tag {name!r}{self.suggest(name)}") from None

    def suggest(self, name: str) -> str:
        """A ``"; did you mean ...?"`` suffix for error messages, or ``""``."""
        close = difflib.get_close_matches(name.upper(), self._by_name, n=3, cutoff=0.6)
        return f"; did you mean {' or '.join(close)}?" if close else ""


NonEmptyText = Annotated[str, Field(min_length=1, pattern=r"\S")]


class TagEntry(AuthoredModel):
    """One tag of ``semantic_tags.json``."""

    name: NonEmptyText
    table_vii: bool = False
    description: NonEmptyText
    examples: dict[str, tuple[NonEmptyText, ...]] = Field(default_factory=dict)


class TagRegistryFile(AuthoredModel):
    """``semantic_tags.json``: every semantic tag (§4.2, Table VII)."""

    description: str
    tags: tuple[TagEntry, ...] = Field(min_length=1)


def load_tag_registry(directory: Traversable | None = None) -> TagRegistry:
    """Read and validate ``semantic_tags.json`` from ``directory`` (default: the packaged data).

    Raises:
        SpeechDataError: naming the file and the entry that is wrong.
    """
    if directory is None:
        return _packaged_registry()
    document = read_json_model(directory, REGISTRY_FILE, TagRegistryFile)
    tags: list[TagDefinition] = []
    seen: set[str] = set()
    for index, item in enumerate(document.tags):
        where = f"{REGISTRY_FILE}: tags[{index}] ({item.name})"
        if not _TAG_NAME.fullmatch(item.name):
            raise SpeechDataError(f"{where}: a tag name is upper case with underscores")
        if item.name in seen:
            raise SpeechDataError(f"{where}: the tag is defined twice")
        seen.add(item.name)
        examples = MappingProxyType(dict(item.examples))
        tags.append(TagDefinition(item.name, item.description, item.table_vii, examples))
    return TagRegistry(tuple(tags))


@functools.cache
def _packaged_registry() -> TagRegistry:
    return load_tag_registry(packaged_data_directory())


def tag_names() -> tuple[str, ...]:
    """Names of all semantic tags of the packaged registry, in registry order."""
    return _packaged_registry().names
