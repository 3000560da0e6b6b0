"""An uploaded VRM 1.0 avatar turned into a character: read, checked, fitted (pure, no I/O).

`build_avatar(data, character_id, limits)` reads the file (`vrm_document`), its humanoid rest
pose (`vrm_humanoid`), fits our skeleton (`avatar_skeleton`) and builds the character
(`avatar_character`) on the base character `default`. The result keeps the document, so the
avatar's own mesh, skin and materials can be animated (`animator.export.avatar_glb`).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

from animator.character.avatar_character import avatar_character
from animator.character.avatar_skeleton import fit_skeleton
from animator.character.character import Character, load_character
from animator.character.vrm_document import AvatarLimits, VrmDocument, read_vrm
from animator.character.vrm_humanoid import VrmHumanoid, read_humanoid

BASE_CHARACTER = "default"
"""The shipped character whose parameters (§6.2-6.3) an uploaded avatar takes."""


@dataclass(frozen=True)
class Avatar:
    """An uploaded avatar and the character built from it."""

    character: Character
    document: VrmDocument
    humanoid: VrmHumanoid
    present_bones: tuple[str, ...]
    """Our joints the avatar has (written to its .glb and .vrma)."""
    sha256: str
    """Hex digest of the uploaded bytes (the ETag of the stored file)."""
    height_scale: float
    arm_scale: float


def avatar_name(document: VrmDocument, fallback: str) -> str:
    """`VRMC_vrm.meta.name`, or the fallback when the avatar has none."""
    meta = document.vrm.get("meta")
    name = meta.get("name") if isinstance(meta, dict) else None
    return name.strip()[:200] if isinstance(name, str) and name.strip() else fallback


def build_avatar(data: bytes, character_id: str, limits: AvatarLimits) -> Avatar:
    """The avatar of an uploaded .vrm; `AvatarError` (422) when it cannot be used."""
    document = read_vrm(data, limits)
    humanoid = read_humanoid(document)
    base = load_character(BASE_CHARACTER)
    fitted = fit_skeleton(base.skeleton, humanoid)
    character = avatar_character(base, fitted, character_id, avatar_name(document, character_id))
    return Avatar(
        character=character,
        document=document,
        humanoid=humanoid,
        present_bones=fitted.present_bones,
        sha256=hashlib.sha256(data).hexdigest(),
        height_scale=fitted.height_scale,
        arm_scale=fitted.arm_scale,
    )
