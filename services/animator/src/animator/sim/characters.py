"""A character's simulation assets: its gain table, MJCF and compiled model (built once each).

Shipped characters are built on first use; a character built from an uploaded avatar is
registered first (`register_avatar`, which the clip route calls), with the default gains."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import cache

from animator.character.character import Character, load_character
from animator.character.skeleton import Skeleton
from animator.sim.gain_table import DEFAULT_GAIN_SET, GainSet, GainTable, load_gain_table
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


_AVATAR_SIMS: dict[str, tuple[Character, CharacterSim]] = {}
"""Simulation assets of characters built from uploaded avatars, by id (`register_avatar`)."""
_AVATAR_LOCK = threading.Lock()


def register_avatar(character: Character, base_id: str = "default") -> CharacterSim:
    """Make `character_sim(character.id)` answer for a character built from an uploaded avatar:
    its fitted skeleton with the base character's gain table (validated against it), compiled.
    Registering the same character again is free; another character under the id replaces it."""
    with _AVATAR_LOCK:
        known = _AVATAR_SIMS.get(character.id)
        if known is not None and known[0] is character:
            return known[1]
    gains = load_gain_table(base_id, character.skeleton)
    xml = mjcf_for(character.id, character.skeleton, gains)
    sim = CharacterSim(character.id, compile_model(character.skeleton, xml), gains)
    with _AVATAR_LOCK:
        _AVATAR_SIMS[character.id] = (character, sim)
    return sim


def character_sim(character_id: str, gain_set: GainSet = DEFAULT_GAIN_SET) -> CharacterSim:
    """The compiled model and gain table (of `gain_set`) of a shipped or registered character
    (a registered avatar has the default set's gains of its base character).

    Raises `UnknownCharacterError` (a 404 problem listing the valid ids) for unknown ids and
    `GainTableError` when the character has no valid gain table.
    """
    with _AVATAR_LOCK:
        registered = _AVATAR_SIMS.get(character_id)
    if registered is not None:
        return registered[1]
    return _shipped_character_sim(character_id, gain_set)


@cache
def _shipped_character_sim(character_id: str, gain_set: GainSet) -> CharacterSim:
    character = load_character(character_id)
    gains = load_gain_table(character_id, character.skeleton, gain_set)
    xml = mjcf_for(character_id, character.skeleton, gains)
    return CharacterSim(character_id, compile_model(character.skeleton, xml), gains)


def character_mjcf(character_id: str) -> str:
    """The MJCF document served at `GET /v1/characters/{id}/mjcf`."""
    return character_sim(character_id).model.xml


def avatar_mjcf(character: Character) -> str:
    """The MuJoCo model of a character built from an uploaded avatar (`register_avatar`): its
    fitted skeleton (lengths, radii, masses scaled to the body), compiled by MuJoCo."""
    return register_avatar(character).model.xml
