"""`GET /v1/phonemes`: the contract's phoneme inventory, and which languages have G2P/espeak-ng.

The inventory (`gesture_schemas/data/phonemes.json`) is what a word's `phonemes[].symbol` may
be; each symbol has its articulatory class, so a client's lip-sync can key its shapes on it.
"""

from __future__ import annotations

from fastapi import APIRouter
from pydantic import BaseModel, ConfigDict, Field

from gesture_schemas.phonemes import PhonemeInventory, phoneme_inventory
from nova.phonetics import supported_languages


class PhonemesDocument(BaseModel):
    model_config = ConfigDict(frozen=True)

    inventory: PhonemeInventory = Field(description="Symbols, classes, aliases.")
    g2p_languages: tuple[str, ...] = Field(
        description="Languages with G2P and an espeak-ng voice (the 'espeak' speech format)."
    )


router = APIRouter(prefix="/v1", tags=["speech"])


@router.get("/phonemes", summary="The phoneme inventory of contract 1.1 and the G2P languages")
def get_phonemes() -> PhonemesDocument:
    """Every IPA symbol a word's phonemes may use, with its class, and the G2P languages."""
    return PhonemesDocument(inventory=phoneme_inventory(), g2p_languages=supported_languages())
