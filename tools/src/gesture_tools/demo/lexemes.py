"""Giving every gesture its lexeme, with Table II's counts exactly.

Each gesture already has an affiliate slot (a tag). A lexeme ``l`` may take the gesture iff
its affinity to the slot's tag (``lexeme_tags.json``) is positive. Among all assignments that
give every lexeme exactly its authored count, one is drawn by perturb-and-MAP: the cost of a
pair is ``-log aff(l, tag) + G``, ``G`` a Gumbel draw, and the minimum-cost assignment
(:func:`gesture_tools.demo.assignment.min_cost_assignment`, lexemes expanded into one column per
gesture) is taken.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from gesture_tools.demo.assignment import min_cost_assignment
from gesture_tools.demo.errors import DemoBuildError

FORBIDDEN_COST = 1e6
"""Cost of a pair that the tag rules out (any solution using one is infeasible)."""
GUMBEL_SCALE = 0.7
"""Spread of the perturbation: 0 takes the best pairs only, large ignores the affinities."""


class LexemeAssignmentError(DemoBuildError):
    """No assignment meets the counts; ``short`` maps lexemes to how many gestures they lack."""

    def __init__(self, short: Mapping[str, int]) -> None:
        self.short = dict(short)
        super().__init__(f"lexemes without enough fitting slots: {self.short}")


def assign_lexemes(
    slot_tags: Sequence[str],
    lexeme_counts: Mapping[str, int],
    affinity: Mapping[str, Mapping[str, float]],
    rng: np.random.Generator,
) -> tuple[str, ...]:
    """The lexeme of each gesture, shape ``(N,)``.

    Raises:
        LexemeAssignmentError: the slots' tags cannot host the counts.
    """
    columns = [lexeme for lexeme in lexeme_counts for _ in range(lexeme_counts[lexeme])]
    if len(columns) != len(slot_tags):
        raise ValueError(f"{len(slot_tags)} gestures but lexeme counts sum to {len(columns)}")
    lexemes = list(lexeme_counts)
    base = np.full((len(slot_tags), len(lexemes)), FORBIDDEN_COST)
    for j, lexeme in enumerate(lexemes):
        tags = affinity.get(lexeme, {})
        for i, tag in enumerate(slot_tags):
            if tags.get(tag, 0.0) > 0:
                base[i, j] = -np.log(tags[tag])
    column_lexeme = np.array([lexemes.index(c) for c in columns])
    cost = base[:, column_lexeme] + GUMBEL_SCALE * rng.gumbel(size=(len(slot_tags), len(columns)))
    chosen = column_lexeme[min_cost_assignment(cost)]
    infeasible = base[np.arange(len(slot_tags)), chosen] >= FORBIDDEN_COST
    if infeasible.any():
        short: dict[str, int] = {}
        for j in chosen[infeasible]:
            short[lexemes[j]] = short.get(lexemes[j], 0) + 1
        raise LexemeAssignmentError(short)
    return tuple(lexemes[j] for j in chosen)
