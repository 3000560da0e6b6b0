"""The GestureScript of a generation: generator, provenance, seeds, and its text form."""

from __future__ import annotations

import hashlib
import itertools
import json
from importlib.metadata import version

import pytest

from gesture_schemas.script import GestureScript
from gesture_schemas.text_form import parse_text_script, render_text_script
from gesture_tools.synthetic.lookup_analyzer import LookupAnalyzer
from gesture_tools.synthetic.profile import synthetic_profile
from gesture_tools.synthetic.speech import BENCH_PHRASES, bench_speech
from nova.phonetics import with_phonemes
from nova.pipeline import generate_script
from nova.planner.generate import plan
from nova.planner.options import GenerationOptions
from nova.script.assemble import assemble_script
from nova.script.seed import MAX_SEED, canonical_request_json, request_seed

ANALYZER = LookupAnalyzer(BENCH_PHRASES)


def test_generator_names_nova_its_version_and_the_seed(small_profile) -> None:
    script = generate_script(bench_speech(), small_profile, ANALYZER, seed=42)
    assert script.generator.name == "nova"
    assert script.generator.version == version("nova")
    assert script.generator.seed == 42
    assert script.speaker == small_profile.speaker and script.language == "en"
    assert script.words == with_phonemes(bench_speech()).words
    assert script.timing_source == "estimated"


def test_every_gesture_says_why_it_exists(small_profile) -> None:
    speech = bench_speech()
    trace = plan(speech, small_profile, ANALYZER, seed=5)
    script = assemble_script(trace, speaker="fixture")
    planned = [g for unit in trace.units for g in unit.gestures]
    assert script.gestures()
    for gesture, p in zip(script.gestures(), planned, strict=True):
        prov = gesture.provenance
        candidate = p.frame.selected.candidate
        words = speech.words[candidate.tag.start_word : candidate.tag.end_word]
        assert prov.trigger_words == " ".join(w.text for w in words)
        assert (prov.trigger_start, prov.trigger_end) == (words[0].start, words[-1].end)
        assert prov.semantic_tag == candidate.tag.label and prov.sync == candidate.sync
        synced = speech.words[candidate.arc.start_word : candidate.arc.end_word]
        assert prov.sync_words == " ".join(w.text for w in synced)
        assert prov.sample == p.sample.index and prov.sample_choice == p.sample_choice
        if gesture.stroke is not None:
            assert prov.stroke_end_offset == pytest.approx(gesture.stroke.end - synced[-1].end)
        scores = prov.scores
        assert scores is not None
        assert scores.lexeme_given_tag == candidate.p_lexeme_given_tag
        assert scores.lexeme_score == pytest.approx(
            0.6 * scores.lexeme_given_tag + 0.4 * scores.lexeme_given_previous
        )
        assert scores.handedness_score == pytest.approx(
            0.5 * scores.handedness_given_lexeme
            + 0.2 * scores.handedness_prior
            + 0.3 * scores.handedness_given_previous
        )


def test_seed_of_a_request_without_one_is_a_stable_hash(small_profile) -> None:
    speech = bench_speech()
    options = GenerationOptions()
    seed = request_seed("jl", speech, options)
    assert 0 <= seed <= MAX_SEED
    assert seed == request_seed("jl", bench_speech(), GenerationOptions())
    document = json.loads(canonical_request_json("jl", speech, options))
    assert document == {
        "speaker": "jl",
        "speech": speech.model_dump(mode="json"),
        "options": options.model_dump(mode="json"),
    }
    digest = hashlib.sha256(canonical_request_json("jl", speech, options)).digest()
    assert seed == int.from_bytes(digest[:8], "big") & MAX_SEED
    others = {
        request_seed("mr", speech, options),
        request_seed("jl", speech, GenerationOptions(selection="sample")),
        request_seed("jl", speech.model_copy(update={"language": "de"}), options),
    }
    assert seed not in others and len(others) == 3


@pytest.mark.parametrize(
    ("seed", "selection", "profile_kind"),
    list(itertools.product(range(6), ("map", "sample"), ("fixture", "synthetic"))),
)
def test_generated_scripts_survive_the_text_form(
    seed, selection, profile_kind, small_profile
) -> None:
    profile = small_profile if profile_kind == "fixture" else synthetic_profile()
    options = GenerationOptions(selection=selection)
    script = generate_script(bench_speech(), profile, ANALYZER, seed=seed, options=options)
    text = render_text_script(script)
    again = parse_text_script(text)
    assert again == script
    assert again.model_dump_json() == script.model_dump_json()
    assert GestureScript.model_validate_json(again.model_dump_json()) == script
