"""Every error class of each service's core is mapped (itself or a base) by that service's API.

A DomainError carries no HTTP status; the service's `ProblemMap` gives it one. A core error that
no entry covers would reach clients as the generic 500, so each new error class must be mapped.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType

import pytest

import animator
import nova
from animator.api.problem_map import ANIMATOR_PROBLEMS
from nova.api.problem_map import NOVA_PROBLEMS
from service_common.domain_errors import DomainError
from service_common.problems import ProblemMap

# (package, its problem map, module prefixes not imported here and why, classes that must exist)
SERVICES = [
    pytest.param(
        animator,
        ANIMATOR_PROBLEMS,
        ("animator.preview", "animator.cli"),  # preview needs OSMesa; cli runs on import
        {"SimulationError", "ScriptRealizationError"},
        id="animator",
    ),
    pytest.param(
        nova, NOVA_PROBLEMS, ("nova.cli",), {"CorpusImportError", "RecreationError"}, id="nova"
    ),
]


def domain_error_classes(package: ModuleType, skipped: tuple[str, ...]) -> set[type[DomainError]]:
    """Every DomainError subclass defined in a module of `package`."""
    prefix = package.__name__ + "."
    for module in pkgutil.walk_packages(package.__path__, prefix):
        if not module.name.startswith(skipped):
            importlib.import_module(module.name)
    found: set[type[DomainError]] = set()
    pending = list(DomainError.__subclasses__())
    while pending:
        cls = pending.pop()
        pending.extend(cls.__subclasses__())
        if cls.__module__.startswith(prefix):
            found.add(cls)
    return found


@pytest.mark.parametrize(("package", "problems", "skipped", "expected"), SERVICES)
def test_every_core_error_is_mapped(
    package: ModuleType, problems: ProblemMap, skipped: tuple[str, ...], expected: set[str]
) -> None:
    classes = domain_error_classes(package, skipped)
    assert {cls.__name__ for cls in classes} >= expected
    unmapped = {
        cls.__name__ for cls in classes if not any(base in problems for base in cls.__mro__)
    }
    assert unmapped == set()
