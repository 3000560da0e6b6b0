"""Random mutations and truncations of the fixtures: only CorpusImportError escapes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from nova.api.problem_map import NOVA_PROBLEMS
from nova.corpus.errors import CorpusImportError
from nova.corpus.load import import_corpus
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, NOVA_PROBLEMS).status


FIXTURES = Path(__file__).parent / "fixtures"
SNIPPETS = [
    b"<", b">", b"</el>", b'"', b"&", b"&amp;", b"\x00", b"\xff\xfe", b"<!--", b"]]>",
    b'start="-1"', b'end="nan"', b'index="x"', b"<el>", b"<track>", b"\xc3", b"9" * 40,
    b'ref="99"', b"<!DOCTYPE a>", b'TIME_VALUE="-5"', b"ANNOTATION_REF", b"{", b"[", b"}",
]  # fmt: skip


def _mutate(data: bytes, rng: np.random.Generator) -> bytes:
    buffer = bytearray(data)
    for _ in range(int(rng.integers(1, 6))):
        choice = int(rng.integers(0, 5))
        position = int(rng.integers(0, max(len(buffer), 1)))
        if choice == 0:  # truncate
            del buffer[position:]
        elif choice == 1:  # delete a stretch
            del buffer[position : position + int(rng.integers(1, 200))]
        elif choice == 2:  # flip bytes
            for k in range(int(rng.integers(1, 8))):
                if position + k < len(buffer):
                    buffer[position + k] = int(rng.integers(0, 256))
        elif choice == 3:  # insert a syntax snippet
            snippet = SNIPPETS[int(rng.integers(0, len(SNIPPETS)))]
            buffer[position:position] = snippet
        else:  # duplicate a stretch
            stretch = buffer[position : position + int(rng.integers(1, 300))]
            buffer[position:position] = stretch
    return bytes(buffer)


@pytest.mark.parametrize(
    ("name", "seed"),
    [("tiny.anvil", 1), ("tiny_utf16le_bom.anvil", 2), ("tiny.eaf", 3), ("tiny.anvil", 4)],
)
def test_mutated_files_raise_only_import_errors(name: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    original = (FIXTURES / name).read_bytes()
    outcomes = {"ok": 0, "refused": 0}
    for _ in range(120):
        data = _mutate(original, rng)
        try:
            import_corpus(data, file_name=name)
            outcomes["ok"] += 1
        except CorpusImportError as error:
            assert error.detail and 400 <= http_status(error) < 500
            outcomes["refused"] += 1
    assert outcomes["refused"] > 0


def test_mutated_native_json_raises_only_import_errors() -> None:
    corpus = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
    original = corpus.model_dump_json().encode()
    rng = np.random.default_rng(5)
    for _ in range(150):
        data = _mutate(original, rng)
        try:
            import_corpus(data, file_name="c.json")
        except CorpusImportError as error:
            assert error.detail


@pytest.mark.parametrize("cut", [0, 1, 2, 10, 100, 1000, 3000])
def test_every_truncation_of_the_elan_file_is_refused_cleanly(cut: int) -> None:
    data = (FIXTURES / "tiny.eaf").read_bytes()[:cut]
    with pytest.raises(CorpusImportError):
        import_corpus(data, file_name="tiny.eaf")


_VALUES = ["", "x", "-1", "1e309", "nan", "0", "3", "99999", "2H", "both", "Cup", "Wipee",
           "stroke", "hold", "a1", "ts1", "Words.words:99", "1-0", "12.5-1.0s", "belly",
           "Gesture.phase", " ", "None", "1.5", "0.0000001"]  # fmt: skip


def _mutate_tree(data: bytes, rng: np.random.Generator) -> bytes:
    """Well-formed mutations: attribute values, element text, deletions, reorderings."""
    import xml.etree.ElementTree as ET  # the test builds its inputs with the stdlib parser

    root = ET.fromstring(data)
    nodes = list(root.iter())
    for _ in range(int(rng.integers(1, 5))):
        node = nodes[int(rng.integers(0, len(nodes)))]
        choice = int(rng.integers(0, 5))
        if choice == 0 and node.attrib:
            key = sorted(node.attrib)[int(rng.integers(0, len(node.attrib)))]
            node.set(key, _VALUES[int(rng.integers(0, len(_VALUES)))])
        elif choice == 1 and node.attrib:
            key = sorted(node.attrib)[int(rng.integers(0, len(node.attrib)))]
            del node.attrib[key]
        elif choice == 2:
            node.text = _VALUES[int(rng.integers(0, len(_VALUES)))]
        elif choice == 3 and len(node):
            node.remove(node[int(rng.integers(0, len(node)))])
        elif len(node) > 1:
            children = list(node)
            order = rng.permutation(len(children))
            for child in children:
                node.remove(child)
            for k in order:
                node.append(children[int(k)])
    out: bytes = ET.tostring(root, encoding="utf-8")
    return out


@pytest.mark.parametrize(("name", "seed"), [("tiny.anvil", 11), ("tiny.eaf", 12)])
def test_well_formed_mutations_raise_only_import_errors(name: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    original = (FIXTURES / name).read_bytes()
    refused: set[str] = set()
    for _ in range(300):
        data = _mutate_tree(original, rng)
        try:
            import_corpus(data, file_name=name)
        except CorpusImportError as error:
            assert error.detail
            refused.add(type(error).__name__)
    # the mutations reach past the XML parser into structure and value checks
    assert {"AnnotationValueError", "CorpusStructureError"} <= refused
