"""Minimum-cost assignment of rows to distinct columns (the Hungarian method).

The shortest-augmenting-path form with dual potentials (Kuhn 1955; Jonker & Volgenant 1987),
one row at a time, with the inner loop over columns vectorized: ``O(n² m)`` arithmetic in ``n``
numpy steps of length ``m``. Used to give every gesture slot a lexeme with exact lexeme counts.
"""

from __future__ import annotations

import numpy as np


def min_cost_assignment(cost: np.ndarray) -> np.ndarray:
    """Columns assigned to the rows of ``cost`` minimizing the total cost.

    Args:
        cost: finite costs, shape ``(n, m)`` with ``n <= m``.

    Returns:
        For each row its column, shape ``(n,)``, all distinct.

    Raises:
        ValueError: more rows than columns, or a non-finite cost.
    """
    n, m = cost.shape
    if n > m:
        raise ValueError(f"cannot assign {n} rows to {m} columns (need rows <= columns)")
    if not np.all(np.isfinite(cost)):
        raise ValueError("costs must be finite; use a large cost for forbidden pairs")
    # 1-based as in the textbook form: column 0 is a virtual column holding the current row.
    u = np.zeros(n + 1)
    v = np.zeros(m + 1)
    row_of = np.zeros(m + 1, dtype=int)
    way = np.zeros(m + 1, dtype=int)
    for i in range(1, n + 1):
        row_of[0] = i
        j0 = 0
        min_v = np.full(m + 1, np.inf)
        used = np.zeros(m + 1, dtype=bool)
        while True:
            used[j0] = True
            i0 = row_of[j0]
            free = ~used[1:]
            reduced = cost[i0 - 1] - u[i0] - v[1:]
            better = free & (reduced < min_v[1:])
            min_v[1:][better] = reduced[better]
            way[1:][better] = j0
            masked = np.where(free, min_v[1:], np.inf)
            j1 = int(np.argmin(masked)) + 1
            delta = masked[j1 - 1]
            u[row_of[used]] += delta
            v[used] -= delta
            min_v[1:][free] -= delta
            j0 = j1
            if row_of[j0] == 0:
                break
        while j0:
            j1 = way[j0]
            row_of[j0] = row_of[j1]
            j0 = j1
    result = np.empty(n, dtype=int)
    for j in range(1, m + 1):
        if row_of[j]:
            result[row_of[j] - 1] = j - 1
    return result
