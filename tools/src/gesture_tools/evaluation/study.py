"""§7.1's study with an automatic observer: learn from held-out material, judge novel text.

For every demo speaker the annotated corpus is split (`corpus_split`): the evaluation builds a
profile from the build part only (the shipped builder, `gesture_tools.demo.build`; the shipped
profiles are not touched), and the observer (`script_observer`) learns the speaker only from the
re-creations (`nova.recreation.recreate`) of the held-out part. It then names the speaker of
scripts that the build-part profiles generate for the novel evaluation texts: Test 1 (one script)
and Test 2 (the two speakers' scripts of one text and seed, side by side), with bootstrap 95 %
intervals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from typing import Literal

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech
from gesture_tools.demo.build import build_speaker_profile
from gesture_tools.demo.data_files import load_demo_spec
from gesture_tools.evaluation.bootstrap import bootstrap_interval
from gesture_tools.evaluation.corpus_split import CorpusSplit, SplitRule, split_corpus
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.observer_terms import TermSignal, term_signals
from gesture_tools.evaluation.recognizability import (
    LabelledScript,
    Recognizability,
    recognizability,
)
from gesture_tools.evaluation.script_observer import ScriptObserver
from gesture_tools.evaluation.style_model import ScriptFeatures
from nova.planner.options import GenerationOptions
from nova.planner.unit_threshold import corpus_units_per_min, fit_theta_unit, with_fitted_theta
from nova.recreation import recreate
from nova.speech import SpeechAnalyzer

ThetaFit = Literal["sizes", "sizes_and_rate"]
"""What θ_unit is fitted to on the build part (`nova.planner.unit_threshold`): its unit sizes,
or its unit sizes and units per minute."""


@dataclass(frozen=True)
class SpeakerSplit:
    """One speaker's split, its build-part profile and its held-out re-creations."""

    speaker: str
    corpus: AnnotatedCorpus
    split: CorpusSplit
    profile: GestureProfile
    """Built from the build part; with `unit_formation` when θ was fitted."""
    held_out: tuple[GestureScript, ...]


@dataclass(frozen=True)
class StudyFigures:
    """Test 1 / Test 2 of one observer, with intervals and counts."""

    observer: str
    recognition: Recognizability
    single_interval: tuple[float, float]
    pair_interval: tuple[float, float]
    training_scripts: Mapping[str, int]
    terms: tuple[TermSignal, ...] = ()
    """The script observer's factors one by one (`observer_terms`); empty for motion."""


def demo_corpus(corpus_id: str) -> AnnotatedCorpus:
    """The committed demo corpus `nova/data/corpora/<corpus_id>.json`."""
    path = resources.files("nova").joinpath("data", "corpora", f"{corpus_id}.json")
    return AnnotatedCorpus.model_validate_json(path.read_text(encoding="utf-8"))


def corpus_speech(corpus: AnnotatedCorpus) -> TaggedSpeech:
    """The corpus's own text as TaggedSpeech: its words, utterances, information structure and
    monologue segments."""
    return TaggedSpeech(
        language=corpus.language,
        words=corpus.words,
        utterances=corpus.utterances,
        information_structure=corpus.information_structure,
        monologue_segments=corpus.monologue_segments,
    )


def corpus_unit_sizes(profile: GestureProfile) -> dict[int, int]:
    return {int(size): n for size, n in profile.unit_sizes.items()}


def split_speakers(
    speakers: Sequence[str],
    analyzer: SpeechAnalyzer,
    fit_options: GenerationOptions | None = None,
    rule: SplitRule = "alternate",
    theta_fit: ThetaFit = "sizes",
    rotation: int = 0,
) -> tuple[SpeakerSplit, ...]:
    """Per profile id (e.g. 'jl'): the split demo corpus, build-part profile, held-out scripts.

    With `fit_options`, θ_unit is fitted per speaker on the build part (re-planning its own text
    with those options, `nova.planner.unit_threshold`) and stored in the profile; `theta_fit`
    "sizes_and_rate" fits it to the build part's units per minute as well as its unit sizes;
    `rotation` is the alternate split's rotation (`corpus_split.rotation_flags`, 0 by default)."""
    spec = load_demo_spec()
    by_profile = {s.profile_id: s for s in spec.speakers}
    missing = [s for s in speakers if s not in by_profile]
    if missing:
        raise EvaluationError(
            f"no demo corpus for {', '.join(missing)}; demo speakers: {', '.join(by_profile)}"
        )
    out = []
    for speaker in speakers:
        speaker_spec = by_profile[speaker]
        corpus = demo_corpus(speaker_spec.corpus_id)
        split = split_corpus(corpus, rule, rotation)
        profile = build_speaker_profile(speaker_spec, split.build, analyzer)
        if fit_options is not None:
            fit = fit_theta_unit(
                [corpus_speech(split.build)],
                profile,
                analyzer,
                corpus_unit_sizes(profile),
                options=fit_options,
                target_units_per_min=(
                    corpus_units_per_min(profile) if theta_fit == "sizes_and_rate" else None
                ),
            )
            profile = with_fitted_theta(profile, fit)
        held_out = tuple(
            recreate(corpus, start_s=start, end_s=end, speaker_profile=profile)
            for start, end in split.held_out_windows_s
        )
        out.append(SpeakerSplit(speaker, corpus, split, profile, held_out))
    return tuple(out)


def script_observers(splits: Sequence[SpeakerSplit]) -> dict[str, ScriptObserver]:
    """Speaker -> the script observer learned from its held-out re-creations only."""
    return {
        s.speaker: ScriptObserver.learn([ScriptFeatures.of(x) for x in s.held_out]) for s in splits
    }


def script_study(
    splits: Sequence[SpeakerSplit], tested: Sequence[LabelledScript[ScriptFeatures]]
) -> StudyFigures:
    """The script observer, trained on each speaker's held-out re-creations, judges `tested`."""
    observers = script_observers(splits)
    result = recognizability(tested, observers)
    return StudyFigures(
        observer="scripts",
        recognition=result,
        single_interval=bootstrap_interval(result.single_scores),
        pair_interval=bootstrap_interval(result.pair_scores),
        training_scripts={s.speaker: len(s.held_out) for s in splits},
        terms=term_signals(observers, tested) if len(observers) == 2 else (),
    )
