"""Track mappings: which track and attribute of an annotation file means what (paper §4.1).

A mapping is a small declarative JSON document (the default, following the paper's coding
scheme of Fig. 6 and Table IV, is `nova/data/mappings/default.json`). It lists track specs, each
with a `role` (words, utterances, information_structure, monologue, phases, phrases, units), the
track or tier `names` it may have in a file (first match wins; names compare case-insensitively
with spaces, underscores and hyphens alike), whether it is `required`, and per field the
attribute names that may hold it (`@value` is the element's own value: ELAN's annotation value,
ANVIL's element text). `fixed` gives a field a constant (a "rheme" track has kind rheme),
`defaults` a value for an absent attribute. `values` maps aliases to the contract's values per
vocabulary ("belly" -> abdomen, "both" -> 2H); values always compare case-insensitively and
canonical values need no alias. Lexemes compare ignoring case and punctuation.

`load_mapping` validates a user's file and names the bad key in its error.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from functools import cache
from importlib import resources
from typing import Literal, Self, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from gesture_schemas.corpus import PhaseKind
from gesture_schemas.corpus_face import EyebrowKind
from gesture_schemas.enums import (
    Distance,
    Handedness,
    Height,
    Inclination,
    InformationKind,
    MonologueLabel,
    Radial,
    RestPose,
    Trajectory,
)
from gesture_schemas.lexemes import lexeme_names
from nova.corpus.errors import MappingError

Role = Literal[
    "words",
    "utterances",
    "information_structure",
    "monologue",
    "phases",
    "phrases",
    "units",
    "eyebrows",
    "blinks",
]
VALUE_FIELD = "@value"
"""Pseudo attribute name: the element's own value."""
DEFAULT_MAPPING_RESOURCE = "data/mappings/default.json"

LOCATION_DIMENSIONS = ("height", "distance", "radial", "inclination")
_LOCATION_FIELDS = tuple(f"location_{k}.{dim}" for k in (1, 2) for dim in LOCATION_DIMENSIONS)
ROLE_FIELDS: Mapping[str, frozenset[str]] = {
    "words": frozenset({"text"}),
    "utterances": frozenset(),
    "information_structure": frozenset({"kind"}),
    "monologue": frozenset({"label"}),
    "phases": frozenset({"kind", "stroke_count"}),
    "phrases": frozenset(
        {
            "lexeme",
            "handedness",
            "lexical_affiliate",
            "co_occurrence",
            "trajectory",
            "shoulder_width",
            "hand_separation_1",
            "hand_separation_2",
            *_LOCATION_FIELDS,
        }
    ),
    "units": frozenset({"retraction"}),
    "eyebrows": frozenset({"kind", "amplitude", "apex", "release"}),
    "blinks": frozenset(),
}
"""The fields each role can fill (eyebrows and blinks: the face track, `nova.corpus.face`)."""
REQUIRED_FIELDS: Mapping[str, frozenset[str]] = {
    "words": frozenset({"text"}),
    "information_structure": frozenset({"kind"}),
    "monologue": frozenset({"label"}),
    "phases": frozenset({"kind"}),
    "phrases": frozenset({"lexeme", "handedness"}),
}
"""Fields a spec must say where to find (in `fields`) or fix (in `fixed`)."""
SINGLE_ROLES = frozenset(
    {"words", "utterances", "monologue", "phases", "phrases", "units", "eyebrows", "blinks"}
)
"""Roles with at most one track spec; information_structure may have several."""

VOCABULARIES: Mapping[str, tuple[str, ...]] = {
    "phase_kind": tuple(k.value for k in PhaseKind),
    "handedness": tuple(h.value for h in Handedness),
    "height": tuple(h.value for h in Height),
    "distance": tuple(d.value for d in Distance),
    "radial": tuple(r.value for r in Radial),
    "inclination": tuple(i.value for i in Inclination),
    "trajectory": tuple(t.value for t in Trajectory),
    "retraction": tuple(p.value for p in RestPose),
    "information_kind": tuple(k.value for k in InformationKind),
    "monologue_label": tuple(m.value for m in MonologueLabel),
    "eyebrow_kind": get_args(EyebrowKind),
}
"""Closed vocabularies and their contract values; `lexeme` is the shared lexeme registry."""
LEXEME_VOCABULARY = "lexeme"

_SEPARATORS = re.compile(r"[\s_\-]+")
_NOT_ALNUM = re.compile(r"[^0-9a-z]+")


def canonical_name(text: str) -> str:
    """Track, attribute and value names compare in this form: lower case, one '-' per gap."""
    return _SEPARATORS.sub("-", text.strip().lower())


def canonical_lexeme(text: str) -> str:
    """Lexemes compare ignoring case and everything but letters and digits."""
    return _NOT_ALNUM.sub("", text.lower())


class _Strict(BaseModel):
    """Strict types (no "false" for a bool, no "2" for a number), frozen, unknown keys refused."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True)


class TrackSpec(_Strict):
    """Where one role's track is found and how its attributes become fields."""

    role: Role = Field(description="What the track holds.")
    names: tuple[str, ...] = Field(min_length=1, description="Track/tier names, first match wins.")
    required: bool = Field(default=False, description="Refuse files that lack this track.")
    fields: dict[str, tuple[str, ...]] = Field(
        default_factory=dict, description="Field -> attribute names that may hold it."
    )
    fixed: dict[str, str] = Field(default_factory=dict, description="Field -> constant value.")
    defaults: dict[str, str] = Field(
        default_factory=dict, description="Field -> value when the attribute is absent or empty."
    )

    @model_validator(mode="after")
    def _known_fields(self) -> Self:
        valid = ROLE_FIELDS[self.role]
        for where in ("fields", "fixed", "defaults"):
            for key in getattr(self, where):
                if key not in valid:
                    raise ValueError(
                        f"{where}.{key}: role {self.role!r} has no field {key!r}; valid fields: "
                        f"{', '.join(sorted(valid)) or 'none'}"
                    )
        for key, names in self.fields.items():
            if not names:
                raise ValueError(f"fields.{key}: list at least one attribute name")
        missing = REQUIRED_FIELDS.get(self.role, frozenset()) - set(self.fields) - set(self.fixed)
        if missing:
            raise ValueError(
                f"role {self.role!r} needs field(s) {', '.join(sorted(missing))} in 'fields' "
                "or 'fixed'"
            )
        return self


class TrackMapping(_Strict):
    """A whole mapping document."""

    comment: str | None = Field(default=None, alias="_comment", description="Free text.")
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$", description="Mapping name.")
    description: str = Field(default="", description="What coding scheme this maps.")
    tracks: tuple[TrackSpec, ...] = Field(min_length=1, description="Track specs.")
    values: dict[str, dict[str, str]] = Field(
        default_factory=dict, description="Vocabulary -> alias -> contract value."
    )
    empty_values: tuple[str, ...] = Field(
        default=("", "-", "none", "n/a", "null"),
        description="Attribute values that mean 'not annotated'.",
    )
    link_window_s: float = Field(
        default=10.0,
        gt=0,
        le=600,
        description="A link given as words is matched to the nearest occurrence within this "
        "many seconds of the gesture.",
    )

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        roles: list[str] = [spec.role for spec in self.tracks]
        for role in SINGLE_ROLES:
            if roles.count(role) > 1:
                raise ValueError(f"tracks: role {role!r} appears {roles.count(role)} times")
        for vocabulary, aliases in self.values.items():
            for alias, target in aliases.items():
                _check_alias(vocabulary, alias, target)
        for k, spec in enumerate(self.tracks):
            for where in ("fixed", "defaults"):
                for key, value in getattr(spec, where).items():
                    vocab = field_vocabulary(spec.role, key)
                    if vocab is not None and self.resolve(vocab, value) is None:
                        raise ValueError(
                            f"tracks.{k}.{where}.{key}: {value!r} is not a valid {vocab}; "
                            f"valid: {', '.join(valid_values(vocab))}"
                        )
        return self

    def specs(self, role: str) -> tuple[TrackSpec, ...]:
        return tuple(spec for spec in self.tracks if spec.role == role)

    def is_empty(self, value: str | None) -> bool:
        if value is None:
            return True
        return canonical_name(value) in {canonical_name(v) for v in self.empty_values}

    def resolve(self, vocabulary: str, value: str) -> str | None:
        """The contract value `value` stands for in `vocabulary`, or None."""
        if vocabulary == LEXEME_VOCABULARY:
            wanted = canonical_lexeme(value)
            table = {canonical_lexeme(n): n for n in lexeme_names()}
            aliases = {canonical_lexeme(a): t for a, t in self.values.get(vocabulary, {}).items()}
            return aliases.get(wanted) or table.get(wanted)
        wanted = canonical_name(value)
        for canonical in VOCABULARIES[vocabulary]:
            if canonical_name(canonical) == wanted:
                return canonical
        for alias, target in self.values.get(vocabulary, {}).items():
            if canonical_name(alias) == wanted:
                return self.resolve(vocabulary, target)
        return None


FIELD_VOCABULARY: Mapping[str, str] = {
    "kind": "phase_kind",
    "handedness": "handedness",
    "trajectory": "trajectory",
    "retraction": "retraction",
    "label": "monologue_label",
    "lexeme": LEXEME_VOCABULARY,
    **{f"location_{k}.{dim}": dim for k in (1, 2) for dim in LOCATION_DIMENSIONS},
}
"""Field -> vocabulary its values come from (see `field_vocabulary` for `kind`)."""


def field_vocabulary(role: str, field: str) -> str | None:
    """The vocabulary of `field` in `role`, or None for free-form fields."""
    if field == "kind" and role == "information_structure":
        return "information_kind"
    if field == "kind" and role == "eyebrows":
        return "eyebrow_kind"
    return FIELD_VOCABULARY.get(field)


def valid_values(vocabulary: str) -> tuple[str, ...]:
    if vocabulary == LEXEME_VOCABULARY:
        return tuple(sorted(lexeme_names()))
    return VOCABULARIES[vocabulary]


def _check_alias(vocabulary: str, alias: str, target: str) -> None:
    if vocabulary != LEXEME_VOCABULARY and vocabulary not in VOCABULARIES:
        raise ValueError(
            f"values.{vocabulary}: unknown vocabulary; valid: "
            f"{', '.join(sorted([*VOCABULARIES, LEXEME_VOCABULARY]))}"
        )
    valid = valid_values(vocabulary)
    if vocabulary == LEXEME_VOCABULARY:
        ok = canonical_lexeme(target) in {canonical_lexeme(v) for v in valid}
    else:
        ok = canonical_name(target) in {canonical_name(v) for v in valid}
    if not ok:
        raise ValueError(
            f"values.{vocabulary}.{alias}: {target!r} is not a {vocabulary} value; valid: "
            f"{', '.join(valid)}"
        )


def load_mapping(data: bytes | str, source: str = "mapping file") -> TrackMapping:
    """Parse and validate a mapping document; MappingError names the bad key."""
    try:
        raw = json.loads(data)
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise MappingError(f"The {source} is not valid JSON: {error}.") from None
    except RecursionError:
        raise MappingError(f"The {source} nests too deeply.") from None
    if not isinstance(raw, dict):
        raise MappingError(f"The {source} must be a JSON object with 'name' and 'tracks'.")
    try:
        # Strict validation of the JSON text: arrays still become tuples, a string is no bool.
        return TrackMapping.model_validate_json(data)
    except ValidationError as error:
        problems = []
        for item in error.errors()[:5]:
            where = ".".join(str(part) for part in item["loc"]) or "(top level)"
            message = str(item["msg"]).removeprefix("Value error, ")
            problems.append(f"{where}: {message}")
        more = len(error.errors()) - len(problems)
        raise MappingError(
            f"The {source} is not a valid track mapping: {'; '.join(problems)}"
            + (f"; and {more} more" if more > 0 else "")
            + ".",
            keys=[".".join(str(p) for p in item["loc"]) for item in error.errors()],
        ) from None


@cache
def default_mapping() -> TrackMapping:
    """The packaged mapping following the paper's coding scheme (loaded once)."""
    text = resources.files("nova").joinpath(DEFAULT_MAPPING_RESOURCE).read_text("utf-8")
    try:
        return load_mapping(text, source=f"nova/{DEFAULT_MAPPING_RESOURCE}")
    except MappingError as error:
        raise RuntimeError(f"packaged mapping is invalid: {error.detail}") from None
