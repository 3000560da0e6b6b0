"""Errors of the face planner.

::

    FaceError(ValueError)       root
    └── FaceDataError           the packaged face rules are invalid (a server fault)
"""

from __future__ import annotations


class FaceError(ValueError):
    """Root of the face planner's errors."""


class FaceDataError(FaceError):
    """`nova/data/face/face_rules.json` is missing or invalid."""
