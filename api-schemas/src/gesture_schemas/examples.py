"""Example documents of the contract that both services show in Swagger.

The two-handed Cup script (3 s, one g-unit) is the request example of the animator's
`POST /v1/clips` and NOVA's text-form answer example. It lives here, once, as a data file; its
text form (the paper's appendix) is rendered from it rather than written a second time.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Any

from gesture_schemas.script import GestureScript
from gesture_schemas.text_form import render_text_script


@cache
def _cup_script_text() -> str:
    return (
        resources.files("gesture_schemas")
        .joinpath("data/examples/cup-script.json")
        .read_text("utf-8")
    )


def cup_script() -> dict[str, Any]:
    """The Cup script as a JSON-ready dict (a fresh copy: callers may embed it in examples)."""
    document: dict[str, Any] = json.loads(_cup_script_text())
    return document


def cup_script_text_form() -> str:
    """The Cup script in the paper's text form (`text/x-gesture-script`)."""
    return render_text_script(GestureScript.model_validate(cup_script()))
