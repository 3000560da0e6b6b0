"""Authored data files (tables, lexicons, characters) read through pydantic models.

    AuthoredModel        strict, frozen, no unknown keys: `"tune": "false"` is not a bool, a
                         misspelt key is not silently ignored, a missing field is named
    AuthoredFile         an AuthoredModel for a whole file, whose top level may carry a
                         `_comment` for the people who edit it
    parse_authored(model, text, where) -> the model, or an error naming the file and the field

Strict validation from JSON text still accepts a JSON array for a tuple field and an integer for
a float field (pydantic's strict JSON mode), so data files stay as they are written. Nothing
here imports a web framework: a pure core may use it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from service_common.domain_errors import DomainError

ModelT = TypeVar("ModelT", bound=BaseModel)


class AuthoredModel(BaseModel):
    """Base of every authored-data model: strict types, frozen, unknown keys refused."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class AuthoredFile(AuthoredModel):
    """A whole authored file; `_comment` at its top level is for its editors."""

    model_config = ConfigDict(populate_by_name=True)

    comment: str | None = Field(default=None, alias="_comment")


class AuthoredDataError(DomainError):
    """An authored data file does not fit its model; `file` and `field` say where."""

    def __init__(self, file: str, field: str, problem: str) -> None:
        super().__init__(f"{file}: {field}: {problem}", file=file, field=field)
        self.file = file
        self.field = field
        self.problem = problem


def field_path(loc: Sequence[int | str]) -> str:
    """A pydantic location as a dotted path: `("lexemes", "Cup", 1)` -> `lexemes.Cup[1]`."""
    path = ""
    for part in loc:
        path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else str(part))
    return path or "(top level)"


DataErrorFactory = Callable[[str, str, str], Exception]
"""Builds a core's own data error from (file, field, problem)."""


def parse_authored(
    model: type[ModelT],
    text: str | bytes,
    where: str,
    error_type: DataErrorFactory = AuthoredDataError,
) -> ModelT:
    """`text` (JSON) validated as `model`.

    Raises:
        AuthoredDataError (or what `error_type` builds): the text is not JSON, or the first field
            that does not fit (a wrong type, an unknown key, a missing field, a failed check),
            named together with the file `where`.
    """
    try:
        return model.model_validate_json(text)
    except ValidationError as error:
        first = error.errors(include_url=False)[0]
        if first["type"] == "json_invalid":
            raise error_type(where, "(file)", f"is not valid JSON: {first['msg']}") from None
        more = error.error_count() - 1
        problem = first["msg"] + (f" (and {more} more problems)" if more > 0 else "")
        raise error_type(where, field_path(first["loc"]), problem) from None
