"""Planted observer inputs for the evaluation's tests: `ScriptFeatures` whose lexemes are
drawn from a known distribution, so that a test knows which speaker an observer should name."""

from __future__ import annotations

import numpy as np

from gesture_tools.evaluation.style_model import ScriptFeatures

PLANTED_LEXEMES = ("Cup", "Beat", "Frame", "Wipe")


def planted_scripts(
    rng: np.random.Generator, count: int, lexeme_p: tuple[float, ...]
) -> list[ScriptFeatures]:
    """`count` scripts of 12 one-handed gestures in units of two, lexemes drawn from `lexeme_p`
    over `PLANTED_LEXEMES`."""
    return [
        ScriptFeatures(
            lexemes=tuple(str(x) for x in rng.choice(PLANTED_LEXEMES, size=12, p=lexeme_p)),
            hands=("RH",) * 12,
            unit_sizes=(2,) * 6,
            duration_s=30.0,
        )
        for _ in range(count)
    ]
