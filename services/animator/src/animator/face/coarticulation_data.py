"""The authored data of the coarticulation model (`data/face/coarticulation.json`), validated.

Cohen & Massaro 1993 (cited by the paper's §6): every segment has a target per articulatory
parameter and a dominance function alpha * exp(-theta * |tau|^c) with its own magnitude, an
anticipatory and a carryover rate, and an exponent. Dominance parameters are given per segment
class (with per-parameter overrides); targets per phoneme symbol (IPA).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from functools import cache
from importlib import resources
from typing import Self

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, model_validator

from animator.quaternion import FloatArray

DATA_FILE = "data/face/coarticulation.json"
REST_CLASS = "rest"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Dominance(_Strict):
    """D(tau) = alpha * exp(-theta * |tau|^c); theta = anticipatory before the centre."""

    alpha: float = Field(gt=0, description="Magnitude at the segment centre.")
    theta_anticipatory_per_s: float = Field(gt=0, description="Rate before the centre, 1/s^c.")
    theta_carryover_per_s: float = Field(gt=0, description="Rate after the centre, 1/s^c.")
    c: float = Field(gt=0, le=4, description="Exponent of |tau| (1 in Cohen & Massaro's examples).")


class SegmentClass(_Strict):
    default: Dominance
    overrides: dict[str, Dominance] = Field(default_factory=dict)

    @model_validator(mode="before")
    @classmethod
    def _split(cls, data: object) -> object:
        # In the file a class is {"default": {...}, "<parameter>": {...}, ...}.
        if isinstance(data, dict) and "overrides" not in data:
            rest = {k: v for k, v in data.items() if k != "default"}
            return {"default": data.get("default"), "overrides": rest}
        return data


class SegmentEntry(_Strict):
    segment_class: str = Field(alias="class")
    targets: dict[str, float]


class CoarticulationData(_Strict):
    comment: list[str] = Field(alias="_comment")
    parameters: tuple[str, ...] = Field(min_length=1)
    rest: dict[str, float]
    min_pause_s: float = Field(gt=0, description="Shorter gaps between phonemes are bridged.")
    rest_segment_max_s: float = Field(gt=0, description="Pauses are tiled with rest segments.")
    window_segments: int = Field(ge=2, description="Segments each side a frame is mixed from.")
    classes: dict[str, SegmentClass]
    segments: dict[str, SegmentEntry]

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        names = set(self.parameters)
        if REST_CLASS not in self.classes:
            raise ValueError(f"{DATA_FILE}: classes needs a {REST_CLASS!r} class for pauses")
        problems = []
        for where, targets in [("rest", self.rest)] + [
            (f"segments[{s}]", e.targets) for s, e in self.segments.items()
        ]:
            if set(targets) != names:
                problems.append(f"{where}: targets must name exactly {sorted(names)}")
            if any(not 0.0 <= v <= 1.0 for v in targets.values()):
                problems.append(f"{where}: targets must lie in [0, 1]")
        for symbol, entry in self.segments.items():
            if entry.segment_class not in self.classes:
                problems.append(
                    f"segments[{symbol}]: unknown class {entry.segment_class!r}; "
                    f"classes: {sorted(self.classes)}"
                )
        for name, klass in self.classes.items():
            unknown = set(klass.overrides) - names
            if unknown:
                problems.append(f"classes[{name}]: unknown parameters {sorted(unknown)}")
        if problems:
            raise ValueError(f"{DATA_FILE}: " + "; ".join(problems))
        return self

    def dominance(self, segment_class: str, parameter: str) -> Dominance:
        klass = self.classes[segment_class]
        return klass.overrides.get(parameter, klass.default)


class CoarticulationTables:
    """The data as arrays: row 0 is the rest segment, then one row per symbol.

    targets (S+1, P); alpha, theta_ant, theta_car, exponent (S+1, P).
    """

    def __init__(self, data: CoarticulationData) -> None:
        self.data = data
        self.parameters = data.parameters
        symbols = tuple(data.segments)
        self.symbols = symbols
        self.row_of_symbol = {s: i + 1 for i, s in enumerate(symbols)}
        classes = [REST_CLASS] + [data.segments[s].segment_class for s in symbols]
        self.class_of_row = tuple(classes)
        targets = [[data.rest[p] for p in data.parameters]]
        targets += [[data.segments[s].targets[p] for p in data.parameters] for s in symbols]
        self.targets: FloatArray = np.asarray(targets, dtype=np.float64)
        doms = [[data.dominance(k, p) for p in data.parameters] for k in classes]
        self.alpha: FloatArray = np.array([[d.alpha for d in row] for row in doms])
        self.theta_ant: FloatArray = np.array(
            [[d.theta_anticipatory_per_s for d in row] for row in doms]
        )
        self.theta_car: FloatArray = np.array(
            [[d.theta_carryover_per_s for d in row] for row in doms]
        )
        self.exponent: FloatArray = np.array([[d.c for d in row] for row in doms])
        self.packed: FloatArray = np.concatenate(
            (np.log(self.alpha), self.theta_ant, self.theta_car, self.exponent, self.targets),
            axis=1,
        )
        """(S+1, 5P): log alpha, theta_ant, theta_car, c, target side by side (one gather)."""
        self.exponents_1_or_2 = bool(np.all((self.exponent == 1.0) | (self.exponent == 2.0)))

        # For the windowed mix (`articulator_tracks`): float32, parameter-major (P, rows), so
        # that `np.take(..., axis=1)` with (slots, frames) rows fills a (P, slots, frames) block.
        def rows32(*blocks: FloatArray) -> NDArray[np.float32]:
            return np.ascontiguousarray(np.concatenate(blocks).T, dtype=np.float32)

        self.log_alpha_t32 = rows32(np.log(self.alpha))
        """(P, S+1) log alpha."""
        self.theta_t32 = rows32(self.theta_car, self.theta_ant)
        """(P, 2(S+1)): theta_car at column row, theta_ant at column S+1 + row."""
        self.c_minus_1_t32 = rows32(self.exponent - 1.0)
        """(P, S+1) the exponent c - 1 (0 or 1 when `exponents_1_or_2`)."""
        self.target_t32 = rows32(self.targets)
        """(P, S+1) the targets."""

    def row(self, symbol: str) -> int:
        """Table row of an IPA symbol (KeyError naming the known symbols)."""
        try:
            return self.row_of_symbol[symbol]
        except KeyError:
            raise KeyError(
                f"phoneme {symbol!r} has no articulatory targets; known: {' '.join(self.symbols)}"
            ) from None

    def rows(self, symbols: Sequence[str]) -> NDArray[np.int64]:
        """(N,) table rows of N IPA symbols (KeyError naming the first unknown one and the
        known symbols)."""
        row_of_symbol = self.row_of_symbol
        try:
            return np.array([row_of_symbol[s] for s in symbols], dtype=np.int64)
        except KeyError as error:
            self.row(error.args[0])  # raises the named KeyError
            raise


@cache
def coarticulation_tables() -> CoarticulationTables:
    """The shipped tables (read and validated once per process)."""
    text = resources.files("animator").joinpath(DATA_FILE).read_text("utf-8")
    return CoarticulationTables(CoarticulationData.model_validate(json.loads(text)))
