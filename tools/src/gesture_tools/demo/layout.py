"""Placing the g-units and their gestures on the speech: which slot carries which gesture.

Unit sizes are Table I's, in a seeded random order. Units are laid out left to right:

1. Before unit ``k`` the hands rest for ``min_unit_gap_s + α·g_k`` seconds, ``g_k`` drawn from
   ``unit_gap_s``; the first gesture's anchor must leave room for a preparation and a stroke.
2. Each further gesture takes a slot whose end lies ``s`` seconds after the previous one's,
   ``s`` drawn from ``gesture_spacing_s``; among the slots within ``max_gesture_spacing_s``, one
   is drawn with weight ``w_slot^e · exp(-(Δ/τ)²/2)``, ``Δ`` the miss of the wanted time. A pause
   without a slot in reach ends the attempt and the unit starts again after it.
3. After the last gesture the unit needs time for an after-stroke and the retraction.

The one scale ``α`` of the rests is found by bisection: the largest ``α`` whose layout still
fits all units before the media ends, so the units spread over the whole text as in a real
corpus. Slot weights (:func:`slot_weights`) favour tags in demand by the lexeme counts relative
to their supply, and rhemes over themes (§5.2.1 creates gestures in rhemes).
"""

from __future__ import annotations

import bisect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from gesture_tools.demo.errors import DemoBuildError
from gesture_tools.demo.sampling import draw_lognormal_array
from gesture_tools.demo.slots import AffiliateSlot
from gesture_tools.demo.spec import LayoutModel, PhaseDurations

SPACING_TOLERANCE_S = 0.35
"""τ: how sharply the wanted gesture spacing is followed."""
WEIGHT_EXPONENT = 0.5
"""Slot weights enter the draw as ``w ** WEIGHT_EXPONENT``: demand steers, timing leads."""
FIRST_SLOT_WINDOW_S = 0.6
"""The first gesture of a unit is drawn among the slots this long after the earliest one."""
BISECTION_STEPS = 20
LEAD_MARGIN_S = 0.1
"""Extra room before a unit's first anchor beyond the median preparation and stroke."""
TAIL_MARGIN_S = 0.3
"""Extra room after a unit's last anchor beyond the median after-stroke and retraction."""
WEIGHT_RANGE = (0.2, 5.0)
"""Demand weights are bounded so that no tag is excluded nor dominates."""


@dataclass(frozen=True)
class UnitLayout:
    """Slots per unit and the fit.

    Attributes:
        units: slot indices of each unit's gestures, in time order, shape ``(U, size_u)``.
        gap_scale: the α found by bisection.
    """

    units: tuple[tuple[int, ...], ...]
    gap_scale: float


def slot_weights(
    slots: Sequence[AffiliateSlot],
    lexeme_counts: Mapping[str, int],
    affinity: Mapping[str, Mapping[str, float]],
    theme_weight: float,
) -> np.ndarray:
    """Weight of each slot, shape ``(M,)``: expected demand for its tag over its supply.

    If every lexeme ``l`` spread its ``c_l`` gestures over the slots in proportion to
    ``aff(l, tag) × supply(tag)``, tag ``t`` would receive ``D_t`` gestures; the weight is
    ``D_t / supply(t)`` divided by its mean, bounded to :data:`WEIGHT_RANGE`, times
    ``theme_weight`` for slots outside rhemes.
    """
    supply: dict[str, int] = {}
    for slot in slots:
        supply[slot.tag] = supply.get(slot.tag, 0) + 1
    demand = dict.fromkeys(supply, 0.0)
    for lexeme, count in lexeme_counts.items():
        row = {t: w * supply[t] for t, w in affinity.get(lexeme, {}).items() if t in supply}
        total = sum(row.values())
        for tag, mass in row.items():
            demand[tag] += count * mass / total
    ratio = np.array([demand[s.tag] / supply[s.tag] for s in slots])
    positive = ratio[ratio > 0]
    scale = float(positive.mean()) if positive.size else 1.0
    weights = np.clip(ratio / scale, *WEIGHT_RANGE)
    weights = np.where(ratio > 0, weights, 0.0)
    result: np.ndarray = weights * np.array([1.0 if s.in_rheme else theme_weight for s in slots])
    return result


def layout_units(
    slots: Sequence[AffiliateSlot],
    sizes: Sequence[int],
    weights: np.ndarray,
    layout: LayoutModel,
    phases: PhaseDurations,
    media_duration_s: float,
    rng: np.random.Generator,
) -> UnitLayout:
    """Choose the slots of every unit (module docstring).

    Args:
        slots: candidate slots in time order, shape ``(M,)``.
        sizes: gestures per unit in the order the units appear, shape ``(U,)``.
        weights: slot weights from :func:`slot_weights`, shape ``(M,)``.

    Raises:
        DemoBuildError: even without rests the units do not fit (too few tagged words).
    """
    ends = np.array([s.end_s for s in slots])
    end_words = np.array([s.end_word for s in slots])
    start_words = np.array([s.start_word for s in slots])
    n_units = len(sizes)
    gaps = draw_lognormal_array(rng, layout.unit_gap_s, n_units)
    spacings = [draw_lognormal_array(rng, layout.gesture_spacing_s, size) for size in sizes]
    pass_seed = int(rng.integers(2**62))
    lead_s = phases.preparation_s.median + phases.stroke_s.median + LEAD_MARGIN_S
    tail_s = phases.stroke_s.median + phases.retraction_s.median + TAIL_MARGIN_S
    ends_list = ends.tolist()

    def draw(candidates: np.ndarray, closeness: np.ndarray, pass_rng: np.random.Generator) -> int:
        p = weights[candidates] ** WEIGHT_EXPONENT * closeness
        if p.sum() <= 0:
            return int(candidates[int(np.argmax(closeness))])
        return int(candidates[int(pass_rng.choice(candidates.size, p=p / p.sum()))])

    def place(alpha: float) -> tuple[tuple[int, ...], ...] | None:
        pass_rng = np.random.default_rng(pass_seed)
        units: list[tuple[int, ...]] = []
        cursor = layout.lead_in_s
        for k, size in enumerate(sizes):
            rest = alpha * gaps[k] + (layout.min_unit_gap_s if k else 0.0)
            unit_start = cursor + rest
            while True:
                first = bisect.bisect_left(ends_list, unit_start + lead_s)
                if first >= len(slots):
                    return None
                window = np.arange(
                    first, bisect.bisect_right(ends_list, ends[first] + FIRST_SLOT_WINDOW_S)
                )
                chosen = [draw(window, np.ones(window.size), pass_rng)]
                for j in range(1, size):
                    previous = chosen[-1]
                    lo = bisect.bisect_left(
                        ends_list, ends[previous] + layout.gesture_spacing_s.low
                    )
                    hi = bisect.bisect_right(
                        ends_list, ends[previous] + layout.max_gesture_spacing_s
                    )
                    candidates = np.arange(lo, hi)
                    candidates = candidates[start_words[candidates] >= end_words[previous]]
                    if candidates.size == 0:
                        break
                    want = ends[previous] + spacings[k][j]
                    closeness = np.exp(
                        -0.5 * ((ends[candidates] - want) / SPACING_TOLERANCE_S) ** 2
                    )
                    chosen.append(draw(candidates, closeness, pass_rng))
                if len(chosen) == size:
                    break
                unit_start = float(ends[chosen[-1]])
            units.append(tuple(chosen))
            cursor = float(ends[chosen[-1]]) + tail_s
        if cursor > media_duration_s:
            return None
        return tuple(units)

    best = place(0.0)
    if best is None:
        raise DemoBuildError(
            f"{sum(sizes)} gestures in {n_units} units do not fit on {len(slots)} tagged slots "
            f"in {media_duration_s} s even without rests; use a longer text, more tagged words "
            "or a shorter gesture spacing"
        )
    lo, hi = 0.0, 2.0 * media_duration_s / float(gaps.sum())
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        trial = place(mid)
        if trial is None:
            hi = mid
        else:
            lo, best = mid, trial
    return UnitLayout(best, lo)
