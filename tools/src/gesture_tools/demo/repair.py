"""Local repair of a unit layout whose slots cannot host the lexeme counts.

:func:`gesture_tools.demo.matching.max_matching` names the slots no lexeme can take and the tags the
bottleneck lexemes accept. One unmatched slot is swapped for an unused slot with a wanted tag,
close in time, inside the same unit, so that the unit keeps its size, its order and its gesture
spacing (no two anchors closer than the spacing's lower bound, none further apart than
``max_gesture_spacing_s``); the first and last slot of a unit move by at most
:data:`EDGE_SHIFT_S`, which keeps the rests between units. Each swap raises the maximum
matching by one.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

from gesture_tools.demo.slots import AffiliateSlot
from gesture_tools.demo.spec import LayoutModel

EDGE_SHIFT_S = 1.0
"""How far the first or last gesture of a unit may move in time by a swap."""


def _near(slots: Sequence[AffiliateSlot], index: int, reach_s: float) -> range:
    """Indices of the slots whose end lies within ``reach_s`` of slot ``index``'s end."""
    centre = slots[index].end_s
    lo = index
    while lo > 0 and centre - slots[lo - 1].end_s <= reach_s:
        lo -= 1
    hi = index
    while hi + 1 < len(slots) and slots[hi + 1].end_s - centre <= reach_s:
        hi += 1
    return range(lo, hi + 1)


def swap_in_slot(
    units: Sequence[Sequence[int]],
    slots: Sequence[AffiliateSlot],
    removable: Collection[int],
    wanted_tags: Collection[str],
    layout: LayoutModel,
) -> tuple[tuple[int, ...], ...] | None:
    """``units`` with one ``removable`` slot replaced by an unused slot whose tag is in
    ``wanted_tags``, or ``None`` if no swap keeps the layout valid. The smallest time shift
    wins (ties: the earlier unit and position)."""
    used = {i for unit in units for i in unit}
    low, high = layout.gesture_spacing_s.low, layout.max_gesture_spacing_s
    best: tuple[float, int, int, int] | None = None
    for u, unit in enumerate(units):
        for position, current in enumerate(unit):
            if current not in removable:
                continue
            previous = slots[unit[position - 1]] if position > 0 else None
            following = slots[unit[position + 1]] if position + 1 < len(unit) else None
            edge = previous is None or following is None
            for candidate_index in _near(slots, current, high):
                candidate = slots[candidate_index]
                if candidate_index in used or candidate.tag not in wanted_tags:
                    continue
                shift = abs(candidate.end_s - slots[current].end_s)
                if edge and shift > EDGE_SHIFT_S:
                    continue
                if previous is not None and not (
                    candidate.start_word >= previous.end_word
                    and low <= candidate.end_s - previous.end_s <= high
                ):
                    continue
                if following is not None and not (
                    following.start_word >= candidate.end_word
                    and low <= following.end_s - candidate.end_s <= high
                ):
                    continue
                key = (shift, u, position, candidate_index)
                if best is None or key < best:
                    best = key
    if best is None:
        return None
    _, u, position, candidate_index = best
    repaired = [tuple(unit) for unit in units]
    unit = list(repaired[u])
    unit[position] = candidate_index
    repaired[u] = tuple(unit)
    return tuple(repaired)
