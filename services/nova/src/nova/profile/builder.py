"""Build a speaker's GestureProfile from an annotated corpus (paper §4.2).

What each table is (counts over the corpus C = (G, S): gestures G in time order, semantic tag
spans S that the speech analyzer finds in the corpus words):

* `tag_occurrences[s]` = #S, the number of tag spans with tag s.
* lexaffil(g): the tag of the tag span that overlaps g's lexical-affiliate words most (ties: the
  earlier span); gestures whose affiliate overlaps no tag span, or that have no affiliate, have
  none. `lexeme_given_tag[s][l]` = P̂(l|s) = #{g : lexeme(g) = l ∧ lexaffil(g) = s} / #S,
  exactly as the paper defines it, never smoothed (gesture creation thresholds it at 0.1).
* `lexeme_frequency[l]` = #{g : lexeme(g) = l} / |G| (Table II), unsmoothed.
* `lexeme_bigram[a][b]` = P̂(l_i = b | l_{i-1} = a) over consecutive gestures; the first gesture of
  the corpus (or of every unit, with `sequence_start="unit"`) follows '^'.
* `handedness[h]` = P̂(h), `handedness_bigram[a][b]` = P̂(h_i|h_{i-1}) (same '^' rule),
  `handedness_given_lexeme[l][h]` = P̂(h|l); these and the lexeme bigram use `smoothing`.
* `strokes[l]`: mean/std of the stroke count of the s-gestures of lexeme l (after-strokes
  included; a stroke phase counts `stroke_count` strokes).
* `delta_t_end[l]`: ΔT_end = end of the last affiliate word − end of the main stroke, over the
  s-gestures of l that have an affiliate. Positive when the stroke ends before the word. The
  planner's rule "stroke end = trigger end − ΔT_end − 0.3 s" therefore puts the stroke at the
  annotated time minus the paper's deliberate 0.3 s (§5.2.4); trigger end − ΔT_end alone
  reproduces the annotation when the trigger is the affiliate.
* `delta_t_start[l]`: ΔT_start = start of the first affiliate word − start of the hold, over the
  h-gestures of l with an affiliate (hold start = trigger start − ΔT_start).
* `gesture_rate_per_min` = |G| / (media duration in minutes) (Table V's duration).
* `unit_sizes[n]` = number of units with n gestures (Table I); a gesture belongs to the unit
  containing its midpoint.
* `retractions`: each unit's pose and the gap to the next unit's start;
  `retraction_thresholds` by `statistics.retraction_thresholds`.
* `gesture_db`: every gesture as a `GestureSample` (`nova.profile.gesture_db`).
* `face` (paper §6): learned from the corpus's face track, else the demo values
  (`nova.profile.face_style`; its provenance says which).

Output is deterministic: every mapping has sorted keys, so the same corpus and options give
the same bytes.
"""

from __future__ import annotations

import hashlib
import json
from collections import Counter, defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib.metadata import version
from typing import Literal, Protocol

from pydantic import ValidationError

from gesture_schemas.corpus import SPEAKER_ID_PATTERN, AnnotatedCorpus
from gesture_schemas.enums import Handedness
from gesture_schemas.face import FaceStyle
from gesture_schemas.profile import (
    SEQUENCE_START,
    GestureProfile,
    MeanStd,
    ProfileProvenance,
    RetractionSample,
    Smoothing,
)
from nova.profile.errors import ProfileBuildError
from nova.profile.face_style import demo_face_style, learned_face_style
from nova.profile.gesture_db import gesture_sample
from nova.profile.gestures import AnnotatedGesture, annotated_gestures
from nova.profile.smoothing import conditional_table, distribution
from nova.profile.statistics import (
    DEFAULT_CLASPED_BELOW_S,
    DEFAULT_IN_POCKETS_ABOVE_S,
    THETA_UNIT_S,
    AffiliateTagIndex,
    mean_std,
    retraction_thresholds,
)
from nova.speech.protocols import TagSpanLike

BUILDER_NAME = "nova.profile.builder"
HANDS = tuple(h.value for h in Handedness)
SECONDS_PER_MINUTE = 60.0


class AnalysisLike(Protocol):
    """What the builder reads of `nova.speech.SpeechAnalysis`."""

    @property
    def tags(self) -> Sequence[TagSpanLike]: ...


class AnalyzerLike(Protocol):
    """What the builder needs of `nova.speech.SpeechAnalyzer`."""

    def analyze(self, words: Sequence[str], language: str) -> AnalysisLike: ...


@dataclass(frozen=True)
class BuilderOptions:
    """Choices beyond the corpus; defaults are the paper's where it has one.

    speaker: profile id; default the corpus's speaker.
    theta_unit_s: θ_unit of §5.2.3 stored in the profile (paper: 1.5 s).
    rotation_rules: head/body rotation rule set name (§5.3; "mr" is the paper's default for
        text outside both domains, "jl" the monologue rules).
    sequence_start: where bigram sequences start ('^'): once at the corpus start (the
        contract's definition) or at every unit.
    default_*: retraction thresholds used when the corpus lacks the poses (§5.2.4 gives none).
    face: the demo face style (paper §6) for what the corpus's face track does not annotate,
        or for the whole style when it has none; None: `face_style.demo_face_style` of the
        speaker (the shipped jl/mr values, else NOVA's neutral style). With a face track the
        style is learned (`nova.profile.face_style`).
    """

    speaker: str | None = None
    display_name: str | None = None
    description: str | None = None
    theta_unit_s: float = THETA_UNIT_S
    rotation_rules: str = "mr"
    sequence_start: Literal["corpus", "unit"] = "corpus"
    default_clasped_below_s: float = DEFAULT_CLASPED_BELOW_S
    default_in_pockets_above_s: float = DEFAULT_IN_POCKETS_ABOVE_S
    face: FaceStyle | None = None


def canonical_corpus_bytes(corpus: AnnotatedCorpus) -> bytes:
    """The corpus as canonical JSON: sorted keys, no whitespace, UTF-8."""
    return json.dumps(
        corpus.model_dump(mode="json"), sort_keys=True, separators=(",", ":"), ensure_ascii=False
    ).encode("utf-8")


def corpus_sha256(corpus: AnnotatedCorpus) -> str:
    """SHA-256 (hex) of the canonical JSON of the corpus: the profile's provenance."""
    return hashlib.sha256(canonical_corpus_bytes(corpus)).hexdigest()


def builder_id() -> str:
    return f"{BUILDER_NAME} {version('nova')}"


def build_profile(
    corpus: AnnotatedCorpus,
    *,
    analyzer: AnalyzerLike,
    smoothing: Smoothing | None = None,
    mapping_name: str | None = None,
    builder_options: BuilderOptions | None = None,
) -> GestureProfile:
    """The GestureProfile of `corpus` (see the module docstring for every definition).

    Raises ProfileBuildError (a phrase without stroke or hold, a gesture outside every unit, a
    unit without gestures, overlapping units, a language the analyzer lacks, …).
    """
    options = builder_options or BuilderOptions()
    smooth = smoothing or Smoothing()
    tags = _tags(corpus, analyzer)
    gestures = annotated_gestures(corpus)
    _check_units(corpus, gestures)
    tag_index = AffiliateTagIndex(tags)
    lexaffil = [_lexaffil(g, tag_index) for g in gestures]
    samples = tuple(
        gesture_sample(corpus, g, None if tag is None else tag.tag)
        for g, tag in zip(gestures, lexaffil, strict=True)
    )
    tag_occurrences = Counter(tag.tag for tag in tags)
    lexemes = sorted({g.phrase.lexeme for g in gestures})
    sequences = _sequences(gestures, options.sequence_start)
    retractions = _retractions(corpus)
    if corpus.media_duration <= 0:
        raise ProfileBuildError("The corpus has media_duration 0 s; the gesture rate needs time.")
    speaker = options.speaker or corpus.speaker
    face = learned_face_style(
        corpus.face,
        corpus.media_duration,
        options.face if options.face is not None else demo_face_style(speaker),
        words=corpus.words,
        language=corpus.language,
    )
    try:
        return GestureProfile(
            speaker=speaker,
            display_name=options.display_name,
            language=corpus.language,
            description=options.description,
            provenance=ProfileProvenance(
                corpus_sha256=corpus_sha256(corpus),
                corpus_format=corpus.source.format,
                mapping=mapping_name or corpus.source.mapping,
                builder=builder_id(),
                smoothing=smooth,
            ),
            corpus_duration=corpus.media_duration,
            gesture_count=len(gestures),
            unit_count=len(corpus.units),
            gesture_rate_per_min=len(gestures) / (corpus.media_duration / SECONDS_PER_MINUTE),
            tag_occurrences=dict(sorted(tag_occurrences.items())),
            word_count=len(corpus.words),
            tagged_word_count=sum(t.end_word - t.start_word for t in tags),
            lexeme_given_tag=_lexeme_given_tag(gestures, lexaffil, tag_occurrences),
            lexeme_frequency=distribution(
                Counter(g.phrase.lexeme for g in gestures), lexemes, Smoothing(method="none")
            ),
            lexeme_bigram=_bigram(sequences, lambda g: g.phrase.lexeme, lexemes, smooth),
            handedness=distribution(
                Counter(g.phrase.handedness.value for g in gestures), HANDS, smooth
            ),
            handedness_bigram=_bigram(
                sequences, lambda g: g.phrase.handedness.value, HANDS, smooth
            ),
            handedness_given_lexeme=_handedness_given_lexeme(gestures, lexemes, smooth),
            strokes=_per_lexeme(
                gestures, lambda g: float(g.stroke_count) if g.kind == "s" else None
            ),
            delta_t_end=_per_lexeme(gestures, lambda g: _delta_t_end(corpus, g)),
            delta_t_start=_per_lexeme(gestures, lambda g: _delta_t_start(corpus, g)),
            unit_sizes=_unit_sizes(corpus, gestures),
            retractions=retractions,
            retraction_thresholds=retraction_thresholds(
                retractions,
                default_clasped_below_s=options.default_clasped_below_s,
                default_in_pockets_above_s=options.default_in_pockets_above_s,
            ),
            theta_unit=options.theta_unit_s,
            rotation_rules=options.rotation_rules,
            face=face,
            gesture_db=samples,
        )
    except ValidationError as error:
        first = error.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise ProfileBuildError(
            f"The profile built from the corpus is invalid at {where}: "
            f"{str(first['msg']).removeprefix('Value error, ')} (speaker ids match "
            f"{SPEAKER_ID_PATTERN})."
        ) from None


def _tags(corpus: AnnotatedCorpus, analyzer: AnalyzerLike) -> tuple[TagSpanLike, ...]:
    words = [w.text for w in corpus.words]
    try:
        analysis = analyzer.analyze(words, corpus.language)
    except ValueError as error:  # UnsupportedLanguageError is a ValueError
        raise ProfileBuildError(
            f"The speech analyzer cannot tag the corpus (language {corpus.language!r}): {error}"
        ) from None
    return tuple(sorted(analysis.tags, key=lambda t: (t.start_word, t.end_word, t.tag)))


def _lexaffil(gesture: AnnotatedGesture, tags: AffiliateTagIndex) -> TagSpanLike | None:
    span = gesture.phrase.lexical_affiliate
    return None if span is None else tags.lookup(span)


def _check_units(corpus: AnnotatedCorpus, gestures: Sequence[AnnotatedGesture]) -> None:
    if not corpus.units:
        return
    for g in gestures:
        if g.unit_index is None:
            raise ProfileBuildError(
                f"{g.describe()} lies in no unit of the unit track; every gesture belongs to a "
                "g-unit (§4.1.2)."
            )
    used = {g.unit_index for g in gestures}
    for k, unit in enumerate(corpus.units):
        if k not in used:
            raise ProfileBuildError(
                f"units[{k}] ({unit.start:.3f}–{unit.end:.3f} s) contains no gesture phrase; a "
                "unit is one or more gestures and a retraction (§3, rule 6)."
            )
        if k > 0 and unit.start < corpus.units[k - 1].end - 1e-3:
            raise ProfileBuildError(
                f"units[{k}] starts at {unit.start:.3f} s before units[{k - 1}] ends at "
                f"{corpus.units[k - 1].end:.3f} s; units must not overlap."
            )


def _sequences(
    gestures: Sequence[AnnotatedGesture], start: Literal["corpus", "unit"]
) -> list[list[AnnotatedGesture]]:
    if start == "corpus" or not gestures:
        return [list(gestures)] if gestures else []
    groups: dict[int | None, list[AnnotatedGesture]] = defaultdict(list)
    for g in gestures:
        groups[g.unit_index].append(g)
    return [groups[k] for k in sorted(groups, key=lambda k: -1 if k is None else k)]


def _bigram(
    sequences: Sequence[Sequence[AnnotatedGesture]],
    label: Callable[[AnnotatedGesture], str],
    outcomes: Sequence[str],
    smoothing: Smoothing,
) -> dict[str, dict[str, float]]:
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    for sequence in sequences:
        previous = SEQUENCE_START
        for g in sequence:
            current = label(g)
            counts[previous][current] += 1
            previous = current
    conditions = [SEQUENCE_START, *outcomes]
    return conditional_table(counts, conditions, outcomes, smoothing)


def _lexeme_given_tag(
    gestures: Sequence[AnnotatedGesture],
    lexaffil: Sequence[TagSpanLike | None],
    occurrences: Counter[str],
) -> dict[str, dict[str, float]]:
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    for g, tag in zip(gestures, lexaffil, strict=True):
        if tag is not None:
            counts[tag.tag][g.phrase.lexeme] += 1
    return {
        s: {lexeme: n / occurrences[s] for lexeme, n in sorted(counts[s].items())}
        for s in sorted(counts)
    }


def _handedness_given_lexeme(
    gestures: Sequence[AnnotatedGesture], lexemes: Sequence[str], smoothing: Smoothing
) -> dict[str, dict[str, float]]:
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    for g in gestures:
        counts[g.phrase.lexeme][g.phrase.handedness.value] += 1
    return conditional_table(counts, lexemes, HANDS, smoothing)


def _per_lexeme(
    gestures: Sequence[AnnotatedGesture], value: Callable[[AnnotatedGesture], float | None]
) -> dict[str, MeanStd]:
    values: dict[str, list[float]] = defaultdict(list)
    for g in gestures:
        v = value(g)
        if v is not None:
            values[g.phrase.lexeme].append(float(v))
    return {lexeme: mean_std(values[lexeme]) for lexeme in sorted(values)}


def _delta_t_end(corpus: AnnotatedCorpus, g: AnnotatedGesture) -> float | None:
    span = g.phrase.lexical_affiliate
    if g.kind != "s" or span is None or g.main_stroke_end_s is None:
        return None
    return corpus.words[span.end_word - 1].end - g.main_stroke_end_s


def _delta_t_start(corpus: AnnotatedCorpus, g: AnnotatedGesture) -> float | None:
    span = g.phrase.lexical_affiliate
    if g.kind != "h" or span is None or g.hold_start_s is None:
        return None
    return corpus.words[span.start_word].start - g.hold_start_s


def _unit_sizes(corpus: AnnotatedCorpus, gestures: Sequence[AnnotatedGesture]) -> dict[str, int]:
    per_unit = Counter(g.unit_index for g in gestures if g.unit_index is not None)
    sizes = Counter(per_unit[k] for k in range(len(corpus.units)))
    return {str(n): sizes[n] for n in sorted(sizes)}


def _retractions(corpus: AnnotatedCorpus) -> tuple[RetractionSample, ...]:
    out: list[RetractionSample] = []
    for k, unit in enumerate(corpus.units):
        if unit.retraction is None:
            continue
        gap = corpus.units[k + 1].start - unit.end if k + 1 < len(corpus.units) else None
        out.append(
            RetractionSample(
                pose=unit.retraction, gap_to_next_unit=None if gap is None else max(gap, 0.0)
            )
        )
    return tuple(out)
