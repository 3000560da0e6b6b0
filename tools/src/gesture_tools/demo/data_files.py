"""Reading the generator's authored files under ``gesture_tools/demo/data``, once, with errors
that name the file and the entry."""

from __future__ import annotations

import functools
import json
from importlib import resources
from importlib.resources.abc import Traversable
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from gesture_tools.demo.errors import DemoDataError
from gesture_tools.demo.spec import DemoSpec, LanguageModels, LexemeForms, LexemeTagAffinity

SPEAKERS_FILE = "speakers.json"
LEXEME_TAGS_FILE = "lexeme_tags.json"
LEXEME_FORMS_FILE = "lexeme_forms.json"
LANGUAGES_FILE = "languages.json"

_Model = TypeVar("_Model", bound=BaseModel)


def demo_data_directory() -> Traversable:
    """The directory ``gesture_tools/demo/data`` inside the installed package."""
    return resources.files("gesture_tools.demo").joinpath("data")


def _read(file_name: str, model: type[_Model]) -> _Model:
    path = demo_data_directory().joinpath(file_name)
    try:
        raw = json.loads(path.read_text("utf-8"))
    except FileNotFoundError:
        raise DemoDataError(f"gesture_tools/demo/data/{file_name} is missing") from None
    except json.JSONDecodeError as error:
        raise DemoDataError(
            f"gesture_tools/demo/data/{file_name}: not valid JSON: {error}"
        ) from None
    if not isinstance(raw, dict):
        raise DemoDataError(f"gesture_tools/demo/data/{file_name}: expected a JSON object")
    raw.pop("_comment", None)
    try:
        return model.model_validate(raw)
    except ValidationError as error:
        problems = "; ".join(
            f"{'.'.join(str(p) for p in e['loc']) or '(top level)'}: {e['msg']}"
            for e in error.errors()
        )
        raise DemoDataError(f"gesture_tools/demo/data/{file_name}: {problems}") from None


@functools.cache
def load_demo_spec() -> DemoSpec:
    """``speakers.json``, validated against the paper's figures."""
    return _read(SPEAKERS_FILE, DemoSpec)


@functools.cache
def load_lexeme_tags() -> LexemeTagAffinity:
    """``lexeme_tags.json``: the lexeme ↔ semantic tag affinity table."""
    return _read(LEXEME_TAGS_FILE, LexemeTagAffinity)


@functools.cache
def load_lexeme_forms() -> LexemeForms:
    """``lexeme_forms.json``: per-lexeme position, trajectory and handedness tendencies."""
    return _read(LEXEME_FORMS_FILE, LexemeForms)


@functools.cache
def load_language_models() -> LanguageModels:
    """``languages.json``: word-duration model and closed word lists per language."""
    return _read(LANGUAGES_FILE, LanguageModels)


def read_text_file(relative_path: str) -> str:
    """A monologue text under ``gesture_tools/demo/data`` (``texts/jl-demo.en.txt``).

    Raises:
        DemoDataError: the file does not exist.
    """
    path = demo_data_directory().joinpath(relative_path)
    try:
        return path.read_text("utf-8")
    except FileNotFoundError:
        raise DemoDataError(f"gesture_tools/demo/data/{relative_path} is missing") from None
