"""Request examples shown in Swagger (/docs) for `POST /v1/clips`; a test posts every one."""

from __future__ import annotations

from typing import Any, Final

_CUP_SCRIPT: Final[dict[str, Any]] = {
    "schema_version": "1.0",
    "speaker": "jl",
    "generator": {"name": "swagger-example", "version": "1"},
    "duration": 3.0,
    "head_rotations": [{"direction": "right-front", "start": 0.4}],
    "units": [
        {
            "gestures": [
                {
                    "lexeme": "Cup",
                    "handedness": "2H",
                    "handshape": "open-rlx",
                    "phase_structure": "prep+stroke+hold",
                    "start": 0.5,
                    "end": 1.9,
                    "stroke": {
                        "end": 1.4,
                        "duration": 0.4,
                        "count": 1,
                        "trajectory": "curved",
                        "start_position": {
                            "height": "chest",
                            "distance": "close",
                            "radial": "front",
                            "hand_separation": 0.8,
                        },
                        "end_position": {
                            "height": "chest",
                            "distance": "normal",
                            "radial": "front",
                            "hand_separation": 1.2,
                        },
                    },
                    "hold": {"start": 1.4, "duration": 0.5},
                }
            ],
            "retraction": {"pose": "at-side", "start": 1.9},
        }
    ],
}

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
