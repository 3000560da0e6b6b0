"""Can the chosen slots host the lexeme counts? A maximum b-matching and its bottleneck.

Slots are matched to lexemes whose affinity table accepts the slot's tag, each lexeme ``l`` to
at most ``count_l`` slots. The counts are met iff the maximum matching covers every slot (there
are as many slots as gestures). When it does not, the lexemes reachable from a lexeme with
unmet count along alternating paths (compatible slot → the lexeme that slot is matched to →
...) form the bottleneck: any further slot whose tag one of them accepts raises the matching by
one (König/Hall), and an unmatched slot can be given up without lowering it. This is what
:mod:`gesture_tools.demo.repair` needs to swap slots with guaranteed progress.

Greedy matching (rarest lexeme first), then augmenting paths by breadth-first search.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class SlotMatching:
    """A maximum matching of slots to lexemes.

    Attributes:
        lexeme_of: the matched lexeme of each slot, or ``None``; shape ``(N,)``.
        deficit: lexemes with unmet count → how many slots they lack.
        wanted_tags: tags accepted by the bottleneck lexemes (empty when nothing lacks).
    """

    lexeme_of: tuple[str | None, ...]
    deficit: Mapping[str, int]
    wanted_tags: frozenset[str]


def max_matching(
    slot_tags: Sequence[str],
    lexeme_counts: Mapping[str, int],
    affinity: Mapping[str, Mapping[str, float]],
) -> SlotMatching:
    """A maximum b-matching of ``slot_tags`` to the lexemes (module docstring)."""
    lexemes = list(lexeme_counts)
    slots_of = [[i for i, t in enumerate(slot_tags) if t in affinity[lex]] for lex in lexemes]
    free = [lexeme_counts[lex] for lex in lexemes]
    match: list[int | None] = [None] * len(slot_tags)
    for j in sorted(
        range(len(lexemes)), key=lambda j: len(slots_of[j]) / lexeme_counts[lexemes[j]]
    ):
        for i in slots_of[j]:
            if free[j] == 0:
                break
            if match[i] is None:
                match[i] = j
                free[j] -= 1

    def augment(root: int) -> bool:
        via: dict[int, int] = {}
        came_from: dict[int, int] = {}
        queue = deque([root])
        seen = {root}
        while queue:
            lexeme = queue.popleft()
            for i in slots_of[lexeme]:
                if i in via:
                    continue
                via[i] = lexeme
                owner = match[i]
                if owner is None:
                    slot = i
                    while True:
                        holder = via[slot]
                        match[slot] = holder
                        if holder == root:
                            return True
                        slot = came_from[holder]
                if owner not in seen:
                    seen.add(owner)
                    came_from[owner] = i
                    queue.append(owner)
        return False

    for j in range(len(lexemes)):
        while free[j] > 0 and augment(j):
            free[j] -= 1

    deficit = {lexemes[j]: free[j] for j in range(len(lexemes)) if free[j] > 0}
    reachable = {j for j in range(len(lexemes)) if free[j] > 0}
    queue = deque(reachable)
    while queue:
        j = queue.popleft()
        for i in slots_of[j]:
            owner = match[i]
            if owner is not None and owner not in reachable:
                reachable.add(owner)
                queue.append(owner)
    wanted = (
        frozenset(t for j in reachable for t in affinity[lexemes[j]]) if deficit else frozenset()
    )
    return SlotMatching(tuple(None if m is None else lexemes[m] for m in match), deficit, wanted)
