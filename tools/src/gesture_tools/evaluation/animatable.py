"""Whether the animator can realize a script: every lexeme in it is an animated one.

The shared lexeme registry has 39 lexemes of which the animation lexicon models 28 (the paper's
footnote 7: the engine modelled 28; the rest were rare or needed semantic knowledge). NOVA's
profiles still give the other 11 some probability, and the animator refuses a script that uses
one (422). NOVA's default `lexemes: "animated"` creates frames of the 28 only; the paper's
`lexemes: "all"` does not. The timing evaluation, the benchmarks and the end-to-end tests take
only scripts that pass this check, and the evaluation reports how many did not.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable

from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.script import GestureScript


@functools.cache
def animated_lexemes() -> frozenset[str]:
    return frozenset(lexeme_registry().animated_names())


def not_animated(script: GestureScript) -> tuple[str, ...]:
    """The lexemes of `script` the animation lexicon does not model, sorted, no repeats."""
    animated = animated_lexemes()
    return tuple(sorted({g.lexeme for g in script.gestures() if g.lexeme not in animated}))


def is_animatable(script: GestureScript) -> bool:
    return not not_animated(script)


def first_animatable_seeds(
    generate: Callable[[int], GestureScript], count: int, seeds: Iterable[int]
) -> list[int]:
    """The first `count` seeds (in the order of `seeds`) whose `generate(seed)` is animatable."""
    found: list[int] = []
    for seed in seeds:
        if len(found) == count:
            break
        if is_animatable(generate(seed)):
            found.append(seed)
    return found


def animatable_part(script: GestureScript) -> GestureScript | None:
    """`script` without the gestures the animator does not model (a unit left empty goes too);
    None when nothing animatable is left. Timing, positions and retractions are unchanged."""
    animated = animated_lexemes()
    units = []
    for unit in script.units:
        kept = tuple(g for g in unit.gestures if g.lexeme in animated)
        if kept:
            units.append(unit.model_copy(update={"gestures": kept}))
    if not units:
        return None
    return GestureScript.model_validate({**script.model_dump(), "units": units})
