"""Fixtures of the exporter tests: demo motions (the validator is in the parent conftest)."""

from __future__ import annotations

import pytest

from animator.motion.sampled import SampledMotion
from gesture_tools.synthetic.motion import demo_motion


@pytest.fixture(scope="session")
def motion() -> SampledMotion:
    """2 s at 30 fps, every joint moving."""
    return demo_motion(2.0, 30, seed=7)
