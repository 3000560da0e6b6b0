"""The animator's problem map gives its core errors the statuses clients expect.

That every core error class is mapped at all is checked for both services by
`tests/test_every_core_error_is_mapped.py`.
"""

from __future__ import annotations

from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.planning.errors import LexemeNotAnimatedError
from animator.sim.errors import ClipTooLongError
from service_common.problems import problem_kind


def test_script_errors_are_422_and_long_clips_413() -> None:
    assert (
        problem_kind(LexemeNotAnimatedError("units[0]", "X", ("Cup",)), ANIMATOR_PROBLEMS).status
        == 422
    )
    assert problem_kind(ClipTooLongError(70.0, 60.0), ANIMATOR_PROBLEMS).status == 413
