"""Every bad file of the brief is refused with a precise, typed error."""

from __future__ import annotations

from pathlib import Path

import pytest

from nova.api.problem_map import NOVA_PROBLEMS
from nova.corpus.errors import (
    AnnotationValueError,
    CorpusEncodingError,
    CorpusImportError,
    CorpusTooLargeError,
    MalformedXmlError,
    MissingTrackError,
    TimeOrderError,
    UnsafeXmlError,
)
from nova.corpus.limits import ImportLimits
from nova.corpus.load import import_corpus
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, NOVA_PROBLEMS).status


FIXTURES = Path(__file__).parent / "fixtures"


def _import(name: str, **kwargs: object) -> None:
    import_corpus((FIXTURES / name).read_bytes(), file_name=name, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("name", "error", "status", "construct"),
    [
        ("billion_laughs.anvil", UnsafeXmlError, 400, "entity"),
        ("external_entity.anvil", UnsafeXmlError, 400, "external-entity"),
        ("dtd.anvil", UnsafeXmlError, 400, "dtd"),
    ],
)
def test_hostile_xml_is_refused_before_expansion(
    name: str, error: type[CorpusImportError], status: int, construct: str
) -> None:
    with pytest.raises(error) as caught:
        _import(name)
    assert http_status(caught.value) == status
    assert caught.value.extensions["construct"] == construct
    assert "DOCTYPE" in caught.value.detail


def test_hostile_elan_is_refused_too() -> None:
    data = (FIXTURES / "external_entity.anvil").read_bytes()
    with pytest.raises(UnsafeXmlError):
        import_corpus(data, file_name="x.eaf")


def test_truncated_file_names_line_and_column() -> None:
    with pytest.raises(MalformedXmlError) as caught:
        _import("truncated.anvil")
    assert http_status(caught.value) == 400
    assert "line" in caught.value.detail and caught.value.extensions["line"] > 1


def test_wrong_encoding_names_the_offset() -> None:
    data = (FIXTURES / "wrong_encoding.anvil").read_bytes()
    with pytest.raises(CorpusEncodingError) as caught:
        _import("wrong_encoding.anvil")
    offset = caught.value.extensions["offset"]
    assert data[offset] == 0xFC  # the latin-1 "ü" the UTF-8 declaration does not allow
    assert "UTF-8" in caught.value.detail


def test_missing_track_lists_required_found_and_how_to_map() -> None:
    with pytest.raises(MissingTrackError) as caught:
        _import("missing_track.anvil")
    error = caught.value
    assert error.required == ("phrases",)
    assert "Gesture.phase" in error.found and "Gesture.phrase" not in error.found
    assert "Gesture.phrase" in error.detail and "--mapping" in error.detail
    assert http_status(error) == 422


def test_times_out_of_order_names_track_element_and_time() -> None:
    with pytest.raises(TimeOrderError) as caught:
        _import("times_out_of_order.anvil")
    error = caught.value
    assert error.extensions == {"track": "Gesture.phase", "element": "2", "time_s": 0.7}
    assert "0.700 s" in error.detail


def test_unknown_lexeme_names_index_time_and_valid_lexemes() -> None:
    with pytest.raises(AnnotationValueError) as caught:
        _import("unknown_lexeme.anvil")
    error = caught.value
    assert error.extensions["element"] == "1" and error.extensions["time_s"] == 1.6
    assert error.extensions["value"] == "Wipee"
    assert "Wipe" in error.extensions["valid"] and "Cup" in error.detail
    assert "1.600" in error.detail


def test_oversize_file_is_refused_before_parsing() -> None:
    data = (FIXTURES / "tiny.anvil").read_bytes()
    with pytest.raises(CorpusTooLargeError) as caught:
        import_corpus(data, file_name="tiny.anvil", limits=ImportLimits(max_bytes=len(data) - 1))
    assert http_status(caught.value) == 413
    with pytest.raises(CorpusTooLargeError):
        import_corpus(data, file_name="tiny.anvil", limits=ImportLimits(max_elements=10))


def test_missing_attribute_says_which() -> None:
    text = (FIXTURES / "tiny.anvil").read_text("utf-8")
    broken = text.replace('<attribute name="handedness">RH</attribute>', "", 1)
    with pytest.raises(AnnotationValueError) as caught:
        import_corpus(broken.encode(), file_name="t.anvil")
    assert caught.value.extensions["missing"] == ["handedness"]
    assert "lexaffil" in caught.value.detail  # the attributes the element does have
