"""`timing.spread` for every G2P word of a speech at once (what planning runs per request).

The edges of all words are computed in one numpy pass with the same floating-point operations
as `spread` (`start + (end - start) * fraction`, each rounded as a double, then rounded to
`TIME_DECIMALS` exactly as Python's `round` does), so the phonemes are identical, bit for bit,
to `spread`'s word by word; `tests/phonetics/test_g2p_cache.py` checks it over a text set.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

import numpy as np

from gesture_schemas.phonemes import Phoneme
from nova.phonetics.g2p import Pronunciation
from nova.phonetics.rounding import round_like_python
from nova.phonetics.timing import TIME_DECIMALS
from nova.phonetics.trusted import trusted_phoneme


def spread_words(
    entries: Sequence[Pronunciation], starts_s: Sequence[float], ends_s: Sequence[float]
) -> list[tuple[Phoneme, ...]]:
    """For word i, `timing.spread(entries[i].phones, starts_s[i], ends_s[i])`; W words.

    Args:
        entries: each word's lexicon entry, shape (W,); an entry without phones gives ().
        starts_s, ends_s: the words' measured spans in seconds, shape (W,).
    """
    counts = np.array([len(e.fractions) for e in entries], dtype=np.int64)  # P + 1, or 0
    if not counts.any():
        return [() for _ in entries]
    fractions = np.fromiter(
        (f for e in entries for f in e.fractions), dtype=np.float64, count=int(counts.sum())
    )
    start = np.asarray(starts_s, dtype=np.float64)
    end = np.asarray(ends_s, dtype=np.float64)
    span = end - start
    owner = np.repeat(np.arange(len(entries)), counts)  # word of each edge, shape (E,)
    edges = round_like_python(start[owner] + span[owner] * fractions, TIME_DECIMALS)
    out: list[tuple[Phoneme, ...]] = []
    first = 0
    for entry, count, word_start, word_end in zip(
        entries, counts.tolist(), starts_s, ends_s, strict=True
    ):
        if not count:
            out.append(())
            continue
        word_edges = edges[first : first + count]
        first += count
        word_edges[0], word_edges[-1] = word_start, word_end
        out.append(
            tuple(
                # `a if a > b else b` is `max(b, a)`, as `spread` writes it (even for ±0.0).
                trusted_phoneme(phone.symbol, a, a if a > b else b, phone.stress)
                for phone, (a, b) in zip(entry.phones, pairwise(word_edges), strict=True)
            )
        )
    return out
