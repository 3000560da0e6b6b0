"""Job items the job tests submit, and the direct request each must equal."""

from __future__ import annotations

from typing import Any

LINES = (
    "Good evening, everybody.",
    "What a show we have for you tonight.",
    "The weather will be sunny, with a little rain at the weekend.",
    "Our next guest needs no introduction.",
    "Stir the sauce slowly until it thickens.",
    "And that is the end of the first half.",
)


def animate_body(text: str, seed: int, mode: str = "kinematic") -> dict[str, Any]:
    return {
        "speaker": "jl" if seed % 2 else "mr",
        "seed": seed,
        "speech": {"format": "text", "language": "en", "document": text},
        "animation": {"mode": mode, "format": "glb", "fps": 30},
    }


def script_body(text: str, seed: int) -> dict[str, Any]:
    return {
        "output": "script",
        "speaker": "jl",
        "seed": seed,
        "speech": {"format": "text", "language": "en", "document": text},
    }


def direct(stack: Any, body: dict[str, Any]) -> bytes:
    """The same request straight to /v1/animate or /v1/scripts: the bytes a job must give."""
    body = dict(body)
    path = "/v1/scripts" if body.pop("output", "clip") == "script" else "/v1/animate"
    response = stack.client.post(path, json=body)
    assert response.status_code == 200, response.text
    content: bytes = response.content
    return content
