"""Which character an id names: a shipped one (`data/characters`) or an uploaded avatar.

The dependency `get_avatar_store` gives the app's store (built in `create_app`, on
`app.state.avatars`); `find_character` looks an id up in both and raises a 404 problem that
lists the shipped ids and the caller's own avatars (never other keys' uploads); `OwnerDep` is
whom the request acts for (its API key, `service_common.api_keys`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, Request

from animator.character.avatar import Avatar
from animator.character.avatar_store import AvatarStore
from animator.character.character import Character, character_ids, load_character
from service_common.api_keys import request_owner
from service_common.errors import NotFoundError


@dataclass(frozen=True)
class FoundCharacter:
    """A character, and the uploaded avatar it was built from (None for shipped ones)."""

    character: Character
    avatar: Avatar | None


class UnknownCharacterIdError(NotFoundError):
    """No shipped character and no uploaded avatar has this id."""

    def __init__(self, character_id: str, valid: tuple[str, ...]) -> None:
        super().__init__(
            f"Unknown character {character_id!r}; valid characters: {', '.join(valid)} "
            "(your own uploads included; upload an avatar with POST /v1/characters).",
            valid=list(valid),
        )


def get_avatar_store(request: Request) -> AvatarStore:
    store: AvatarStore = request.app.state.avatars
    return store


AvatarStoreDep = Annotated[AvatarStore, Depends(get_avatar_store)]
OwnerDep = Annotated[str, Depends(request_owner)]


def all_character_ids(store: AvatarStore, owner: str | None) -> tuple[str, ...]:
    """Shipped ids first, then `owner`'s uploaded ones (none for None)."""
    return (*character_ids(), *(store.ids(owner) if owner is not None else ()))


def find_character(
    store: AvatarStore, character_id: str, owner: str | None = None
) -> FoundCharacter:
    """The character with this id (blocking: builds an avatar on first use). Any uploaded
    avatar can be used by its id; the 404 lists only the shipped ids and `owner`'s uploads."""
    if character_id in character_ids():
        return FoundCharacter(load_character(character_id), None)
    avatar = store.load(character_id) if store.exists(character_id) else None
    if avatar is None:
        raise UnknownCharacterIdError(character_id, all_character_ids(store, owner))
    return FoundCharacter(avatar.character, avatar)
