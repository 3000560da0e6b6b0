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

CUP_TEXT_SCRIPT: Final = (
    '# schema_version = "1.0"\n'
    '# speaker = "jl"\n'
    '# generator = {"name": "swagger-example", "seed": null, "version": "1"}\n'
    "# duration = 3.0\n"
    '# timing_source = "measured"\n'
    "\n"
    "BEGIN_BODY_ROTATIONS\n"
    "END_BODY_ROTATIONS\n"
    "\n"
    "BEGIN_HEAD_ROTATIONS\n"
    "  ROTATE_HEAD right-front 0.4\n"
    "END_HEAD_ROTATIONS\n"
    "\n"
    "#-----\n"
    "BEGIN_G_UNIT\n"
    "  BEGIN_GESTURE\n"
    "    # start time = 0.5\n"
    "    lexeme=Cup\n"
    "    handedness=2H\n"
    "    handshape=open-rlx\n"
    "    type=prep+stroke+hold\n"
    "    # total stroke duration = 0.4\n"
    "    stroke.trajectory=curved\n"
    "    hold.time.duration=0.5\n"
    "    hold.time.start=1.4\n"
    "    stroke.time.duration=0.4\n"
    "    stroke.time.end=1.4\n"
    "    stroke.number=1\n"
    "    stroke.position.start.2h_distance=0.8\n"
    "    stroke.position.start.height=chest\n"
    "    stroke.position.start.distance=close\n"
    "    stroke.position.start.radial=front\n"
    "    stroke.position.start.inclination=normal\n"
    "    stroke.position.end.2h_distance=1.2\n"
    "    stroke.position.end.height=chest\n"
    "    stroke.position.end.distance=normal\n"
    "    stroke.position.end.radial=front\n"
    "    stroke.position.end.inclination=normal\n"
    "    # end time = 1.9\n"
    "  END_GESTURE\n"
    "\n"
    "  RETRACT_GESTURE pose=at-side # start time = 1.9\n"
    "END_G_UNIT\n"
)
"""The Cup script of `CLIP_EXAMPLES` in the paper's text form (appendix): a body of Content-Type
`text/x-gesture-script`."""
