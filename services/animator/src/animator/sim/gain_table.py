"""A character's gain table: tension (kp) and damping (kd) per DOF, and its file.

§6.6: "This yields tables of tension and damping values ... done once per character". The
tables are computed by `python -m gesture_tools.sim.tuning` and ship as
`data/gains/<character>.json`; they are read through the pydantic model `GainTableFile`
(strict, no unknown fields) and checked against the skeleton. The stiffness is the character's
*working tension*: preparations and holds run at it, strokes at the lexicon's level times it,
retractions and rests relaxed below it (`animator.sim.relaxation`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Annotated, Any, Final, Literal

import numpy as np
from pydantic import Field, ValidationError

from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray
from animator.sim.errors import GainTableError
from animator.sim.gain_spec import FileModel, GainSpec, NonNegative, Positive, validation_detail
from animator.sim.mjcf import DofDynamics

TABLE_DIR: Final = "data/gains"
SPEC_NAME: Final = "spec.json"
GainSet = Literal["tuned", "tracking"]
"""Which shipped tables: "tuned" (the default) at the low working tension §6.6 asks for;
"tracking" the earlier stiff tables (arms about twice as fast, ω₀ 24-32 rad/s), which follow
the kinematic curves closely (`data/gains/tracking/`, with the spec that made them)."""
GAIN_SETS: Final = ("tuned", "tracking")
DEFAULT_GAIN_SET: Final[GainSet] = "tuned"


def gain_set_dir(gain_set: GainSet = DEFAULT_GAIN_SET) -> str:
    """The package folder of a gain set's tables."""
    if gain_set not in GAIN_SETS:
        raise GainTableError(f"unknown gain set {gain_set!r}; valid: {', '.join(GAIN_SETS)}")
    return TABLE_DIR if gain_set == "tuned" else f"{TABLE_DIR}/{gain_set}"


LAG_PARTS: Final = ("shoulder", "elbow")
"""The parts whose PD lag sets the dynamic pose lead: they carry the wrist along a stroke."""


class DofGainsFile(FileModel):
    """One DOF's row of a gain table file."""

    dof: str
    part: str
    stiffness_nm: Positive
    damping_nms: NonNegative
    armature_kg_m2: NonNegative
    passive_damping_nms: NonNegative
    effective_inertia_kg_m2: Positive
    damping_ratio: NonNegative
    overshoot_deg: Annotated[float, Field(allow_inf_nan=False)] | None
    tuned: bool


class GainTableFile(FileModel):
    """`data/gains/<character>.json`."""

    comment: str = Field(alias="_comment", default="")
    character: str
    provenance: dict[str, str]
    spec: GainSpec
    dofs: tuple[DofGainsFile, ...]


@dataclass(frozen=True)
class GainTable:
    """Per-DOF gains of one character at its working tension. Arrays (D,), skeleton DOF order."""

    character: str
    dof_names: tuple[str, ...]
    parts: tuple[str, ...]
    stiffness_nm: FloatArray
    """kp = T at the working tension, N·m/rad."""
    damping_nms: FloatArray
    """Actuator kd at the working tension, N·m·s/rad."""
    armature_kg_m2: FloatArray
    passive_damping_nms: FloatArray
    effective_inertia_kg_m2: FloatArray
    damping_ratio: FloatArray
    overshoot_deg: FloatArray
    """Overshoot the tuning measured with these gains (NaN where not tuned)."""
    tuned: tuple[bool, ...]
    spec: GainSpec
    provenance: dict[str, str]

    def dynamics(self) -> list[DofDynamics]:
        """The per-hinge MJCF parameters (working tension)."""
        return [
            DofDynamics(float(a), float(c), float(k), float(d))
            for a, c, k, d in zip(
                self.armature_kg_m2,
                self.passive_damping_nms,
                self.stiffness_nm,
                self.damping_nms,
                strict=True,
            )
        ]

    def tracking_lag_s(self, parts: Sequence[str] = LAG_PARTS, tension_scale: float = 1.0) -> float:
        """Median over the DOFs of `parts` of (k_d + passive damping) / k_p, seconds.

        How far a DOF trails a set point moving at constant speed (the steady state of
        I θ̈ = k_p (θ* − θ) − k_d θ̇ with θ* = v t is θ = θ* − v k_d / k_p), at `tension_scale`
        times the working tension (k_p ∝ s, k_d ∝ √s, so the lag grows as 1/√s);
        `animator.planning.timing_adjust.lag_matched_timing` leads the poses by it.
        """
        mask = np.isin(np.array(self.parts), list(parts))
        if not mask.any():
            raise GainTableError(f"no DOF of parts {list(parts)}; parts: {sorted(set(self.parts))}")
        kd = self.damping_nms * np.sqrt(tension_scale) + self.passive_damping_nms
        lag = kd / (self.stiffness_nm * tension_scale)
        return float(np.median(lag[mask]))

    def to_json(self) -> dict[str, Any]:
        return {
            "_comment": (
                "Tension (kp) and damping (kd) per DOF at the character's working tension, Neff "
                "et al. 2008 §6.6: inertia weighting refined by the overshoot-targeting sampling "
                "procedure. Generated by `" + self.provenance.get("command", "") + "`; do not "
                "edit by hand."
            ),
            "character": self.character,
            "provenance": dict(self.provenance),
            "spec": self.spec.model_dump(mode="json", by_alias=True),
            "dofs": [
                {
                    "dof": name,
                    "part": part,
                    "stiffness_nm": _round(k),
                    "damping_nms": _round(d),
                    "armature_kg_m2": _round(a),
                    "passive_damping_nms": _round(c),
                    "effective_inertia_kg_m2": _round(i),
                    "damping_ratio": _round(z),
                    "overshoot_deg": None if not np.isfinite(o) else _round(o),
                    "tuned": t,
                }
                for name, part, k, d, a, c, i, z, o, t in zip(
                    self.dof_names,
                    self.parts,
                    self.stiffness_nm,
                    self.damping_nms,
                    self.armature_kg_m2,
                    self.passive_damping_nms,
                    self.effective_inertia_kg_m2,
                    self.damping_ratio,
                    self.overshoot_deg,
                    self.tuned,
                    strict=True,
                )
            ],
        }


def _round(x: float) -> float:
    """Six significant digits: reviewable diffs, still reproducible to the tolerance tests use."""
    return float(f"{float(x):.6g}")


def parse_table(text: str, skeleton: Skeleton, where: str) -> GainTable:
    """Validate a gain table file (JSON text) against the skeleton; errors name file and field."""
    try:
        document = GainTableFile.model_validate_json(text)
    except ValidationError as error:
        raise GainTableError(validation_detail(where, error)) from error
    expected = [d.full_name for d in skeleton.dofs]
    names = [e.dof for e in document.dofs]
    if names != expected:
        missing = sorted(set(expected) - set(names))
        extra = sorted(set(names) - set(expected))
        raise GainTableError(
            f"{where}: DOFs do not match the skeleton (missing: {missing or 'none'}, "
            f"unknown: {extra or 'none'}; the order must be the skeleton's)"
        )
    rows = document.dofs

    def column(key: str) -> FloatArray:
        return np.array([float(getattr(e, key)) for e in rows], dtype=np.float64)

    return GainTable(
        character=document.character,
        dof_names=tuple(names),
        parts=tuple(e.part for e in rows),
        stiffness_nm=column("stiffness_nm"),
        damping_nms=column("damping_nms"),
        armature_kg_m2=column("armature_kg_m2"),
        passive_damping_nms=column("passive_damping_nms"),
        effective_inertia_kg_m2=column("effective_inertia_kg_m2"),
        damping_ratio=column("damping_ratio"),
        overshoot_deg=np.array(
            [np.nan if e.overshoot_deg is None else e.overshoot_deg for e in rows]
        ),
        tuned=tuple(e.tuned for e in rows),
        spec=document.spec,
        provenance=dict(document.provenance),
    )


NOT_TABLES: Final = (SPEC_NAME, "working_tension.json")


def shipped_tables(gain_set: GainSet = DEFAULT_GAIN_SET) -> tuple[str, ...]:
    """Characters with a shipped gain table in a gain set."""
    folder = resources.files("animator").joinpath(gain_set_dir(gain_set))
    return tuple(
        sorted(
            p.name.removesuffix(".json")
            for p in folder.iterdir()
            if p.name.endswith(".json") and p.name not in NOT_TABLES
        )
    )


@cache
def _table_text(character: str, gain_set: GainSet) -> str:
    valid = shipped_tables(gain_set)
    if character not in valid:
        raise GainTableError(
            f"no gain table for character {character!r}; tables: {', '.join(valid)} "
            "(compute one with `python -m gesture_tools.sim.tuning --character ID -o FILE`)"
        )
    path = f"{gain_set_dir(gain_set)}/{character}.json"
    return resources.files("animator").joinpath(path).read_text("utf-8")


def load_gain_table(
    character: str, skeleton: Skeleton, gain_set: GainSet = DEFAULT_GAIN_SET
) -> GainTable:
    """The shipped table of a character (in a gain set), validated against its skeleton (file
    read once)."""
    path = f"{gain_set_dir(gain_set)}/{character}.json"
    return parse_table(_table_text(character, gain_set), skeleton, path)
