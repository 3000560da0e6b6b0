"""Properties of the generator's parts, each against an independent check (brute force, a
second computation, or the definition)."""

from __future__ import annotations

import itertools
import json
from collections import Counter

import numpy as np
import pytest

from gesture_schemas.enums import Handedness, InformationKind, MonologueLabel, RestPose
from gesture_tools.demo.assignment import min_cost_assignment
from gesture_tools.demo.data_files import (
    demo_data_directory,
    load_demo_spec,
    load_language_models,
)
from gesture_tools.demo.errors import DemoBuildError, DemoTextError
from gesture_tools.demo.handedness import (
    empirical_transitions,
    sample_handedness,
    transition_matrix,
)
from gesture_tools.demo.information_structure import information_structure
from gesture_tools.demo.layout import layout_units
from gesture_tools.demo.matching import max_matching
from gesture_tools.demo.phases import PlannedGesture, time_units
from gesture_tools.demo.repair import swap_in_slot
from gesture_tools.demo.retraction import rule_pose
from gesture_tools.demo.slots import AffiliateSlot
from gesture_tools.demo.spec import HANDEDNESS_ORDER, DemoSpec
from gesture_tools.demo.texts import parse_monologue
from gesture_tools.demo.timing import syllable_count, time_words


def test_min_cost_assignment_matches_brute_force() -> None:
    rng = np.random.default_rng(7)
    for _ in range(30):
        n, m = int(rng.integers(1, 5)), int(rng.integers(4, 7))
        cost = rng.normal(size=(n, m))
        columns = min_cost_assignment(cost)
        assert len(set(columns.tolist())) == n
        best = min(
            sum(cost[i, c] for i, c in enumerate(p)) for p in itertools.permutations(range(m), n)
        )
        assert cost[np.arange(n), columns].sum() == pytest.approx(best)


def _brute_force_matching(
    tags: list[str], counts: dict[str, int], affinity: dict[str, dict[str, float]]
) -> int:
    best = 0
    lexemes = list(counts)
    for choice in itertools.product([None, *lexemes], repeat=len(tags)):
        used = Counter(c for c in choice if c is not None)
        if any(used[lex] > counts[lex] for lex in used):
            continue
        if all(c is None or t in affinity[c] for t, c in zip(tags, choice, strict=True)):
            best = max(best, sum(used.values()))
    return best


def test_max_matching_is_maximum_and_its_wanted_tags_help() -> None:
    rng = np.random.default_rng(3)
    tag_names = ["A", "B", "C", "D"]
    affinity = {"X": {"A": 1.0, "B": 1.0}, "Y": {"B": 1.0}, "Z": {"C": 1.0, "D": 1.0}}
    for _ in range(40):
        tags = [tag_names[int(i)] for i in rng.integers(0, 4, size=5)]
        split = rng.multinomial(5, [1 / 3] * 3)
        counts = {lex: int(c) for lex, c in zip(affinity, split, strict=True) if c}
        result = max_matching(tags, counts, affinity)
        matched = sum(lex is not None for lex in result.lexeme_of)
        assert matched == _brute_force_matching(tags, counts, affinity)
        assert sum(result.deficit.values()) == len(tags) - matched
        for tag, lex in zip(tags, result.lexeme_of, strict=True):
            assert lex is None or tag in affinity[lex]
        if result.deficit:
            # Swapping an unmatched slot for one with a wanted tag raises the matching by one.
            k = result.lexeme_of.index(None)
            tag = sorted(result.wanted_tags)[0]
            swapped = [*tags[:k], tag, *tags[k + 1 :]]
            again = max_matching(swapped, counts, affinity)
            assert sum(lex is not None for lex in again.lexeme_of) == matched + 1


def _slot(i: int, tag: str, end_s: float) -> AffiliateSlot:
    return AffiliateSlot(tag, i, i + 1, end_s - 0.3, end_s, True)


def test_swap_keeps_unit_sizes_order_and_spacing() -> None:
    spec = load_demo_spec().speaker("jl-demo")
    slots = [_slot(i, "WANTED" if i % 3 == 1 else "OTHER", 0.5 * i + 1.0) for i in range(40)]
    units = ((0, 3, 6), (12, 15, 18, 21))
    repaired = swap_in_slot(units, slots, {3, 15}, {"WANTED"}, spec.layout)
    assert repaired is not None
    assert [len(u) for u in repaired] == [3, 4]
    changed = [
        (a, b)
        for u, v in zip(units, repaired, strict=True)
        for a, b in zip(u, v, strict=True)
        if a != b
    ]
    assert len(changed) == 1 and changed[0][0] in {3, 15} and slots[changed[0][1]].tag == "WANTED"
    low, high = spec.layout.gesture_spacing_s.low, spec.layout.max_gesture_spacing_s
    for unit in repaired:
        gaps = np.diff([slots[i].end_s for i in unit])
        assert np.all(gaps >= low) and np.all(gaps <= high)
    assert swap_in_slot(units, slots, {3}, {"MISSING"}, spec.layout) is None


def test_layout_has_the_requested_sizes_and_spacing() -> None:
    spec = load_demo_spec().speaker("mr-demo")
    slots = [_slot(i, "T", 0.6 * i + 1.0) for i in range(500)]
    sizes = [3, 1, 7, 2]
    layout = layout_units(
        slots, sizes, np.ones(len(slots)), spec.layout, spec.phases, 300.0, np.random.default_rng(1)
    )
    assert [len(u) for u in layout.units] == sizes
    flat = [i for u in layout.units for i in u]
    assert flat == sorted(flat) and len(set(flat)) == len(flat)
    for unit in layout.units:
        gaps = np.diff([slots[i].end_s for i in unit])
        assert np.all(gaps >= spec.layout.gesture_spacing_s.low)
        assert np.all(gaps <= spec.layout.max_gesture_spacing_s)
    # The rests were scaled up until the units reach towards the end of the media.
    assert slots[flat[-1]].end_s > 150.0


def test_handedness_chain_follows_the_matrix_and_the_lexemes() -> None:
    spec = load_demo_spec().speaker("jl-demo")
    free = {h: 1.0 for h in HANDEDNESS_ORDER}
    tendency = {"Free": free, "HandClap": {Handedness.BOTH: 1.0}}
    rng = np.random.default_rng(11)
    lexemes = ["HandClap" if rng.random() < 0.1 else "Free" for _ in range(600)]
    hands = sample_handedness(lexemes, spec.handedness, tendency, rng)
    assert all(
        h is Handedness.BOTH for h, lex in zip(hands, lexemes, strict=True) if lex == "HandClap"
    )
    deviation = np.abs(empirical_transitions(hands) - transition_matrix(spec.handedness))
    assert deviation.max() < 0.05


def test_empirical_transitions_counts_pairs() -> None:
    hands = [Handedness.RH, Handedness.RH, Handedness.LH, Handedness.RH, Handedness.BOTH]
    matrix = empirical_transitions(hands)
    rh, lh, both = (
        HANDEDNESS_ORDER.index(h) for h in (Handedness.RH, Handedness.LH, Handedness.BOTH)
    )
    # From RH the sequence goes once each to RH, LH and 2H.
    assert matrix[rh].tolist() == pytest.approx([1 / 3, 1 / 3, 1 / 3])
    assert matrix[lh, rh] == 1.0 and matrix[both].sum() == 0.0


SAMPLE = """# comment
[opening] Did you see *this*? The airlines say they will bring back free meals on all flights.
[punchline] Not happier, just longer.

[other] Thank you, thank you very much, you are a wonderful crowd tonight!
"""


def test_parse_labels_emphasis_and_clauses() -> None:
    text = parse_monologue(SAMPLE, "sample.txt")
    words = text.word_texts()
    assert words[:4] == ("Did", "you", "see", "this")
    assert [w.emphasized for w in text.words[:4]] == [False, False, False, True]
    assert [s.label for s in text.segments] == [
        MonologueLabel.JOKE_OPENING,
        MonologueLabel.PUNCHLINE,
        MonologueLabel.OTHER,
    ]
    spans = [" ".join(words[u.start_word : u.end_word]) for u in text.utterances]
    assert spans[:3] == [
        "Did you see this",
        "The airlines say they will bring back free meals on all flights",
        "Not happier just longer",
    ]
    # The comma after "very much" is a clause break (>= 4 words on both sides); after
    # "Thank you" it is not (2 words).
    assert spans[3:] == ["Thank you thank you very much", "you are a wonderful crowd tonight"]
    assert [w.block_end for w in text.words].count(True) == 2
    assert sum(u.end_word - u.start_word for u in text.utterances) == len(words)


@pytest.mark.parametrize(
    ("source", "message"),
    [
        ("[joke] Hello there.", "unknown label"),
        ("[other] An *open emphasis.", "not closed"),
        ("# only a comment", "no words"),
        ("[other] Labelled.\n\nUnlabelled line.", "some segments"),
    ],
)
def test_parse_errors_name_the_problem(source: str, message: str) -> None:
    with pytest.raises(DemoTextError, match=message):
        parse_monologue(source, "bad.txt")


def test_syllable_counts() -> None:
    en, de = load_language_models().get("en"), load_language_models().get("de")
    assert [syllable_count(w, en) for w in ("cat", "make", "table", "president", "I")] == [
        1,
        1,
        2,
        3,
        1,
    ]
    assert [syllable_count(w, de) for w in ("Bücher", "Lieber", "Kraniche", "und")] == [2, 2, 3, 1]


def test_word_timing_fits_the_duration_in_order() -> None:
    spec = load_demo_spec().speaker("jl-demo")
    text = parse_monologue(SAMPLE, "sample.txt")
    model = load_language_models().get("en")
    timed = time_words(text, model, spec.timing, 20.0, np.random.default_rng(5))
    starts = np.array([w.start for w in timed.words])
    ends = np.array([w.end for w in timed.words])
    assert np.all(ends > starts) and np.all(starts[1:] >= ends[:-1])
    assert ends[-1] == pytest.approx(20.0 - spec.timing.tail_s, abs=1e-3)
    assert starts[0] == pytest.approx(model.lead_s)
    # Longer words take longer, on average, at one scale.
    syllables = np.array(timed.syllables)
    assert (ends - starts)[syllables >= 3].mean() > (ends - starts)[syllables == 1].mean()
    again = time_words(text, model, spec.timing, 20.0, np.random.default_rng(5))
    assert again == timed


def test_information_structure_rules() -> None:
    text = parse_monologue(SAMPLE, "sample.txt")
    spans = information_structure(text, load_language_models().get("en"))
    words = text.word_texts()

    def of(kind: InformationKind, utterance: int) -> list[str]:
        u = text.utterances[utterance]
        return [
            " ".join(words[s.start_word : s.end_word])
            for s in spans
            if s.kind is kind and u.start_word <= s.start_word < u.end_word
        ]

    assert of(InformationKind.THEME, 0) == []  # a question starting with its verb
    assert of(InformationKind.FOCUS, 0) == ["this"]  # the emphasized word
    assert of(InformationKind.THEME, 1) == ["The airlines"]
    assert of(InformationKind.RHEME, 1) == ["say they will bring back free meals on all flights"]
    assert of(InformationKind.FOCUS, 1) == ["flights"]  # the last content word


def _plan(n_units: int, size: int, rng: np.random.Generator) -> list[list[PlannedGesture]]:
    units, t = [], 2.0
    for _ in range(n_units):
        unit = []
        for _ in range(size):
            t += float(rng.uniform(0.9, 2.5))
            hold = bool(rng.random() < 0.15)
            unit.append(PlannedGesture(hold, 1 if hold else int(rng.integers(1, 4)), t - 0.4, t))
        units.append(unit)
        t += 4.0
    return units


@pytest.mark.parametrize("target", [70, 80, 92])
def test_phase_count_is_met_exactly(target: int) -> None:
    spec = load_demo_spec().speaker("jl-demo")
    custom = spec.model_copy(update={"table_v": spec.table_v.model_copy(update={"phases": target})})
    rng = np.random.default_rng(target)
    plan = _plan(8, 4, rng)
    timed = time_units(plan, custom, 200.0, rng)
    count = sum(g.phase_count for u in timed for g in u.gestures) + len(timed)
    assert count == target
    for unit in timed:
        assert unit.gestures[0].preparation is not None
        assert unit.retraction[1] > unit.retraction[0]
        ends = [unit.gestures[0].start]
        for g in unit.gestures:
            assert g.start >= ends[-1] - 1e-9 and g.end > g.start
            ends.append(g.end)


def test_unreachable_phase_count_is_an_error() -> None:
    spec = load_demo_spec().speaker("jl-demo")
    custom = spec.model_copy(update={"table_v": spec.table_v.model_copy(update={"phases": 200})})
    rng = np.random.default_rng(1)
    with pytest.raises(DemoBuildError, match="phase count"):
        time_units(_plan(8, 4, rng), custom, 200.0, rng)


def test_retraction_rule_of_section_5_2_4() -> None:
    rule = load_demo_spec().speaker("jl-demo").retraction
    assert rule_pose(rule.clasped_below_s / 2, rule) is RestPose.CLASPED
    assert rule_pose((rule.clasped_below_s + rule.in_pockets_above_s) / 2, rule) is RestPose.AT_SIDE
    assert rule_pose(rule.in_pockets_above_s * 2, rule) is RestPose.IN_POCKETS


def test_spec_rejects_counts_that_contradict_table_ii() -> None:
    raw = json.loads(demo_data_directory().joinpath("speakers.json").read_text("utf-8"))
    raw.pop("_comment")
    counts = raw["speakers"][0]["lexeme_counts"]
    counts["Cup"] -= 1
    counts["Beat"] += 1
    with pytest.raises(ValueError, match="Table II"):
        DemoSpec.model_validate(raw)
    counts["Cup"] += 1
    counts["Beat"] -= 1
    raw["speakers"][0]["unit_sizes"]["1"] += 1
    with pytest.raises(ValueError, match="units"):
        DemoSpec.model_validate(raw)
