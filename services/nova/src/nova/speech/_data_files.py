"""Reading the authored JSON files of the speech module through models; errors name the file."""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from importlib.resources.abc import Traversable
from typing import TypeVar

from pydantic import BaseModel

from nova.speech.errors import SpeechDataError
from service_common.authored_data import parse_authored

ModelT = TypeVar("ModelT", bound=BaseModel)

REGISTRY_FILE = "semantic_tags.json"


def phrase_table_file(language: str) -> str:
    """File name of the phrase table for ``language``: ``semantic_tags.en.json``."""
    return f"semantic_tags.{language}.json"


def lemma_override_file(language: str) -> str:
    """File name of the lemma override table for ``language``: ``lemma_overrides.en.json``."""
    return f"lemma_overrides.{language}.json"


def packaged_data_directory() -> Traversable:
    """The directory ``nova/data/speech`` inside the installed package."""
    return resources.files("nova").joinpath("data/speech")


def _reject_duplicate_keys(
    file_name: str,
) -> Callable[[list[tuple[str, object]]], dict[str, object]]:
    def hook(pairs: list[tuple[str, object]]) -> dict[str, object]:
        result: dict[str, object] = {}
        for key, value in pairs:
            if key in result:
                raise SpeechDataError(f"{file_name}: key {key!r} appears twice in one object")
            result[key] = value
        return result

    return hook


def read_json_model(directory: Traversable, file_name: str, model: type[ModelT]) -> ModelT:
    """``directory/file_name`` validated as ``model``; duplicate keys are an error too.

    Raises:
        SpeechDataError: the file is missing, is not valid JSON, repeats a key within one object,
            or does not fit ``model`` (a wrong type, an unknown key, a missing field). The
            message names the file and the field.
    """
    path = directory.joinpath(file_name)
    try:
        text = path.read_text(encoding="utf-8")
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError) as error:
        raise SpeechDataError(f"{file_name}: file not found in {directory}") from error
    try:
        json.loads(text, object_pairs_hook=_reject_duplicate_keys(file_name))
    except json.JSONDecodeError as error:
        raise SpeechDataError(
            f"{file_name}: invalid JSON at line {error.lineno}, column {error.colno}: {error.msg}"
        ) from error
    return parse_authored(model, text, file_name, _speech_data_error)


def _speech_data_error(file: str, field: str, problem: str) -> SpeechDataError:
    return SpeechDataError(f"{file}: {field}: {problem}")


def check_language(declared: str, file_name: str, language: str) -> None:
    """The ``language`` field of a per-language file must name the language of its file name."""
    if declared != language:
        raise SpeechDataError(
            f"{file_name}: field 'language' is {declared!r} but the file name says {language!r}"
        )
