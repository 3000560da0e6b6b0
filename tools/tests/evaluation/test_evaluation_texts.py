"""The evaluation texts: novel (in no corpus), 60-150 words, the stored speech reproducible."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import pytest

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_tools.evaluation.texts import (
    MAX_WORDS,
    MIN_WORDS,
    load_texts,
    speech_file_bytes,
    speech_from_text,
)

REPO = Path(__file__).resolve().parents[3]
TEXTS = REPO / "tests" / "data" / "evaluation" / "texts"
SPEECH = REPO / "tests" / "data" / "evaluation" / "speech"
TEXTS_B = REPO / "tests" / "data" / "evaluation" / "texts-b"
SPEECH_B = REPO / "tests" / "data" / "evaluation" / "speech-b"
SETS = [(TEXTS, SPEECH), (TEXTS_B, SPEECH_B)]
DOMAINS_B = {"travel-guide", "garden-advice", "town-meeting"}
DOMAINS = {"product-announcement", "weather-report", "cooking-instructions",
           "sports-commentary", "short-lecture", "customer-support"}  # fmt: skip
SHARED_RUN = 6
"""Six consecutive words in common would be a borrowed phrase, not chance."""


def _words(text: str) -> list[str]:
    return re.findall(r"[^\W_]+(?:['’-][^\W_]+)*", text.lower())


def _runs(words: list[str], n: int) -> set[tuple[str, ...]]:
    return {tuple(words[i : i + n]) for i in range(len(words) - n + 1)}


def _corpus_texts() -> dict[str, list[str]]:
    """Words of every packaged corpus and demo text (what the shipped profiles are built on)."""
    directories = (
        resources.files("nova").joinpath("data/corpora"),
        resources.files("gesture_tools.demo").joinpath("data/texts"),
    )
    found = {}
    for directory in directories:
        assert directory.is_dir(), directory
        for entry in directory.iterdir():
            if entry.name.endswith(".json"):
                corpus = AnnotatedCorpus.model_validate_json(entry.read_bytes())
                found[entry.name] = [w.text.lower() for w in corpus.words]
            elif entry.name.endswith(".txt"):
                found[entry.name] = _words(entry.read_text("utf-8"))
    return found


def test_every_domain_in_english_and_german() -> None:
    names = {path.stem for path in TEXTS.glob("*.txt")}
    assert names == {f"{d}.{lang}" for d in DOMAINS for lang in ("en", "de")}


def test_set_b_is_frozen_apart_from_set_a() -> None:
    """Set B: its own domains in both languages, a frozen note, no phrase of set A."""
    names = {path.stem for path in TEXTS_B.glob("*.txt")}
    assert names == {f"{d}.{lang}" for d in DOMAINS_B for lang in ("en", "de")}
    assert not DOMAINS_B & DOMAINS
    assert "frozen" in (TEXTS_B / "FROZEN.md").read_text("utf-8").lower()
    set_a = set().union(
        *(_runs(_words(p.read_text("utf-8")), SHARED_RUN) for p in TEXTS.glob("*.txt"))
    )
    for path in TEXTS_B.glob("*.txt"):
        assert not _runs(_words(path.read_text("utf-8")), SHARED_RUN) & set_a, path.name


@pytest.mark.parametrize(("texts_dir", "speech_dir"), SETS, ids=["A", "B"])
def test_no_text_shares_a_phrase_with_a_corpus(texts_dir: Path, speech_dir: Path) -> None:
    corpora = _corpus_texts()
    assert corpora, "no packaged corpus found to compare with"
    for path in sorted(texts_dir.glob("*.txt")):
        ours = _runs(_words(path.read_text("utf-8")), SHARED_RUN)
        for name, words in corpora.items():
            shared = ours & _runs(words, SHARED_RUN)
            assert not shared, f"{path.name} shares {sorted(shared)[:3]} with {name}"


@pytest.mark.parametrize(("texts_dir", "speech_dir"), SETS, ids=["A", "B"])
def test_the_stored_speech_is_what_the_plain_text_input_makes(
    texts_dir: Path, speech_dir: Path
) -> None:
    texts = {t.name: t for t in load_texts(speech_dir)}
    assert texts.keys() == {path.stem for path in texts_dir.glob("*.txt")}
    for path in sorted(texts_dir.glob("*.txt")):
        language = path.stem.rsplit(".", 1)[1]
        speech = speech_from_text(path.read_text("utf-8"), language)
        stored = speech_dir / f"{path.stem}.json"
        assert stored.read_bytes() == speech_file_bytes(speech), (
            f"{stored} is stale: run `uv run python -m gesture_tools.evaluation --write-speech`"
        )
        text = texts[path.stem]
        assert MIN_WORDS <= text.word_count <= MAX_WORDS
        assert len(_words(path.read_text("utf-8"))) == pytest.approx(text.word_count, abs=3)
        assert text.speech.timing_source == "estimated" and len(text.speech.utterances) >= 5
