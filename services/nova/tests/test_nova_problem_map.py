"""Every error class of NOVA's core is mapped (itself or a base) by the API layer."""

from __future__ import annotations

import importlib
import pkgutil

import nova
from nova.api.problem_map import NOVA_PROBLEMS
from service_common.domain_errors import DomainError
from service_common.problems import UNMAPPED_DOMAIN_ERROR, problem_kind


def domain_error_classes() -> set[type[DomainError]]:
    """Every DomainError subclass defined in a nova module."""
    for module in pkgutil.walk_packages(nova.__path__, "nova."):
        if module.name.startswith(("nova.demo", "nova.evaluation", "nova.cli")):
            continue
        importlib.import_module(module.name)
    found: set[type[DomainError]] = set()
    pending = list(DomainError.__subclasses__())
    while pending:
        cls = pending.pop()
        pending.extend(cls.__subclasses__())
        if cls.__module__.startswith("nova."):
            found.add(cls)
    return found


def test_every_core_error_is_mapped() -> None:
    classes = domain_error_classes()
    assert {cls.__name__ for cls in classes} >= {"CorpusImportError", "RecreationError"}
    unmapped = {
        cls.__name__ for cls in classes if not any(base in NOVA_PROBLEMS for base in cls.__mro__)
    }
    assert unmapped == set()


def test_client_errors_are_4xx_and_data_faults_5xx() -> None:
    from nova.corpus.errors import CorpusFormatError
    from nova.profile.errors import ProfileDataError, UnknownSpeakerError

    assert problem_kind(CorpusFormatError("x"), NOVA_PROBLEMS).status == 400
    assert problem_kind(UnknownSpeakerError("x"), NOVA_PROBLEMS).status == 404
    assert problem_kind(ProfileDataError("x"), NOVA_PROBLEMS).status == 500
    assert problem_kind(ProfileDataError("x"), NOVA_PROBLEMS) != UNMAPPED_DOMAIN_ERROR
