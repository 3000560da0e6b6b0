"""The character's working tension, and what a request's `tension` option makes of it (§6.6).

§6.6 wants "relatively low-tension levels that will enable the movement to be enhanced by ...
the benefits of physical simulation". The gain tables hold the tension at which the sampling
procedure was run (the *working tension*, factor 1); a request may scale it: `"low"`,
`"medium"` and `"high"` are the spec's `tension_scale` of the lexicon levels, a number is the
factor itself. The factor scales every DOF but the legs (they hold the body on its welded feet,
balance is not a style). Without the option, each character's default applies
(`data/gains/working_tension.json`, which says why it is per character).
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from typing import Final, Literal

from pydantic import Field, ValidationError

from animator.sim.errors import GainTableError, SimulationError
from animator.sim.gain_spec import FileModel, GainSpec, validation_detail

TensionLevel = Literal["low", "medium", "high"]
TensionOption = TensionLevel | float
"""A request's `tension`: a level or a factor on the working tension."""
TENSION_FACTOR_RANGE: Final = (0.25, 4.0)
"""Factors outside this range either cannot hold the arms up against the lag lead or stiffen
them past what the 5 ms timestep integrates comfortably."""
DEFAULTS_FILE: Final = "data/gains/working_tension.json"


class WorkingTensionFile(FileModel):
    """`data/gains/working_tension.json`."""

    comment: str = Field(alias="_comment", default="")
    characters: dict[str, TensionLevel | float]


@cache
def _defaults() -> WorkingTensionFile:
    text = resources.files("animator").joinpath(DEFAULTS_FILE).read_text("utf-8")
    try:
        return WorkingTensionFile.model_validate_json(text)
    except ValidationError as error:
        raise GainTableError(validation_detail(DEFAULTS_FILE, error)) from error


def default_tension(character_id: str) -> TensionOption:
    """The character's working tension when a request names none ("medium" if unlisted)."""
    return _defaults().characters.get(character_id, "medium")


def tension_factor(option: TensionOption, spec: GainSpec) -> float:
    """The factor on the gain table's tension for a request's `tension`."""
    if isinstance(option, str):
        if option not in spec.tension_scale:
            raise SimulationError(
                f"unknown tension {option!r}; valid: low, medium, high or a number in "
                f"[{TENSION_FACTOR_RANGE[0]:g}, {TENSION_FACTOR_RANGE[1]:g}]"
            )
        return float(spec.tension_scale[option])
    low, high = TENSION_FACTOR_RANGE
    if not low <= float(option) <= high:
        raise SimulationError(f"tension factor {option!r} outside [{low:g}, {high:g}]")
    return float(option)
