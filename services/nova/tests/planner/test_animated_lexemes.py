"""By default NOVA creates gestures only for lexemes the animator models; 'all' is the paper's."""

from __future__ import annotations

import pytest

from gesture_schemas.lexemes import lexeme_registry
from gesture_tools.synthetic.speech import bench_speech
from nova.pipeline import generate_script
from nova.planner.options import GenerationOptions
from nova.profile.shipped import shipped_profiles
from nova.speech import SpeechAnalyzer

ANIMATED = frozenset(lexeme_registry().animated_names())
SEEDS = range(12)


def _lexemes(speaker: str, options: GenerationOptions) -> set[str]:
    profile = shipped_profiles()[speaker]
    speech = bench_speech()
    analyzer = SpeechAnalyzer.load()
    found: set[str] = set()
    for seed in SEEDS:
        script = generate_script(speech, profile, analyzer, seed=seed, options=options)
        found |= {g.lexeme for g in script.gestures()}
    return found


@pytest.mark.parametrize("speaker", ["jl", "mr"])
def test_default_scripts_use_only_animated_lexemes(speaker: str) -> None:
    lexemes = _lexemes(speaker, GenerationOptions(selection="sample"))
    assert lexemes, "the speech should trigger gestures"
    assert lexemes <= ANIMATED


def test_the_papers_creation_over_all_lexemes_stays_available() -> None:
    # the demo jl profile gives the non-animated lexemes some weight (about 8% of its gestures)
    lexemes = _lexemes("jl", GenerationOptions(selection="sample", lexemes="all"))
    assert lexemes - ANIMATED
