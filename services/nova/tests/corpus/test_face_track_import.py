"""The face track of ANVIL and ELAN files (AnnotatedCorpus 1.1): eyebrow movements with kind,
amplitude, apex and release, and blinks; bad values are refused naming track and element."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from pympi.Elan import Eaf

from gesture_schemas.corpus import AnnotatedCorpus
from nova.corpus.errors import AnnotationValueError, TimeOrderError
from nova.corpus.load import import_corpus

FIXTURES = Path(__file__).parent / "fixtures"
TINY = (FIXTURES / "tiny.anvil").read_text("utf-8")

EYEBROWS = """    <track name="Face.eyebrows" type="primary">
      <el index="0" start="0.80" end="1.60"><attribute name="amplitude">0.5</attribute>
        <attribute name="apex">1.00</attribute><attribute name="release">1.30</attribute></el>
      <el index="1" start="2.00" end="2.90">up<attribute name="amplitude">0.9</attribute></el>
      <el index="2" start="3.10" end="3.50">frown</el>
      <el index="3" start="6.30" end="7.00"><attribute name="amplitude">{amplitude}</attribute>
        <attribute name="apex">{apex}</attribute><attribute name="release">6.70</attribute></el>
    </track>
"""
BLINKS = """    <track name="Face.blinks" type="primary">
      <el index="0" start="0.40" end="0.60" />
      <el index="1" start="3.70" end="3.90" />
    </track>
"""


def _anvil(*tracks: str) -> bytes:
    return TINY.replace("  </body>", "".join(tracks) + "  </body>").encode("utf-8")


def _eyebrows(amplitude: str = "0.7", apex: str = "6.50") -> str:
    return EYEBROWS.format(amplitude=amplitude, apex=apex)


def test_anvil_face_track_is_read_with_every_field() -> None:
    corpus = import_corpus(_anvil(_eyebrows(), BLINKS), file_name="face.anvil")
    assert corpus.schema_version == "1.1"
    face = corpus.face
    assert face is not None
    assert (face.eyebrow_track, face.blink_track) == ("Face.eyebrows", "Face.blinks")
    assert face.eyebrows is not None and face.blinks is not None
    got = [(e.start, e.end, e.kind, e.amplitude, e.apex, e.release) for e in face.eyebrows]
    assert got == [
        (0.8, 1.6, "raise", 0.5, 1.0, 1.3),
        (2.0, 2.9, "raise", 0.9, None, None),  # "up" is an alias of raise
        (3.1, 3.5, "lower", None, None, None),  # "frown" of lower
        (6.3, 7.0, "raise", 0.7, 6.5, 6.7),
    ]
    assert [(b.start, b.end) for b in face.blinks] == [(0.4, 0.6), (3.7, 3.9)]
    # The native JSON form carries it unchanged.
    assert AnnotatedCorpus.model_validate_json(corpus.model_dump_json()) == corpus


def test_without_face_tracks_the_corpus_stays_1_0_byte_for_byte() -> None:
    corpus = import_corpus(TINY.encode("utf-8"), file_name="tiny.anvil")
    assert corpus.face is None and corpus.schema_version == "1.0"
    assert '"face"' not in corpus.model_dump_json()


def test_an_empty_eyebrow_track_is_no_raises_and_no_blink_track_is_none() -> None:
    empty = '    <track name="brows" type="primary">\n    </track>\n'
    face = import_corpus(_anvil(empty), file_name="face.anvil").face
    assert face is not None
    assert face.eyebrows == () and face.blinks is None and face.eyebrow_track == "brows"


def test_elan_face_tiers_with_child_tier_attributes() -> None:
    eaf = Eaf(str(FIXTURES / "tiny.eaf"))
    eaf.add_tier("brows")
    eaf.add_tier("brows-amplitude", ling="symbolic", parent="brows")
    for start, end, value, amplitude in ((800, 1600, "raise", "0.4"), (2000, 2900, "", "0.8")):
        eaf.add_annotation("brows", start, end, value)
        eaf.add_ref_annotation("brows-amplitude", "brows", (start + end) // 2, amplitude)
    eaf.add_tier("blinks")
    eaf.add_annotation("blinks", 400, 600, "")
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "face.eaf"
        eaf.to_file(str(path))
        corpus = import_corpus(path.read_bytes(), file_name="face.eaf")
    face = corpus.face
    assert face is not None and face.eyebrows is not None and face.blinks is not None
    assert [(e.start, e.end, e.kind, e.amplitude) for e in face.eyebrows] == [
        (0.8, 1.6, "raise", 0.4),
        (2.0, 2.9, "raise", 0.8),  # an empty value is a raise
    ]
    assert [(b.start, b.end) for b in face.blinks] == [(0.4, 0.6)]


@pytest.mark.parametrize(
    ("track", "fragment"),
    [
        (_eyebrows(amplitude="1.7"), "amplitude '1.7' is out of range"),
        (_eyebrows(amplitude="high"), "amplitude 'high' is not a number"),
        (_eyebrows(apex="5.00"), "apex '5.00' s lies outside the element"),
        (_eyebrows(apex="6.90"), "release '6.70' s comes before apex '6.90' s"),
        (_eyebrows().replace(">frown<", ">wiggle<"), "unknown kind value 'wiggle'"),
    ],
)
def test_bad_face_values_name_the_track_and_the_element(track: str, fragment: str) -> None:
    with pytest.raises(AnnotationValueError) as caught:
        import_corpus(_anvil(track), file_name="bad.anvil")
    detail = caught.value.detail
    assert fragment in detail
    assert "track 'Face.eyebrows'" in detail
    element = "2" if "wiggle" in fragment else "3"
    assert f"element {element} " in detail
    assert caught.value.extensions["track"] == "Face.eyebrows"
    assert caught.value.extensions["element"] == element


def test_overlapping_blinks_are_a_time_order_error_naming_them() -> None:
    overlapping = BLINKS.replace('start="3.70"', 'start="0.50"')
    with pytest.raises(TimeOrderError, match=r"track 'Face.blinks'.*element 1"):
        import_corpus(_anvil(overlapping), file_name="bad.anvil")
