"""A character built from an uploaded VRM avatar: our model and gesture space on its body.

The avatar's skeleton comes from `avatar_skeleton.fit_skeleton`; everything the paper's §6.2-6.3
parameters say in angles (rest poses, body rotations, gaze directions, radial directions and
swivel angles of the gesture space, joint limits) stays the base character's. What is a length
scales with the body, so "in front of the chest at normal distance" is there on a small and a
tall avatar alike: the Position heights follow the fitted skeleton's own joints (height rules
name joints and fractions along limbs, §6.3.1); the distances of Table III and the body parts'
depths scale with the avatar's height, their widths with its shoulder width; the pelvis drop and
the gaze targets' distance scale with its height.
"""

from __future__ import annotations

from dataclasses import replace
from types import MappingProxyType

import numpy as np

from animator.character.avatar_skeleton import FittedSkeleton
from animator.character.character import BodyPart, Character, HeightRule, Space
from animator.quaternion import FloatArray


def _shoulder_width_m(fitted: FittedSkeleton, character: Character) -> tuple[float, float]:
    def width(positions: FloatArray) -> float:
        sk = fitted.skeleton
        return float(
            np.linalg.norm(
                positions[sk.joint_index("leftUpperArm")]
                - positions[sk.joint_index("rightUpperArm")]
            )
        )

    return width(fitted.skeleton.rest_positions_w), width(character.skeleton.rest_positions_w)


def avatar_character(
    base: Character, fitted: FittedSkeleton, character_id: str, name: str
) -> Character:
    """The base character's parameters on the avatar's body (see the module doc)."""
    s = fitted.height_scale
    avatar_width, base_width = _shoulder_width_m(fitted, base)
    w = avatar_width / base_width
    space = base.space
    scaled_space = Space(
        heights=MappingProxyType(
            {
                h: HeightRule(r.joint, r.toward, r.fraction, r.offset_m * s, r.body_part)
                for h, r in space.heights.items()
            }
        ),
        distance_m=MappingProxyType({k: v * s for k, v in space.distance_m.items()}),
        radial_rad=space.radial_rad,
        swivel_rad=space.swivel_rad,
        body_parts=MappingProxyType(
            {
                k: BodyPart(p.joint, p.half_depth_m * s, p.half_width_m * w)
                for k, p in space.body_parts.items()
            }
        ),
    )
    return replace(
        base,
        id=character_id,
        name=name,
        skeleton=fitted.skeleton,
        pelvis_drop_m=base.pelvis_drop_m * s,
        gaze=replace(base.gaze, distance_m=base.gaze.distance_m * s),
        space=scaled_space,
    )
