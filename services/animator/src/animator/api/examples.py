"""Request examples shown in Swagger (/docs) for `POST /v1/clips`; a test posts every one."""

from __future__ import annotations

from typing import Any, Final

from gesture_schemas.examples import cup_script, cup_script_text_form

_CUP_SCRIPT: Final[dict[str, Any]] = cup_script()

CLIP_EXAMPLES: Final[dict[str, dict[str, Any]]] = {
    "glb": {
        "summary": "A two-handed Cup as a kinematic glTF clip",
        "value": {
            "mode": "kinematic",
            "format": "glb",
            "fps": 30,
            "character": "jl",
            "script": _CUP_SCRIPT,
        },
    },
    "json-dynamic": {
        "summary": "The same, simulated in MuJoCo, as joint tracks in JSON",
        "value": {
            "mode": "dynamic",
            "format": "json",
            "fps": 30,
            "character": "default",
            "script": _CUP_SCRIPT,
        },
    },
    "png": {
        "summary": "A contact sheet of the stroke end, to look at in the browser",
        "value": {
            "mode": "kinematic",
            "format": "png",
            "fps": 30,
            "character": "mr",
            "script": _CUP_SCRIPT,
        },
    },
}
"""Examples of `POST /v1/clips` with a JSON ClipRequest."""

CUP_TEXT_SCRIPT: Final = cup_script_text_form()
"""The Cup script of `CLIP_EXAMPLES` in the paper's text form (appendix): a body of Content-Type
`text/x-gesture-script`."""
