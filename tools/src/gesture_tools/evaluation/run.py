"""One evaluation run: scripts for every text, speaker and seed; style, fidelity and timing.

The profiles are built from the build part of each demo corpus (`study`), never the shipped
ones, with θ_unit fitted on that part; the study's observers (scripts, and motion of kinematic
clips) learn each speaker from the held-out part. The main run plans with the config's
`tag_lexemes` and `theta_unit_source`; every style change (`VARIANTS`) is also measured on its
own, on both text sets (set B written after set A and the planner changes, frozen). The
profile-likelihood classifier (`style_model`) scores the same scripts with the profiles that
generated them: an upper bound, printed apart from the study. Scripts are generated in this
process with NOVA's planner (`generate_script`, the function `POST /v1/scripts` calls), with
`selection="sample"` so that seeds give different gesture sequences. The timing part posts a
subset of them to the animator's `POST /v1/clips` as JSON clips (kinematic and dynamic) and
measures the stroke ends in the wrist motion (`stroke_timing`): per text and speaker, the first
`timing_seeds` seeds whose scripts use only animated lexemes (`animatable`; the others the
animator refuses, and they are counted). The animator runs as a real service: at
`animator_url`, or started for the run with the launcher (`launched`).
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import httpx
import numpy as np

from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from gesture_tools.evaluation.animatable import is_animatable
from gesture_tools.evaluation.clip_cut import ClipCut
from gesture_tools.evaluation.corpus_split import SplitRule, split_corpus
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.fidelity import Fidelity, fidelity
from gesture_tools.evaluation.held_out_separation import PropertySeparation, separation
from gesture_tools.evaluation.motion_study import MotionStudy, motion_study
from gesture_tools.evaluation.real_material import RealMaterial, real_material
from gesture_tools.evaluation.recognizability import (
    LabelledScript,
    Recognizability,
    recognizability,
)
from gesture_tools.evaluation.split_balance import SplitBalance, chance_balance, split_balance
from gesture_tools.evaluation.stroke_timing import StrokeTimingErrors, stroke_end_errors
from gesture_tools.evaluation.study import (
    SpeakerSplit,
    StudyFigures,
    ThetaFit,
    script_study,
    split_speakers,
)
from gesture_tools.evaluation.style_model import ScriptFeatures, StyleModel
from gesture_tools.evaluation.texts import EvaluationText, load_texts
from gesture_tools.evaluation.timing_summary import TimingSummary, summarize
from gesture_tools.launch.launched import launched_services
from nova.pipeline import generate_script
from nova.planner.analysis import Analyzer
from nova.planner.options import GenerationOptions
from nova.speech import SpeechAnalyzer

MODES = ("kinematic", "dynamic")
Hands = Literal["paper", "bayes", "keep"]
"""Handedness combination (`GenerationOptions.handedness_combination`)."""
RestPoses = Literal["paper", "matched", "matched_time"]
"""Rest-pose rule (`GenerationOptions.rest_poses`)."""
SPLIT_RULES: tuple[SplitRule, ...] = ("contiguous", "alternate")
"""The split rules whose balance is printed (`split_balance`)."""
CLIP_TIMEOUT_S = 600.0
TIMING_CHARACTER = "default"
"""Every timing clip uses the default character, so that speakers differ only in the script."""


@dataclass(frozen=True)
class EvaluationConfig:
    """What to evaluate; the defaults are `make eval`'s."""

    speech_dir: Path = Path("tests/data/evaluation/speech")
    speakers: tuple[str, ...] = ("jl", "mr")
    seeds: int = 20
    selection: Literal["map", "sample"] = "sample"
    timing_seeds: int = 1
    timing_fps: int = 60
    modes: tuple[str, ...] = MODES
    dynamic_timing: Literal["lag", "paper"] = "lag"
    """The dynamic clips' timing compensation (ClipRequest.dynamic_timing; "paper" is §6.6's)."""
    animator_url: str | None = None
    """A running animator; None starts both services with the launcher for the run."""
    tag_lexemes: Literal["paper", "pooled"] = "pooled"
    """The planner's tag-lexeme estimate of the main run (`nova.planner.tag_lexemes`)."""
    theta_unit_source: Literal["fitted", "paper"] = "fitted"
    """θ_unit of the main run: fitted per speaker on the build part, or the paper's 1.5 s."""
    theta_fit: ThetaFit = "sizes"
    """What the fitted θ_unit matches on the build part: its unit sizes, or its unit sizes and
    units per minute (`nova.planner.unit_threshold`)."""
    handedness_combination: Hands = "keep"
    """Handedness of the main run: §5.2.2's mixture with the speaker's share of kept hands
    ("keep"), the mixture alone ("paper"), or "bayes" (`nova.planner.handedness`)."""
    rest_poses: RestPoses = "matched_time"
    """Rest poses of the main run: matched to the corpus's shares of rest time
    ("matched_time"), of units ("matched"), or §5.2.4's "paper" rule."""
    second_speech_dir: Path | None = Path("tests/data/evaluation/speech-b")
    """The second, frozen text set (written after the first; never used for tuning)."""
    motion_seeds: int = 4
    """Seeds per text and speaker whose scripts are animated for the motion observer."""
    motion_fps: int = 15
    """Frame rate of the motion observer's kinematic clips."""
    motion_cut: ClipCut = "units"
    """How every motion-observer clip, held out and generated alike, is cut (`clip_cut`)."""
    split: SplitRule = "alternate"
    """How each corpus is split into build and held-out parts (`corpus_split`)."""


@dataclass(frozen=True)
class GeneratedScript:
    text: EvaluationText
    speaker: str
    seed: int
    script: GestureScript

    @property
    def trial(self) -> str:
        return f"{self.text.name}#{self.seed}"


@dataclass(frozen=True)
class VariantFigures:
    """One planner setting on one text set: the script observer's tests and the fidelity."""

    name: str
    text_set: str
    tag_lexemes: str
    theta_unit_source: str
    scripts: int
    study: StudyFigures
    fidelity: tuple[Fidelity, ...]
    motion: MotionStudy | None = None
    """The motion observer on the clips of the first `motion_seeds` animatable seeds."""


VARIANTS: tuple[
    tuple[str, Literal["paper", "pooled"], Literal["fitted", "paper"], Hands, RestPoses], ...
] = (
    ("paper (P̂(l|s), θ_unit 1.5 s)", "paper", "paper", "paper", "paper"),
    ("+ pooled P(l|s)", "pooled", "paper", "paper", "paper"),
    ("+ fitted θ_unit", "pooled", "fitted", "paper", "paper"),
    ("+ matched rest poses", "pooled", "fitted", "paper", "matched"),
    ("+ rest poses by time", "pooled", "fitted", "paper", "matched_time"),
    ("+ hands kept", "pooled", "fitted", "keep", "matched_time"),
    ("hands as evidence instead", "pooled", "fitted", "bayes", "matched_time"),
)
"""The style changes, each added to the one before (before/after rows of the report); the
last one replaces the one before it (handedness as evidence instead of kept hands) and is
measured beside the main run, not in it."""


@dataclass(frozen=True)
class EvaluationResult:
    config: EvaluationConfig
    texts: tuple[EvaluationText, ...]
    study: StudyFigures
    """§7.1's tests by the observer that learned from held-out re-creations."""
    splits: tuple[SpeakerSplit, ...]
    recognizability: Recognizability
    """The profile-likelihood classifier's figures: an upper bound (module docstring)."""
    fidelity: tuple[Fidelity, ...]
    timing: tuple[TimingSummary, ...]
    timing_unavailable: Mapping[str, str] = field(default_factory=dict)
    """Mode -> why its timing could not be measured."""
    not_animatable: Mapping[str, int] = field(default_factory=dict)
    """Speaker -> how many of its scripts use a lexeme the animator does not model."""
    variants: tuple[VariantFigures, ...] = ()
    """Every style change on every text set (the before/after table)."""
    second_texts: tuple[EvaluationText, ...] = ()
    motion: Mapping[str, MotionStudy] = field(default_factory=dict)
    """Text set -> the motion observer's study of the main run's clips."""
    separation: tuple[PropertySeparation, ...] = ()
    """What separates the speakers' held-out parts, and whether set A's scripts carry it."""
    balance: tuple[SplitBalance, ...] = ()
    """Per speaker and split rule, how alike the build and held-out parts are."""
    chance: Mapping[str, tuple[tuple[float, ...], tuple[float, ...]]] = field(default_factory=dict)
    """Speaker -> (median, 90th percentile) of the same distances over random segment splits."""
    real_material: RealMaterial | None = None
    """Both observers on the build part's re-created segments: the protocol's ceiling (real
    material the observers never saw), not a result of the generator."""


def generate_all(
    texts: Sequence[EvaluationText],
    profiles: Mapping[str, GestureProfile],
    analyzer: Analyzer,
    seeds: int,
    options: GenerationOptions,
) -> list[GeneratedScript]:
    """One script per text, speaker and seed 0..seeds-1."""
    return [
        GeneratedScript(
            text,
            speaker,
            seed,
            generate_script(text.speech, profile, analyzer, seed=seed, options=options),
        )
        for text in texts
        for speaker, profile in profiles.items()
        for seed in range(seeds)
    ]


def labelled(generated: Sequence[GeneratedScript]) -> list[LabelledScript[ScriptFeatures]]:
    return [LabelledScript(g.speaker, g.trial, ScriptFeatures.of(g.script)) for g in generated]


def style_figures(
    generated: Sequence[GeneratedScript], profiles: Mapping[str, GestureProfile]
) -> tuple[Recognizability, tuple[Fidelity, ...]]:
    models = {speaker: StyleModel.of(profile) for speaker, profile in profiles.items()}
    figures = []
    for speaker, profile in profiles.items():
        own = [g for g in generated if g.speaker == speaker]
        others = [p for s, p in profiles.items() if s != speaker]
        figures.append(
            fidelity(
                [ScriptFeatures.of(g.script) for g in own],
                [g.script.duration for g in own],
                profile,
                others,
            )
        )
    return recognizability(labelled(generated), models), tuple(figures)


class ClipUnavailableError(EvaluationError):
    """The animator cannot make this kind of clip (yet); the message is its detail."""


def fetch_clip(
    client: httpx.Client,
    script: GestureScript,
    mode: str,
    fps: int,
    dynamic_timing: Literal["lag", "paper"] = "lag",
) -> dict[str, object]:
    """The animator's JSON clip document of `script` (`POST /v1/clips`, format json)."""
    request = {
        "script": json.loads(script.model_dump_json()),
        "mode": mode,
        "format": "json",
        "fps": fps,
        "character": TIMING_CHARACTER,
        "seed": 0,
        "dynamic_timing": dynamic_timing,
    }
    response = client.post("/v1/clips", json=request)
    if response.status_code != 200:
        try:
            detail = response.json().get("detail", response.text)
        except ValueError:
            detail = response.text[:300]
        raise ClipUnavailableError(
            f"POST /v1/clips ({mode}) answered {response.status_code}: {detail}"
        )
    document: dict[str, object] = response.json()
    return document


def clip_timing(script: GestureScript, document: Mapping[str, object]) -> StrokeTimingErrors:
    """Stroke-end errors measured in the clip's wrist motion (the markers are not used: the
    animator copies them from the script, so comparing them with it could not fail)."""
    positions = np.asarray(document["world_positions_m"], dtype=np.float64)
    skeleton = document["skeleton"]
    assert isinstance(skeleton, dict)
    fps = float(document["fps"])  # type: ignore[arg-type]
    return stroke_end_errors(script, positions, skeleton["joint_names"], fps)


def timing_figures(
    animator_url: str, generated: Sequence[GeneratedScript], config: EvaluationConfig
) -> tuple[tuple[TimingSummary, ...], dict[str, str]]:
    chosen = timing_scripts(generated, config.timing_seeds)
    summaries, unavailable = [], {}
    with httpx.Client(base_url=animator_url, timeout=CLIP_TIMEOUT_S, trust_env=False) as client:
        for mode in config.modes:
            clips = []
            try:
                for g in chosen:
                    document = fetch_clip(
                        client, g.script, mode, config.timing_fps, config.dynamic_timing
                    )
                    clips.append(clip_timing(g.script, document))
            except ClipUnavailableError as error:
                unavailable[mode] = str(error)
                continue
            summaries.append(summarize(mode, clips))
    return tuple(summaries), unavailable


def timing_scripts(
    generated: Sequence[GeneratedScript], per_text_and_speaker: int
) -> list[GeneratedScript]:
    """Per text and speaker, the animatable scripts of the lowest `per_text_and_speaker` seeds."""
    taken: dict[tuple[str, str], int] = {}
    chosen = []
    for g in sorted(generated, key=lambda g: (g.text.name, g.speaker, g.seed)):
        key = (g.text.name, g.speaker)
        if taken.get(key, 0) < per_text_and_speaker and is_animatable(g.script):
            taken[key] = taken.get(key, 0) + 1
            chosen.append(g)
    return chosen


@contextlib.contextmanager
def _animator(config: EvaluationConfig) -> Iterator[str]:
    if config.animator_url is not None:
        yield config.animator_url
        return
    with launched_services() as services:
        yield services.animator_url


def _options(
    config: EvaluationConfig,
    tag_lexemes: Literal["paper", "pooled"],
    theta: Literal["fitted", "paper"],
    hands: Hands = "paper",
    rest_poses: RestPoses = "paper",
) -> GenerationOptions:
    return GenerationOptions(
        selection=config.selection,
        tag_lexemes=tag_lexemes,
        theta_unit_source=theta,
        handedness_combination=hands,
        rest_poses=rest_poses,
    )


def main_run_options(config: EvaluationConfig) -> GenerationOptions:
    """The planner options of the main run (the config's lexemes, θ_unit, hands, rest poses)."""
    return _options(
        config,
        config.tag_lexemes,
        config.theta_unit_source,
        config.handedness_combination,
        config.rest_poses,
    )


def motion_figures(
    generated: Sequence[GeneratedScript], splits: Sequence[SpeakerSplit], config: EvaluationConfig
) -> MotionStudy | None:
    """The motion observer's study of the clips of the first `motion_seeds` animatable seeds
    per text and speaker (None when `motion_seeds` is 0)."""
    if config.motion_seeds < 1:
        return None
    chosen = timing_scripts(generated, config.motion_seeds)
    return motion_study(
        {s.speaker: s.held_out for s in splits},
        [(g.speaker, g.trial, g.script) for g in chosen],
        config.motion_fps,
        config.motion_cut,
    )


def variant_figures(
    name: str,
    text_set: str,
    generated: Sequence[GeneratedScript],
    splits: Sequence[SpeakerSplit],
    options: GenerationOptions,
    config: EvaluationConfig,
) -> VariantFigures:
    profiles = {s.speaker: s.profile for s in splits}
    _upper, figures = style_figures(generated, profiles)
    return VariantFigures(
        name=name,
        text_set=text_set,
        tag_lexemes=options.tag_lexemes,
        theta_unit_source=options.theta_unit_source,
        scripts=len(generated),
        study=script_study(splits, labelled(generated)),
        fidelity=figures,
        motion=motion_figures(generated, splits, config),
    )


def run(
    config: EvaluationConfig,
    analyzer: SpeechAnalyzer,
    *,
    timing: bool = True,
) -> EvaluationResult:
    """The whole evaluation (module docstring)."""
    texts = load_texts(config.speech_dir)
    second = load_texts(config.second_speech_dir) if config.second_speech_dir else ()
    main_options = main_run_options(config)
    splits = split_speakers(
        config.speakers,
        analyzer,
        fit_options=main_options,
        rule=config.split,
        theta_fit=config.theta_fit,
    )
    balance = tuple(
        split_balance(s.corpus, split_corpus(s.corpus, rule))
        for s in splits
        for rule in SPLIT_RULES
    )
    chance = {s.speaker: chance_balance(s.corpus) for s in splits}
    profiles = {s.speaker: s.profile for s in splits}
    generated = generate_all(texts, profiles, analyzer, config.seeds, main_options)
    study = script_study(splits, labelled(generated))
    recognition, figures = style_figures(generated, profiles)
    variants = []
    motion: dict[str, MotionStudy] = {}
    for text_set, set_texts in (("A", texts), ("B", second)):
        for name, tag_lexemes, theta, hands, rest_poses in VARIANTS:
            options = _options(config, tag_lexemes, theta, hands, rest_poses)
            if not set_texts:
                continue
            same = text_set == "A" and options == main_options
            scripts = (
                generated
                if same
                else generate_all(set_texts, profiles, analyzer, config.seeds, options)
            )
            figures_of = variant_figures(name, text_set, scripts, splits, options, config)
            variants.append(figures_of)
            if options == main_options and figures_of.motion is not None:
                motion[text_set] = figures_of.motion
    summaries: tuple[TimingSummary, ...] = ()
    unavailable: dict[str, str] = {}
    if timing:
        with _animator(config) as animator_url:
            summaries, unavailable = timing_figures(animator_url, generated, config)
    else:
        unavailable = dict.fromkeys(config.modes, "timing was not asked for (--no-timing)")
    not_animatable = {
        speaker: sum(1 for g in generated if g.speaker == speaker and not is_animatable(g.script))
        for speaker in profiles
    }
    separated = separation(
        {s.speaker: [ScriptFeatures.of(x) for x in s.held_out] for s in splits},
        profiles,
        {
            speaker: [ScriptFeatures.of(g.script) for g in generated if g.speaker == speaker]
            for speaker in profiles
        },
    )
    ceiling = (
        real_material(splits, config.motion_fps, config.motion_cut, motion=config.motion_seeds > 0)
        if len(splits) == 2
        else None
    )
    return EvaluationResult(
        config,
        texts,
        study,
        splits,
        recognition,
        figures,
        summaries,
        unavailable,
        not_animatable,
        tuple(variants),
        second,
        motion,
        separated,
        balance,
        chance,
        ceiling,
    )
