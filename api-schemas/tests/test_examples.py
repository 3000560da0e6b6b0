"""Every example document validates against its model and survives a JSON round trip."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pydantic import BaseModel

from gesture_schemas import ClipRequest, GestureScript, TaggedSpeech
from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.examples import cup_script, cup_script_text_form
from gesture_schemas.profile import GestureProfile
from gesture_schemas.text_form import parse_text_script

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
MODELS: dict[str, type[BaseModel]] = {
    "tagged-speech": TaggedSpeech,
    "gesture-script": GestureScript,
    "clip-request": ClipRequest,
    "annotated-corpus": AnnotatedCorpus,
    "gesture-profile": GestureProfile,
}


def _model_for(path: Path) -> type[BaseModel]:
    for prefix, model in MODELS.items():
        if path.name.startswith(prefix + "."):
            return model
    raise AssertionError(f"{path.name}: example names start with one of {sorted(MODELS)}")


EXAMPLE_FILES = sorted(EXAMPLES.glob("*.json"))


def test_there_are_examples_of_the_main_documents() -> None:
    stems = {p.name.split(".")[0] for p in EXAMPLE_FILES}
    assert {"tagged-speech", "gesture-script", "clip-request"} <= stems


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example_validates_and_round_trips(path: Path) -> None:
    model = _model_for(path)
    raw = json.loads(path.read_text("utf-8"))
    document = model.model_validate(raw)
    again = model.model_validate_json(document.model_dump_json())
    assert again == document


def test_appendix_script_keeps_the_papers_numbers() -> None:
    script = GestureScript.model_validate_json(
        (EXAMPLES / "gesture-script.appendix.json").read_text("utf-8")
    )
    fist, umbrella = script.units[0].gestures
    assert fist.stroke is not None and fist.hold is not None
    # Appendix: "total stroke duration = 1,685" from stroke start to the last after-stroke end.
    assert fist.stroke.last_end - fist.stroke.start == pytest.approx(1.685, abs=1e-3)
    # "# end time = 11,377": the hold ends the gesture.
    assert fist.hold.start + fist.hold.duration == pytest.approx(fist.end, abs=1e-3)
    assert fist.stroke.count == 1 + len(fist.stroke.after_stroke_ends) == 3
    assert umbrella.start == pytest.approx(fist.end)
    assert script.units[0].retraction.pose.value == "at-side"


def test_the_swagger_cup_script_is_a_valid_script_whose_text_form_reads_back() -> None:
    script = GestureScript.model_validate(cup_script())
    text = cup_script_text_form()
    assert "lexeme=Cup" in text and "RETRACT_GESTURE pose=at-side" in text
    assert parse_text_script(text) == script
    # A fresh copy each call: one service's example edits cannot leak into the other's.
    first = cup_script()
    first["speaker"] = "mr"
    assert cup_script()["speaker"] == "jl"
