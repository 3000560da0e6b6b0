"""`timing.spread` for every G2P word of a speech at once (what planning runs per request).

The edges of all words are computed in one numpy pass with the same floating-point operations
as `spread` (`start + (end - start) * fraction`, each rounded as a double, then rounded to
`TIME_DECIMALS` exactly as Python's `round` does; a phoneme ends at `max(next edge, its own
edge)`), so the phonemes are identical, bit for bit, to `spread`'s word by word;
`tests/phonetics/test_g2p_cache.py` checks it over a text set. The phonemes of all words are
then built in one loop (`trusted.trusted_phonemes`) and cut into words: no Python work per
phoneme beyond building it.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import chain

import numpy as np

from gesture_schemas.phonemes import Phoneme
from nova.phonetics.g2p import Pronunciation
from nova.phonetics.rounding import round_array_like_python
from nova.phonetics.timing import TIME_DECIMALS
from nova.phonetics.trusted import trusted_phonemes


def spread_words(
    entries: Sequence[Pronunciation], starts_s: Sequence[float], ends_s: Sequence[float]
) -> list[tuple[Phoneme, ...]]:
    """For word i, `timing.spread(entries[i].phones, starts_s[i], ends_s[i])`; W words.

    Args:
        entries: each word's lexicon entry, shape (W,); an entry without phones gives ().
        starts_s, ends_s: the words' measured spans in seconds, shape (W,).
    """
    phone_counts = np.array([len(e.symbols) for e in entries], dtype=np.int64)  # (W,)
    n_phones = int(phone_counts.sum())
    if not n_phones:
        return [() for _ in entries]
    edge_counts = np.where(phone_counts > 0, phone_counts + 1, 0)  # (W,)
    n_edges = int(edge_counts.sum())
    fractions = np.fromiter(
        chain.from_iterable(e.fractions for e in entries), dtype=np.float64, count=n_edges
    )  # (E,)
    start = np.asarray(starts_s, dtype=np.float64)
    end = np.asarray(ends_s, dtype=np.float64)
    span = end - start
    owner = np.repeat(np.arange(len(entries)), edge_counts)  # word of each edge, (E,)
    edges = round_array_like_python(start[owner] + span[owner] * fractions, TIME_DECIMALS)
    voiced = edge_counts > 0
    last = np.cumsum(edge_counts)[voiced] - 1  # each word's last edge, (W',)
    first = last - phone_counts[voiced]  # and its first
    # The word's own times at its ends, as `spread` writes them (no rounding there).
    edges[first], edges[last] = start[voiced], end[voiced]
    is_last = np.zeros(n_edges, dtype=bool)
    is_last[last] = True
    is_first = np.zeros(n_edges, dtype=bool)
    is_first[first] = True
    phone_starts = edges[~is_last]  # (P,)
    phone_ends = edges[~is_first]
    # `max(next, own)` as `spread` writes it: the next edge unless the own one is larger.
    phone_ends = np.where(phone_starts > phone_ends, phone_starts, phone_ends)
    phonemes = trusted_phonemes(
        list(chain.from_iterable(e.symbols for e in entries)),
        phone_starts.tolist(),
        phone_ends.tolist(),
        list(chain.from_iterable(e.stresses for e in entries)),
    )
    out: list[tuple[Phoneme, ...]] = []
    offset = 0
    for count in phone_counts.tolist():
        out.append(tuple(phonemes[offset : offset + count]))
        offset += count
    return out
