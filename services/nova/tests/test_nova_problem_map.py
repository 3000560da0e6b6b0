"""NOVA's problem map gives its core errors the statuses clients expect.

That every core error class is mapped at all is checked for both services by
`tests/test_every_core_error_is_mapped.py`.
"""

from __future__ import annotations

from nova.api.problem_map import NOVA_PROBLEMS
from nova.corpus.errors import CorpusFormatError
from nova.profile.errors import ProfileDataError, UnknownSpeakerError
from service_common.problems import UNMAPPED_DOMAIN_ERROR, problem_kind


def test_client_errors_are_4xx_and_data_faults_5xx() -> None:
    assert problem_kind(CorpusFormatError("x"), NOVA_PROBLEMS).status == 400
    assert problem_kind(UnknownSpeakerError("x"), NOVA_PROBLEMS).status == 404
    assert problem_kind(ProfileDataError("x"), NOVA_PROBLEMS).status == 500
    assert problem_kind(ProfileDataError("x"), NOVA_PROBLEMS) != UNMAPPED_DOMAIN_ERROR
