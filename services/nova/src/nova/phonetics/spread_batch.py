"""`timing.spread`'s phone times for every G2P word of a speech at once (what planning runs).

The edges of all words are computed in one numpy pass with the same floating-point operations
as `spread` (`start + (end - start) * fraction`, each rounded as a double, then rounded to
`TIME_DECIMALS` exactly as Python's `round` does; a phoneme ends at `max(next edge, its own
edge)`), so the times are identical, bit for bit, to `spread`'s word by word;
`tests/phonetics/test_g2p_cache.py` checks it over a text set. The words' fractions and edge
kinds come from their lexicon entries as bytes, joined: no Python work per edge.
`complete.with_phonemes` builds the phonemes from the times (`trusted.trusted_phonemes`).
"""

from __future__ import annotations

from collections.abc import Sequence
from operator import attrgetter
from typing import Final

import numpy as np

from nova.phonetics.g2p import EDGE_FIRST, EDGE_LAST, Pronunciation
from nova.phonetics.rounding import round_array_like_python
from nova.phonetics.timing import TIME_DECIMALS

_fraction_bytes: Final = attrgetter("fraction_bytes")
_edge_kinds: Final = attrgetter("edge_kinds")


def spread_times(
    entries: Sequence[Pronunciation], starts_s: Sequence[float], ends_s: Sequence[float]
) -> tuple[list[float], list[float]]:
    """The start and end times in seconds of the phones of `timing.spread(entries[i].phones,
    starts_s[i], ends_s[i])` for W words, all words' phones in order, shape (P,) each.

    Args:
        entries: each word's lexicon entry, shape (W,); every entry has phones.
        starts_s, ends_s: the words' measured spans in seconds, shape (W,).
    """
    fractions = np.frombuffer(b"".join(map(_fraction_bytes, entries)), dtype=np.float64)  # (E,)
    kinds = np.frombuffer(b"".join(map(_edge_kinds, entries)), dtype=np.uint8)  # (E,)
    is_first = kinds == EDGE_FIRST
    is_last = kinds == EDGE_LAST
    owner = np.cumsum(is_first) - 1  # word of each edge, (E,)
    start = np.array(starts_s, dtype=np.float64)  # (W,)
    end = np.array(ends_s, dtype=np.float64)
    edges = round_array_like_python(start[owner] + (end - start)[owner] * fractions, TIME_DECIMALS)
    # The word's own times at its ends, as `spread` writes them (no rounding there).
    edges[is_first] = start
    edges[is_last] = end
    phone_starts = edges[~is_last]  # (P,)
    phone_ends = edges[~is_first]
    # `max(next, own)` as `spread` writes it: the next edge unless the own one is larger.
    phone_ends = np.where(phone_starts > phone_ends, phone_starts, phone_ends)
    starts_list: list[float] = phone_starts.tolist()
    ends_list: list[float] = phone_ends.tolist()
    return starts_list, ends_list
