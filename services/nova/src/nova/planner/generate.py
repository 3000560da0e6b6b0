"""NOVA generation (§5): TaggedSpeech + GestureProfile -> a GenerationTrace (the plan).

The four stages of §5 on the generation graph of §5.1, then head and body rotations (§5.3):

    graph      = build_graph(speech, analyzer.analyze(words, language))        §5.1
    candidates = create_frames(graph, profile, ...)                             §5.2.1
    selected   = select_gestures(candidates, ...)                               §5.2.2
    specified  = + assign_handedness (Viterbi) + economical_handshapes          §5.2.2
    units      = form_units(specified, graph, θ_unit)                           §5.2.3
    planned    = plan_units(...)                                                §5.2.4
    rotations  = plan_rotations(rule set of the profile, graph, rng)            §5.3
    face       = plan_face(words, accented words, head rotations, style, rng)  §6

With `options.face == "plan"` the words first get their phonemes (`nova.phonetics`: those of
the speech input, else G2P); the face plan (eyebrow raises, blinks) follows the rotations.

Every random choice draws from one `numpy.random.Generator` seeded with `seed`, in this
order: creation (only pooled tag lexemes when sampling), selection and handedness (only when
sampling), unit planning, rotations, face. Writing
the plan out as a GestureScript is `nova.script`'s; `nova.pipeline.generate_script` does both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gesture_schemas.face import FacePlan
from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import RotationEvent
from gesture_schemas.speech import TaggedSpeech
from nova.face import face_rules, face_style, plan_face
from nova.phonetics import with_phonemes
from nova.planner.accents import accented_words
from nova.planner.analysis import Analyzer
from nova.planner.creation import create_frames
from nova.planner.frames import CandidateFrame, SelectedFrame, SpecifiedFrame
from nova.planner.graph import GenerationGraph, build_graph
from nova.planner.handedness import assign_handedness
from nova.planner.handshape import economical_handshapes
from nova.planner.lexicon import GestureLexicon, gesture_lexicon
from nova.planner.options import DEFAULT_OPTIONS, GenerationOptions
from nova.planner.rotation_rules import rule_set
from nova.planner.rotations import plan_rotations
from nova.planner.selection import select_gestures
from nova.planner.tag_lexemes import pooled_tag_lexemes
from nova.planner.unit_planning import DroppedGesture, PlannedUnit, PlanningContext, plan_units
from nova.planner.units import Unit, form_units


@dataclass(frozen=True)
class GenerationTrace:
    """Every stage's output of one generation, for provenance, tests and debugging."""

    seed: int
    speech: TaggedSpeech
    graph: GenerationGraph
    candidates: tuple[CandidateFrame, ...]
    selected: tuple[SelectedFrame, ...]
    specified: tuple[SpecifiedFrame, ...]
    formed_units: tuple[Unit, ...]
    units: tuple[PlannedUnit, ...]
    dropped: tuple[DroppedGesture, ...]
    body_rotations: tuple[RotationEvent, ...]
    head_rotations: tuple[RotationEvent, ...]
    face: FacePlan | None = None


def specify(
    selected: tuple[SelectedFrame, ...],
    profile: GestureProfile,
    lexicon: GestureLexicon,
    options: GenerationOptions,
    rng: np.random.Generator | None = None,
) -> tuple[SpecifiedFrame, ...]:
    """Handedness (Viterbi, or sampled given `rng`) and handshape (economy) (§5.2.2)."""
    lexemes = [frame.lexeme for frame in selected]
    weights = (
        options.handedness_lexeme_weight,
        options.handedness_prior_weight,
        options.handedness_bigram_weight,
    )
    hands = assign_handedness(lexemes, profile, weights, rng, options.handedness_combination)
    shapes = economical_handshapes(lexemes, lexicon)
    return tuple(
        SpecifiedFrame(frame, hand, shape)
        for frame, hand, shape in zip(selected, hands, shapes, strict=True)
    )


def theta_unit_s(profile: GestureProfile, options: GenerationOptions) -> float:
    """θ_unit of §5.2.3 for this request: the option, else the fitted or the paper's value."""
    if options.theta_unit_s is not None:
        return options.theta_unit_s
    if options.theta_unit_source == "fitted" and profile.unit_formation is not None:
        return profile.unit_formation.theta_unit_s
    return profile.theta_unit


def plan(
    speech: TaggedSpeech,
    profile: GestureProfile,
    analyzer: Analyzer,
    *,
    seed: int,
    options: GenerationOptions = DEFAULT_OPTIONS,
) -> GenerationTrace:
    """Run every stage of §5 on `speech` in the style of `profile`.

    Raises:
        AnalysisMismatchError: the analyzer's output does not fit the words.
        ProfileMismatchError: the profile uses lexemes the gesture lexicon lacks.
        UnknownRuleSetError: the profile names an unknown rotation rule set.
        Whatever `analyzer.analyze` raises (an unsupported language, say).
        UnsupportedPhoneticsLanguageError: a face for a language without G2P.
    """
    if options.face == "plan":
        speech = with_phonemes(speech)
    rng = np.random.default_rng(seed)
    lexicon = gesture_lexicon()
    rules = rule_set(profile.rotation_rules) if options.rotations else None
    analysis = analyzer.analyze([word.text for word in speech.words], speech.language)
    graph = build_graph(speech, analysis)
    candidates = create_frames(
        graph,
        profile,
        lexicon,
        threshold=options.creation_threshold,
        focus_copies=options.focus_copies,
        allowed_lexemes=(
            frozenset(lexeme_registry().animated_names()) if options.lexemes == "animated" else None
        ),
        pooled=pooled_tag_lexemes(profile) if options.tag_lexemes == "pooled" else None,
        rng=rng if options.selection == "sample" else None,
    )
    rate = (
        profile.gesture_rate_per_min
        if options.gesture_rate_per_min is None
        else options.gesture_rate_per_min
    )
    selected = select_gestures(
        candidates,
        profile,
        duration_s=speech.duration,
        rate_per_min=rate,
        tag_weight=options.tag_weight,
        bigram_weight=options.bigram_weight,
        mode=options.selection,
        rng=rng,
    )
    specified = specify(
        selected, profile, lexicon, options, rng if options.selection == "sample" else None
    )
    theta = theta_unit_s(profile, options)
    formed = form_units(specified, graph, theta)
    context = PlanningContext(graph=graph, profile=profile, rng=rng)
    units = plan_units(context, formed, options.rest_poses, speech.duration)
    body, head = plan_rotations(rules, graph, rng) if rules is not None else ((), ())
    face = None
    if options.face == "plan":
        face_data = face_rules()
        accented = accented_words(graph, content_words_only=face_data.eyebrows.content_words_only)
        spans_s = (graph.node_times_s[:-1], graph.word_ends_s)
        face = plan_face(
            graph.words, accented, head, face_style(profile), rng, face_data, word_spans_s=spans_s
        )
    return GenerationTrace(
        seed=seed,
        speech=speech,
        graph=graph,
        candidates=candidates,
        selected=selected,
        specified=specified,
        formed_units=formed,
        units=units,
        dropped=tuple(context.dropped),
        body_rotations=body,
        head_rotations=head,
        face=face,
    )
