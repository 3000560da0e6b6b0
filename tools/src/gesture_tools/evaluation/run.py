"""One evaluation run: scripts for every text, speaker and seed; style, fidelity and timing.

The profiles are built from the build part of each demo corpus (`study`), never the shipped
ones, and the study's observer learns each speaker from the held-out part. The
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
from gesture_tools.evaluation.errors import EvaluationError
from gesture_tools.evaluation.fidelity import Fidelity, fidelity
from gesture_tools.evaluation.recognizability import (
    LabelledScript,
    Recognizability,
    recognizability,
)
from gesture_tools.evaluation.stroke_timing import StrokeTimingErrors, stroke_end_errors
from gesture_tools.evaluation.study import SpeakerSplit, StudyFigures, script_study, split_speakers
from gesture_tools.evaluation.style_model import ScriptFeatures, StyleModel
from gesture_tools.evaluation.texts import EvaluationText, load_texts
from gesture_tools.evaluation.timing_summary import TimingSummary, summarize
from gesture_tools.launch.launched import launched_services
from nova.pipeline import generate_script
from nova.planner.analysis import Analyzer
from nova.planner.options import GenerationOptions
from nova.speech import SpeechAnalyzer

MODES = ("kinematic", "dynamic")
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


def labelled(generated: Sequence[GeneratedScript]) -> list[LabelledScript]:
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


def run(
    config: EvaluationConfig,
    analyzer: SpeechAnalyzer,
    *,
    timing: bool = True,
) -> EvaluationResult:
    """The whole evaluation (module docstring)."""
    texts = load_texts(config.speech_dir)
    splits = split_speakers(config.speakers, analyzer)
    profiles = {s.speaker: s.profile for s in splits}
    options = GenerationOptions(selection=config.selection)
    generated = generate_all(texts, profiles, analyzer, config.seeds, options)
    study = script_study(splits, labelled(generated))
    recognition, figures = style_figures(generated, profiles)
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
    )
