"""Every error class of the animator's core is mapped (itself or a base) by the API layer."""

from __future__ import annotations

import importlib
import pkgutil

import animator
from animator.api.problem_map import ANIMATOR_PROBLEMS
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind


def domain_error_classes() -> set[type[DomainError]]:
    """Every DomainError subclass defined in an animator module (preview needs OSMesa: skipped)."""
    for module in pkgutil.walk_packages(animator.__path__, "animator."):
        if module.name.startswith(("animator.preview", "animator.cli")) or "bench" in module.name:
            continue
        importlib.import_module(module.name)
    found: set[type[DomainError]] = set()
    pending = list(DomainError.__subclasses__())
    while pending:
        cls = pending.pop()
        pending.extend(cls.__subclasses__())
        if cls.__module__.startswith("animator."):
            found.add(cls)
    return found


def test_every_core_error_is_mapped() -> None:
    classes = domain_error_classes()
    assert {cls.__name__ for cls in classes} >= {"SimulationError", "ScriptRealizationError"}
    unmapped = {
        cls.__name__
        for cls in classes
        if not any(base in ANIMATOR_PROBLEMS for base in cls.__mro__)
    }
    assert unmapped == set()


def test_script_errors_are_422_and_long_clips_413() -> None:
    from animator.planning.errors import LexemeNotAnimatedError
    from animator.sim.errors import ClipTooLongError

    assert (
        problem_kind(LexemeNotAnimatedError("units[0]", "X", ("Cup",)), ANIMATOR_PROBLEMS).status
        == 422
    )
    assert problem_kind(ClipTooLongError(70.0, 60.0), ANIMATOR_PROBLEMS).status == 413
