"""Handshapes as finger joint angles (paper §5.2.2 handshapes; §6.6 relaxed hands).

Authored in `data/hands.json` for the left hand; the right hand uses the same values on its
mirrored DOFs. Every contract `Handshape` must have an entry; the loader checks the angles
against the skeleton's limits.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Literal

import numpy as np
from pydantic import ConfigDict, Field

from animator.character.character import CharacterDataError
from animator.character.skeleton import Skeleton, load_skeleton
from animator.quaternion import FloatArray
from gesture_schemas.enums import Handshape
from service_common.authored_data import AuthoredModel, parse_authored

FINGER_JOINTS: tuple[str, ...] = ("Thumb", "Index", "Middle", "Ring", "Little")
HANDS_FILE = "data/hands.json"


@dataclass(frozen=True)
class HandTable:
    """Finger angles of every handshape plus the relaxed hand."""

    dof_names: tuple[str, ...]
    """The 21 finger DOFs of one hand, without the side prefix, in skeleton order."""
    relaxed_rad: FloatArray
    """(21,) the relaxed hand."""
    shapes_rad: Mapping[str, FloatArray]
    """Handshape value (e.g. 'open-rlx') -> (21,) angles."""

    def angles(self, handshape: Handshape | str) -> FloatArray:
        """(21,) finger angles of a handshape; KeyError lists the known ones."""
        key = str(handshape.value if isinstance(handshape, Handshape) else handshape)
        try:
            return self.shapes_rad[key]
        except KeyError:
            raise KeyError(
                f"hand table has no handshape {key!r}; known: {', '.join(self.shapes_rad)}"
            ) from None

    def has(self, handshape: Handshape | str) -> bool:
        key = str(handshape.value if isinstance(handshape, Handshape) else handshape)
        return key in self.shapes_rad

    left_indices: tuple[int, ...]
    """Skeleton DOF indices of the left hand's finger DOFs (dof_names order)."""
    right_indices: tuple[int, ...]

    def dof_indices(self, side: Literal["left", "right"]) -> tuple[int, ...]:
        return self.left_indices if side == "left" else self.right_indices


def finger_dof_names(skeleton: Skeleton) -> tuple[str, ...]:
    """The left hand's finger DOFs without the side prefix, in skeleton order."""
    return tuple(
        d.full_name[len("left") :]
        for d in skeleton.dofs
        if d.joint.startswith("left") and any(f in d.joint for f in FINGER_JOINTS)
    )


def _angles(
    skeleton: Skeleton, names: tuple[str, ...], entry: Mapping[str, float], where: str
) -> FloatArray:
    unknown = sorted(set(entry) - set(names))
    if unknown:
        raise CharacterDataError(
            f"{HANDS_FILE}: {where} has unknown finger DOFs {unknown}; finger DOFs: "
            f"{', '.join(names)}"
        )
    out = np.zeros(len(names))
    for i, name in enumerate(names):
        value = float(np.radians(entry.get(name, 0.0)))
        dof = skeleton.dofs[skeleton.dof_index("left" + name)]
        if not dof.lower_rad - 1e-9 <= value <= dof.upper_rad + 1e-9:
            raise CharacterDataError(
                f"{HANDS_FILE}: {where}.{name} = {np.degrees(value):.1f}° is outside "
                f"[{np.degrees(dof.lower_rad):.0f}, {np.degrees(dof.upper_rad):.0f}]°"
            )
        out[i] = value
    out.setflags(write=False)
    return out


class HandTableFile(AuthoredModel):
    """`data/hands.json`: finger DOF (no side prefix) -> angle in degrees, per handshape."""

    model_config = ConfigDict(populate_by_name=True)

    comment: str | None = Field(default=None, alias="_comment")
    relaxed_deg: dict[str, float]
    handshapes_deg: dict[Handshape, dict[str, float]]


def _hand_data_error(file: str, field_name: str, problem: str) -> CharacterDataError:
    return CharacterDataError(f"{file}: {field_name}: {problem}")


def parse_hand_table(text: str, skeleton: Skeleton, where: str = HANDS_FILE) -> HandTable:
    """The hand table authored in `text`, for the finger DOFs of `skeleton`.

    Raises:
        CharacterDataError: a wrong type, an unknown key (a handshape the contract lacks) or a
            missing field, named with the file; an unknown finger DOF; an angle out of range.
    """
    document = parse_authored(HandTableFile, text, where, _hand_data_error)
    names = finger_dof_names(skeleton)
    shapes = {
        shape.value: _angles(skeleton, names, angles, f"handshapes_deg[{shape.value}]")
        for shape, angles in document.handshapes_deg.items()
    }
    return HandTable(
        names,
        _angles(skeleton, names, document.relaxed_deg, "relaxed_deg"),
        MappingProxyType(shapes),
        tuple(skeleton.dof_index("left" + n) for n in names),
        tuple(skeleton.dof_index("right" + n) for n in names),
    )


@cache
def load_hand_table() -> HandTable:
    """The shipped hand table (parsed and validated once per process)."""
    text = resources.files("animator").joinpath(HANDS_FILE).read_text("utf-8")
    return parse_hand_table(text, load_skeleton())
