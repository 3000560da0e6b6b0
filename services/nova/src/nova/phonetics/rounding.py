"""Python's `round(x, ndigits)` for a whole array at once, bit for bit.

`round(x, n)` is correctly rounded: the double nearest to the decimal that rounds the exact
binary value of x half-to-even to n places. `rint(x * 10**n) / 10**n` gives the same double
whenever the product `x * 10**n` (itself rounded to a double) rounds to the same integer k as
the exact product, because k / 10**n is then one correctly rounded division of two exact
doubles. The two can differ only where the exact product lies within a rounding error of a
half-integer, or where k is too large to be exact; those few elements (and non-finite ones)
are rounded by Python itself.
"""

from __future__ import annotations

from typing import Final

import numpy as np
import numpy.typing as npt

EXACT_INTEGER_LIMIT: Final = 2.0**52
"""Above this, the scaled value's integer part is no longer exact in a double."""
TIE_MARGIN_ULPS: Final = 4.0
"""How near (in units in the last place of the scaled value) a half-integer counts as a tie."""


def round_array_like_python(
    values: npt.NDArray[np.float64], ndigits: int
) -> npt.NDArray[np.float64]:
    """`round(float(x), ndigits)` of every element, vectorized; values shape (N,).

    Returns:
        A new float64 array of shape (N,), each element equal (bit for bit) to Python's `round`.
    """
    scale = 10.0**ndigits
    scaled = values * scale
    rounded = np.rint(scaled) / scale
    distance_to_half = np.abs(scaled - np.floor(scaled) - 0.5)
    doubtful = ~np.isfinite(scaled) | (np.abs(scaled) >= EXACT_INTEGER_LIMIT)
    doubtful |= distance_to_half <= TIE_MARGIN_ULPS * np.spacing(np.abs(scaled))
    for i in np.flatnonzero(doubtful).tolist():
        rounded[i] = round(float(values[i]), ndigits)
    return rounded


def round_like_python(values: npt.NDArray[np.float64], ndigits: int) -> list[float]:
    """`[round(float(x), ndigits) for x in values]`, vectorized; values shape (N,).

    Returns:
        A list of N Python floats, each equal (bit for bit) to Python's `round`.
    """
    out: list[float] = round_array_like_python(values, ndigits).tolist()
    return out
