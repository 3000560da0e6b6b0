"""A character's simulation assets: its gain table, MJCF and compiled model (built once each)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from animator.character.character import load_character
from animator.character.skeleton import Skeleton
from animator.sim.gain_table import GainTable, load_gain_table
from animator.sim.mjcf import build_mjcf
from animator.sim.model import SimModel, compile_model


@dataclass(frozen=True)
class CharacterSim:
    """What the simulator needs of one character."""

    character_id: str
    model: SimModel
    gains: GainTable


def mjcf_for(character_id: str, skeleton: Skeleton, gains: GainTable) -> str:
    """The MJCF of a character with the gain table's medium-tension actuator gains."""
    return build_mjcf(skeleton, gains.dynamics(), model_name=f"animator-{character_id}")


@cache
def character_sim(character_id: str) -> CharacterSim:
    """The compiled model and gain table of a shipped character.

    Raises `UnknownCharacterError` (a 404 problem listing the valid ids) for unknown ids and
    `GainTableError` when the character has no valid gain table.
    """
    character = load_character(character_id)
    gains = load_gain_table(character_id, character.skeleton)
    xml = mjcf_for(character_id, character.skeleton, gains)
    return CharacterSim(character_id, compile_model(character.skeleton, xml), gains)


def character_mjcf(character_id: str) -> str:
    """The MJCF document served at `GET /v1/characters/{id}/mjcf`."""
    return character_sim(character_id).model.xml
