"""End to end (§5): every generated script obeys the rules of §5.2 for many seeds."""

from __future__ import annotations

import itertools
import subprocess
import sys

import numpy as np
import pytest

from gesture_schemas.enums import PhaseStructure
from gesture_schemas.script import GestureScript
from gesture_tools.synthetic.lookup_analyzer import LookupAnalyzer
from gesture_tools.synthetic.profile import synthetic_profile
from gesture_tools.synthetic.speech import BENCH_PHRASES, bench_speech
from nova.phonetics import with_phonemes
from nova.pipeline import generate_script
from nova.planner.generate import plan
from nova.planner.lexicon import gesture_lexicon
from nova.planner.options import GenerationOptions
from nova.planner.positions import distances_to
from nova.planner.selection import desired_count, max_non_overlapping
from nova.planner.unit_planning import MIN_AFTER_STROKE_S, retraction_pose
from nova.planner.units import unit_gap_s
from nova.script.assemble import assemble_script

EPS = 1e-9
DENSE = [
    "you and you and all of you",
    "never go now and never attack",
    "all the battle and the death star now",
    "you came here and you will go",
    "not now not here not all",
    "destroy the whole death star and the entire civil war",
]


def check(trace, script: GestureScript, profile, rate_per_min: float | None = None) -> None:
    graph = trace.graph
    lexicon = gesture_lexicon()
    rate = profile.gesture_rate_per_min if rate_per_min is None else rate_per_min
    cap = max_non_overlapping(trace.candidates)
    assert len(trace.selected) == min(desired_count(rate, graph.duration_s), cap)
    planned = [g for unit in trace.units for g in unit.gestures]
    gestures = script.gestures()
    assert len(gestures) == len(planned) == len(trace.selected) - len(trace.dropped)
    for a, b in itertools.pairwise(gestures):
        assert a.end <= b.start + EPS, "gestures overlap"
    for a, b in itertools.pairwise(trace.formed_units):
        assert unit_gap_s(graph, a, b) >= profile.theta_unit
    targets = graph.word_ends_s - 0.12  # §5.2.4: after-strokes end 0.12 s before a word end
    for index, unit in enumerate(script.units):
        assert unit.gestures[0].phase_structure.has_preparation
        if index + 1 < len(script.units):
            gap = script.units[index + 1].start - unit.retraction.start
            assert unit.retraction.pose is retraction_pose(gap, profile.retraction_thresholds)
        for position, (g, p) in enumerate(
            zip(unit.gestures, trace.units[index].gestures, strict=True)
        ):
            prov = g.provenance
            assert g.handshape in lexicon.legal(g.lexeme)
            assert g.lexeme == p.frame.lexeme and g.handedness is p.frame.handedness
            assert prov.source == "generated" and prov.scores is not None
            assert prov.trigger_words == graph.text(p.frame.selected.candidate.tag)
            assert prov.semantic_tag == p.frame.selected.candidate.tag.label
            assert prov.sync_words == graph.text(p.frame.arc) and prov.sample == p.sample.index
            if position == 0:
                assert prov.sample_choice == "random"  # a unit's first gesture is prepared
            else:
                assert prov.sample_choice in ("random", "best-match")
            if prov.sample_choice == "random":
                assert g.phase_structure.has_preparation
            else:
                check_best_match(profile, p, trace.units[index].gestures[position - 1])
            arc_end, arc_start = graph.end_s(p.frame.arc), graph.start_s(p.frame.arc)
            if g.stroke is not None:
                assert prov.stroke_end_offset == pytest.approx(g.stroke.end - arc_end)
                if not p.notes:
                    mean = (
                        profile.delta_t_end[g.lexeme].mean if g.lexeme in profile.delta_t_end else 0
                    )
                    assert g.stroke.end == pytest.approx(arc_end - mean - 0.3, abs=1e-9)
                previous = g.stroke.end
                for end in g.stroke.after_stroke_ends:
                    assert np.isclose(targets, end, atol=1e-12).any()
                    assert end - previous >= MIN_AFTER_STROKE_S - EPS
                    previous = end
            elif not p.notes:
                assert g.hold is not None
                stats = profile.delta_t_start.get(g.lexeme)
                mean = stats.mean if stats is not None else 0.0
                assert g.hold.start == pytest.approx(arc_start - mean - 0.3, abs=1e-9)
            if g.hold is not None and position + 1 < len(unit.gestures):
                assert g.hold.start + g.hold.duration == pytest.approx(
                    unit.gestures[position + 1].start
                )


def check_best_match(profile, planned, previous) -> None:
    """§5.2.4: a gesture that follows G_{i-1} without a preparation takes, of the GestureDB samples
    of its lexeme (and handedness, when there are any), one whose start position is nearest to
    where G_{i-1}'s sample ends; s-gesture samples are preferred."""
    before = previous.sample
    end = before.end_position if before.kind == "s" and before.end_position else None
    end = end or before.start_position
    lexeme = [s for s in profile.gesture_db if s.lexeme == planned.frame.lexeme]
    pool = [s for s in lexeme if s.handedness is planned.frame.handedness] or lexeme
    candidates = [s for s in pool if s.kind == "s"] or pool
    assert planned.sample in candidates
    nearest = distances_to(end, [s.start_position for s in candidates]).min()
    assert distances_to(end, [planned.sample.start_position])[0] == nearest


def speeches(speech_maker):
    yield bench_speech(), LookupAnalyzer(BENCH_PHRASES)
    yield speech_maker(DENSE, word_s=0.25, gap_s=0.02, pause_s=0.3), LookupAnalyzer(BENCH_PHRASES)


@pytest.mark.parametrize("seed", range(25))
def test_generated_scripts_follow_the_rules(seed, profile, speech_maker, analyzer) -> None:
    cases = [
        (bench_speech(), LookupAnalyzer(BENCH_PHRASES), profile),
        (speech_maker(DENSE, word_s=0.25, gap_s=0.02, pause_s=0.3), analyzer, profile),
        (bench_speech(), LookupAnalyzer(BENCH_PHRASES), synthetic_profile()),
    ]
    for speech, lookup, prof in cases:
        trace = plan(speech, prof, lookup, seed=seed)
        check(trace, assemble_script(trace, speaker=prof.speaker), prof)


def test_every_phase_structure_is_reachable(profile, speech_maker, analyzer) -> None:
    seen: set[PhaseStructure] = set()
    dense = speech_maker(DENSE, word_s=0.25, gap_s=0.02, pause_s=0.3)
    # MAP selection is the same for every seed, so sampled selection explores other lexemes.
    sample = GenerationOptions(selection="sample")
    for seed, options in itertools.product(range(30), (GenerationOptions(), sample)):
        for speech, lookup in ((dense, analyzer), (bench_speech(), LookupAnalyzer(BENCH_PHRASES))):
            script = generate_script(speech, profile, lookup, seed=seed, options=options)
            seen |= {g.phase_structure for g in script.gestures()}
    assert seen == set(PhaseStructure)


def test_rate_and_weights_are_per_request_options(profile, speech_maker, analyzer) -> None:
    speech = speech_maker(DENSE, word_s=0.25, gap_s=0.02, pause_s=0.3)
    few = GenerationOptions(gesture_rate_per_min=4.0)
    trace = plan(speech, profile, analyzer, seed=1, options=few)
    check(trace, assemble_script(trace, speaker="fixture"), profile, rate_per_min=4.0)
    assert len(trace.selected) == desired_count(4.0, speech.duration)
    strict = plan(
        speech, profile, analyzer, seed=1, options=GenerationOptions(creation_threshold=0.45)
    )
    assert {c.lexeme for c in strict.candidates} <= {"PointingPerson", "Fist", "Progressive"}
    merged = plan(speech, profile, analyzer, seed=1, options=GenerationOptions(theta_unit_s=100.0))
    assert len(merged.formed_units) == 1
    bigram_only = plan(
        speech,
        profile,
        analyzer,
        seed=1,
        options=GenerationOptions(tag_weight=0.0, bigram_weight=1.0),
    )
    assert all(s.lexeme_score == s.p_lexeme_given_previous for s in bigram_only.selected)


def test_text_without_semantic_tags_gives_a_script_without_units(
    profile, speech_maker, analyzer
) -> None:
    speech = speech_maker(["the cat sat on the mat", "it was a dog"])
    script = generate_script(speech, profile, analyzer, seed=4)
    # The words are echoed, with the G2P phonemes the face was planned on.
    assert script.units == () and script.words == with_phonemes(speech).words
    assert script.duration == speech.duration


def test_sampled_selection_is_valid_and_seeded(profile, speech_maker, analyzer) -> None:
    speech = speech_maker(DENSE, word_s=0.25, gap_s=0.02, pause_s=0.3)
    options = GenerationOptions(selection="sample")
    runs = {}
    for seed in range(8):
        trace = plan(speech, profile, analyzer, seed=seed, options=options)
        check(trace, assemble_script(trace, speaker="fixture"), profile)
        runs[seed] = tuple((s.lexeme, s.arc) for s in trace.selected)
    again = plan(speech, profile, analyzer, seed=3, options=options)
    assert tuple((s.lexeme, s.arc) for s in again.selected) == runs[3]
    assert len(set(runs.values())) > 1


def test_same_request_and_seed_give_the_same_bytes(profile, speech_maker, analyzer) -> None:
    speech = bench_speech()
    lookup = LookupAnalyzer(BENCH_PHRASES)
    first = generate_script(speech, profile, lookup, seed=11).model_dump_json()
    second = generate_script(speech, profile, lookup, seed=11).model_dump_json()
    other = generate_script(speech, profile, lookup, seed=12).model_dump_json()
    assert first == second and first != other


FRESH_PROCESS = """
import sys
from gesture_tools.synthetic.profile import synthetic_profile
from gesture_tools.synthetic.speech import BENCH_PHRASES, bench_speech
from gesture_tools.synthetic.lookup_analyzer import LookupAnalyzer
from nova.pipeline import generate_script
script = generate_script(bench_speech(), synthetic_profile(), LookupAnalyzer(BENCH_PHRASES), seed=7)
sys.stdout.write(script.model_dump_json())
"""


def test_same_bytes_in_fresh_processes() -> None:
    outputs = [
        subprocess.run(
            [sys.executable, "-c", FRESH_PROCESS], capture_output=True, check=True, text=True
        ).stdout
        for _ in range(2)
    ]
    here = generate_script(
        bench_speech(), synthetic_profile(), LookupAnalyzer(BENCH_PHRASES), seed=7
    ).model_dump_json()
    assert outputs[0] == outputs[1] == here
    assert GestureScript.model_validate_json(here).gestures()
