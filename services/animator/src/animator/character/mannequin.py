"""Our mannequin body on any fitted skeleton (for previews of an uploaded avatar's clips).

The shipped skeleton gets the cached `body_mesh()`; a skeleton fitted to an uploaded avatar
(`animator.character.avatar_skeleton`) gets the same parts built on its own proportions from
`data/body_mesh.json` (about 0.2 s), so a png or mp4 of its clip shows its proportions. An
avatar without a neck, chest or shoulders (folded to zero length) has no mannequin: 422.
"""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

from animator.character.mesh import BodyMesh, BodyMeshError, body_mesh, build_body_mesh
from animator.character.skeleton import Skeleton, load_skeleton
from gesture_schemas import FieldError
from service_common.domain_errors import DomainError


class NoMannequinError(DomainError):
    """The mannequin cannot be built on this skeleton (an avatar without some bones)."""

    title = "No Preview For This Avatar"


def body_mesh_for(skeleton: Skeleton) -> BodyMesh:
    """The mannequin skinned to `skeleton` (its rest pose is the bind pose)."""
    if skeleton is load_skeleton():
        return body_mesh()
    text = resources.files("animator").joinpath("data/body_mesh.json").read_text("utf-8")
    try:
        # a zero-length part divides by zero before the builder names it: that is the error
        with np.errstate(invalid="ignore", divide="ignore"):
            return build_body_mesh(skeleton, json.loads(text))
    except BodyMeshError as error:
        raise NoMannequinError(
            "png and mp4 previews draw our mannequin on the avatar's proportions, which needs "
            "a neck, chest and shoulder bones of non-zero length; this avatar lacks one "
            f"({error}). Its .glb, .vrma, .bvh and .json clips work.",
            errors=[FieldError(pointer="/format", detail="use glb, vrma, bvh or json")],
        ) from None
