"""Small random draws used throughout the generator; all take the one seeded Generator."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TypeVar

import numpy as np

from gesture_tools.demo.spec import LogNormal, Normal

_Key = TypeVar("_Key")


def draw_lognormal(rng: np.random.Generator, law: LogNormal) -> float:
    """``median * exp(sigma * N(0, 1))`` bounded to ``[low, high]``."""
    value = law.median * float(np.exp(law.sigma * rng.standard_normal()))
    return min(max(value, law.low), law.high)


def draw_lognormal_array(rng: np.random.Generator, law: LogNormal, size: int) -> np.ndarray:
    """``size`` independent :func:`draw_lognormal` values, shape ``(size,)``."""
    values = law.median * np.exp(law.sigma * rng.standard_normal(size))
    return np.clip(values, law.low, law.high)


def draw_normal(rng: np.random.Generator, law: Normal) -> float:
    """``mean + sd * N(0, 1)``."""
    return law.mean + law.sd * float(rng.standard_normal())


def draw_positive_normal(rng: np.random.Generator, law: Normal, attempts: int = 20) -> float:
    """A draw of ``law`` conditioned on being >= 0 (by rejection; 0.0 if ``law`` is almost
    surely negative)."""
    for _ in range(attempts):
        value = draw_normal(rng, law)
        if value >= 0:
            return value
    return 0.0


def draw_categorical(rng: np.random.Generator, weights: Mapping[_Key, float]) -> _Key:
    """One key of ``weights`` with probability proportional to its weight (keys in the
    mapping's order, so the draw is reproducible)."""
    keys: Sequence[_Key] = list(weights)
    p = np.array([weights[k] for k in keys], dtype=float)
    return keys[int(rng.choice(len(keys), p=p / p.sum()))]


def draw_stroke_count(rng: np.random.Generator, mean_strokes: float) -> int:
    """``1 + Poisson(mean_strokes - 1)``: at least the main stroke, after-strokes on top."""
    return 1 + int(rng.poisson(max(mean_strokes - 1.0, 0.0)))
