"""Request and response examples shown in Swagger (/docs) and ReDoc (/redoc) for NOVA's routes.

Each request example is complete and works against the shipped speakers (or, for uploads, the
small corpus `TINY_CORPUS`); `tests/test_openapi_contract.py` sends every one.
"""

from __future__ import annotations

from typing import Any, Final

from gesture_schemas.examples import cup_script_text_form

_STAR_WARS_MARKUP: Final = (
    "During the battle, [rebel spies managed to steal secret plans to the Empire's ultimate "
    "weapon, *the Death Star*.]"
)

SCRIPT_EXAMPLES: Final[dict[str, dict[str, Any]]] = {
    "markup": {
        "summary": "Text with inline rheme [ ] and focus * * (the paper's §4.1.1 example)",
        "value": {
            "speaker": "jl",
            "seed": 7,
            "speech": {"format": "markup", "language": "en", "document": _STAR_WARS_MARKUP},
        },
    },
    "text-de": {
        "summary": "Plain German text in MR's style (timings estimated, structure automatic)",
        "value": {
            "speaker": "mr",
            "seed": 3,
            "speech": {
                "format": "text",
                "language": "de",
                "document": "Aber Sie müssen doch zugeben, dass dieser Roman ein Desaster ist.",
            },
        },
    },
    "tagged": {
        "summary": "TaggedSpeech with TTS word timings and explicit theme, rheme and focus",
        "value": {
            "speaker": "jl",
            "seed": 1,
            "options": {"selection": "sample"},
            "speech": {
                "language": "en",
                "words": [
                    {"text": "We", "start": 0.0, "end": 0.18},
                    {"text": "will", "start": 0.18, "end": 0.4},
                    {"text": "destroy", "start": 0.4, "end": 0.86},
                    {"text": "the", "start": 0.86, "end": 0.95},
                    {"text": "entire", "start": 0.95, "end": 1.38},
                    {"text": "planet", "start": 1.38, "end": 1.82},
                ],
                "utterances": [{"start_word": 0, "end_word": 6}],
                "information_structure": [
                    {"kind": "theme", "start_word": 0, "end_word": 2},
                    {"kind": "rheme", "start_word": 2, "end_word": 6},
                    {"kind": "focus", "start_word": 4, "end_word": 6},
                ],
            },
        },
    },
}
"""Examples of `POST /v1/scripts`."""

ANIMATE_EXAMPLES: Final[dict[str, dict[str, Any]]] = {
    "glb": {
        "summary": "Markup in, a kinematic glTF clip out",
        "value": {
            **SCRIPT_EXAMPLES["markup"]["value"],
            "animation": {"mode": "kinematic", "format": "glb", "fps": 30, "character": "jl"},
        },
    },
    "bvh-dynamic": {
        "summary": "German text in, a MuJoCo-simulated BVH clip out",
        "value": {
            **SCRIPT_EXAMPLES["text-de"]["value"],
            "animation": {"mode": "dynamic", "format": "bvh", "fps": 30, "character": "mr"},
        },
    },
    "png": {
        "summary": "A contact sheet of the stroke ends, to look at in the browser",
        "value": {
            **SCRIPT_EXAMPLES["markup"]["value"],
            "animation": {"mode": "kinematic", "format": "png", "fps": 30, "character": "jl"},
        },
    },
}
"""Examples of `POST /v1/animate`."""


# A 7.3 s corpus of three gestures in two g-units (the ANVIL test fixture of nova's corpus tests,
# converted to the native JSON form), small enough to paste or save as `tiny-demo.json`.
TINY_CORPUS: Final[dict[str, Any]] = {
    "schema_version": "1.0",
    "speaker": "tiny-demo",
    "language": "en",
    "media_duration": 7.3,
    "source": {"format": "json", "file_name": "tiny-demo.json"},
    "words": [
        {"text": "so", "start": 0.0, "end": 0.3},
        {"text": "the", "start": 0.3, "end": 0.45},
        {"text": "rebels", "start": 0.45, "end": 0.95},
        {"text": "attack", "start": 0.95, "end": 1.5},
        {"text": "the", "start": 1.5, "end": 1.65},
        {"text": "empire", "start": 1.65, "end": 2.2},
        {"text": "and", "start": 2.2, "end": 2.4},
        {"text": "you", "start": 2.4, "end": 2.7},
        {"text": "know", "start": 2.7, "end": 3.0},
        {"text": "nothing", "start": 3.0, "end": 3.6},
        {"text": "here", "start": 6.0, "end": 6.4},
        {"text": "today", "start": 6.4, "end": 7.0},
    ],
    "utterances": [
        {"start_word": 0, "end_word": 6},
        {"start_word": 6, "end_word": 10},
        {"start_word": 10, "end_word": 12},
    ],
    "information_structure": [
        {"start_word": 0, "end_word": 2, "kind": "theme"},
        {"start_word": 2, "end_word": 6, "kind": "rheme"},
        {"start_word": 3, "end_word": 4, "kind": "focus"},
        {"start_word": 7, "end_word": 10, "kind": "rheme"},
        {"start_word": 9, "end_word": 10, "kind": "focus"},
        {"start_word": 10, "end_word": 12, "kind": "rheme"},
        {"start_word": 11, "end_word": 12, "kind": "focus"},
    ],
    "monologue_segments": [],
    "phases": [
        {"start": 0.5, "end": 0.9, "kind": "preparation", "stroke_count": 1},
        {"start": 0.9, "end": 1.3, "kind": "stroke", "stroke_count": 1},
        {"start": 1.3, "end": 1.6, "kind": "hold", "stroke_count": 1},
        {"start": 1.6, "end": 2.2, "kind": "stroke", "stroke_count": 2},
        {"start": 2.2, "end": 2.6, "kind": "retraction", "stroke_count": 1},
        {"start": 5.6, "end": 6.0, "kind": "preparation", "stroke_count": 1},
        {"start": 6.0, "end": 6.8, "kind": "hold", "stroke_count": 1},
        {"start": 6.8, "end": 7.3, "kind": "retraction", "stroke_count": 1},
    ],
    "phrases": [
        {
            "start": 0.5,
            "end": 1.6,
            "lexeme": "Cup",
            "handedness": "2H",
            "lexical_affiliate": {"start_word": 3, "end_word": 4},
            "co_occurrence": {"start_word": 3, "end_word": 4},
            "trajectory": "straight",
            "location_1": {
                "height": "chest",
                "distance": "normal",
                "radial": "front",
                "inclination": "normal",
            },
            "location_2": {
                "height": "abdomen",
                "distance": "normal",
                "radial": "front",
                "inclination": "normal",
            },
            "shoulder_width": 100.0,
            "hand_separation_1": 60.0,
            "hand_separation_2": 80.0,
        },
        {
            "start": 1.6,
            "end": 2.2,
            "lexeme": "Wipe",
            "handedness": "2H",
            "lexical_affiliate": {"start_word": 4, "end_word": 6},
            "trajectory": "curved",
            "location_1": {
                "height": "chest",
                "distance": "normal",
                "radial": "side",
                "inclination": "normal",
            },
            "location_2": {
                "height": "abdomen",
                "distance": "far",
                "radial": "out",
                "inclination": "out",
            },
            "shoulder_width": 100.0,
            "hand_separation_1": 90.0,
            "hand_separation_2": 120.0,
        },
        {
            "start": 5.6,
            "end": 6.8,
            "lexeme": "RaisedIndexfinger",
            "handedness": "RH",
            "lexical_affiliate": {"start_word": 10, "end_word": 11},
            "trajectory": "straight",
            "location_1": {
                "height": "head",
                "distance": "normal",
                "radial": "front",
                "inclination": "normal",
            },
        },
    ],
    "units": [
        {"start": 0.5, "end": 2.6, "retraction": "at-side"},
        {"start": 5.6, "end": 7.3, "retraction": "in-pockets"},
    ],
}
"""A small AnnotatedCorpus (native JSON): the example file of the corpus uploads."""

TINY_CORPUS_FILE: Final = "tiny-demo.json"

CORPUS_FILE_DESCRIPTION: Final = (
    "The corpus file: ANVIL (`.anvil`), ELAN (`.eaf`) or NOVA's native JSON AnnotatedCorpus "
    "(`.json`; api-schemas/json/annotated-corpus.schema.json). A small example to try: save the "
    "`corpus` value of the JSON example of this operation as `tiny-demo.json` (3 gestures in "
    "7.3 s), or use the shipped corpora in services/nova/src/nova/data/corpora/."
)
"""How the multipart `corpus` part is described, with where to find an example file."""

SPEAKER_EXAMPLES: Final[dict[str, dict[str, Any]]] = {
    "json-corpus": {
        "summary": "Build profile 'tiny-demo' from a small AnnotatedCorpus (409 once it exists)",
        "value": {"speaker": "tiny-demo", "corpus": TINY_CORPUS,
                  "smoothing": {"method": "additive", "alpha": 0.5}},
    },
}  # fmt: skip
"""Examples of `POST /v1/speakers` with a JSON body."""

SPEAKER_UPLOAD_EXAMPLE: Final[dict[str, Any]] = {
    "corpus": TINY_CORPUS_FILE,
    "speaker": "tiny-upload",
    "smoothing": "additive",
    "alpha": 0.5,
}
"""The multipart form of `POST /v1/speakers` (the `corpus` part is the file of that name)."""

RECREATION_EXAMPLES: Final[dict[str, dict[str, Any]]] = {
    "segment": {
        "summary": "Re-create the first g-unit (0.3-2.7 s) of the small corpus in JL's style",
        "value": {"corpus": TINY_CORPUS, "start": 0.3, "end": 2.7, "profile": "jl",
                  "time_origin": "segment"},
    },
}  # fmt: skip
"""Examples of `POST /v1/recreations` with a JSON body."""

RECREATION_UPLOAD_EXAMPLE: Final[dict[str, Any]] = {
    "corpus": TINY_CORPUS_FILE,
    "start": 0.3,
    "end": 2.7,
    "profile": "jl",
    "time_origin": "segment",
}
"""The multipart form of `POST /v1/recreations`."""

TEXT_SCRIPT_EXAMPLE: Final = cup_script_text_form()
"""A short script in the text form of the paper's appendix, as `Accept: text/x-gesture-script`
gives it."""
