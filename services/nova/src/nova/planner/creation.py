"""Gesture creation (§5.2.1): candidate frames from the profile's concept-to-gesture mapping.

For each rheme ρ, each semantic tag s inside ρ and each lexeme l with P̂(l|s) above the
threshold (0.1), a frame of l is placed on the tag's words, and a copy on the nearest focus
within ρ ("destroy an [entire planet]": the stroke goes with the focus, the affiliate is
"destroy").

"Nearest" is the time gap in seconds between the tag's words and the focus's words (0 when
they overlap); of two foci at the same gap the earlier one wins. No copy is made when the
nearest focus covers exactly the tag's words, since it would duplicate the frame.

A lexeme with no sample in the profile's GestureDB cannot be planned (§5.2.4 takes positions
and timing from a sample), so it produces no frame.

With `pooled` (a `PooledTagLexemes`, beyond the paper) the rows are P̃(l|s) instead of P̂(l|s),
a tag the corpus never had gets the speaker's prior row, and lexeme l is created when its share
P̃(l|s) / w̃(s) of the tag's gestures exceeds the threshold (`nova.planner.tag_lexemes`). With
`pooled` and an `rng` (selection "sample") the gate is a draw instead: each tag occurrence gets
one lexeme drawn in proportion to P̃(l|s) (over the lexemes with GestureDB samples), so that a
lexeme holding a quarter of a tag's gestures gets a quarter of its frames; a threshold would hand
every rarely seen tag to the speaker's most frequent lexeme. The draw comes before
`allowed_lexemes`: a tag that draws a lexeme outside it makes no frame.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

import numpy as np

from gesture_schemas.profile import GestureProfile
from nova.planner.errors import ProfileMismatchError
from nova.planner.frames import CandidateFrame
from nova.planner.graph import Arc, ArcKind, GenerationGraph, arcs_inside
from nova.planner.lexicon import GestureLexicon
from nova.planner.tag_lexemes import PooledTagLexemes


def focus_gap_s(graph: GenerationGraph, tag: Arc, focus: Arc) -> float:
    """Seconds between the tag's words and the focus's words; 0 when they overlap."""
    return max(
        0.0,
        graph.start_s(focus) - graph.end_s(tag),
        graph.start_s(tag) - graph.end_s(focus),
    )


def nearest_focus(graph: GenerationGraph, tag: Arc, foci: Collection[Arc]) -> Arc | None:
    """The focus nearest to `tag` (module docstring), or None when there is none."""
    if not foci:
        return None
    return min(foci, key=lambda f: (focus_gap_s(graph, tag, f), f.start_word, f.end_word))


def check_profile_lexemes(profile: GestureProfile, lexicon: GestureLexicon) -> None:
    """Raise ProfileMismatchError if P̂(l|s) names a lexeme the gesture lexicon lacks."""
    unknown = sorted(
        {lexeme for row in profile.lexeme_given_tag.values() for lexeme in row}
        - set(lexicon.handshapes)
    )
    if unknown:
        raise ProfileMismatchError(
            f"profile {profile.speaker!r} maps tags to lexemes {unknown} that NOVA's gesture "
            f"lexicon does not define; known lexemes: {', '.join(lexicon.handshapes)}"
        )


def create_frames(
    graph: GenerationGraph,
    profile: GestureProfile,
    lexicon: GestureLexicon,
    *,
    threshold: float,
    focus_copies: bool = True,
    allowed_lexemes: frozenset[str] | None = None,
    pooled: PooledTagLexemes | None = None,
    rng: np.random.Generator | None = None,
) -> tuple[CandidateFrame, ...]:
    """All candidate frames, sorted by gesture arc, then lexeme, then trigger.

    `allowed_lexemes`, when given, restricts creation to those lexemes (e.g. the animated ones).

    Raises:
        ProfileMismatchError: the profile names a lexeme the lexicon lacks.
    """
    check_profile_lexemes(profile, lexicon)
    sampled = {sample.lexeme for sample in profile.gesture_db}
    frames: list[CandidateFrame] = []
    tags = graph.of(ArcKind.TAG)
    foci = graph.of(ArcKind.FOCUS)
    for rheme in graph.of(ArcKind.RHEME):
        rheme_foci = arcs_inside(foci, rheme)
        for tag in arcs_inside(tags, rheme):
            row = (
                profile.lexeme_given_tag.get(tag.label, {})
                if pooled is None
                else pooled.row(tag.label)
            )
            w = None if pooled is None else pooled.gesture_probability(tag.label)
            focus = nearest_focus(graph, tag, rheme_foci) if focus_copies else None
            eligible = [lexeme for lexeme in sorted(row) if lexeme in sampled]
            drawn = pooled is not None and rng is not None
            if drawn:
                assert rng is not None
                # Drawn before the animated-lexeme filter: a tag whose draw is a lexeme the
                # animator lacks gets no gesture, instead of handing that share to the others.
                eligible = _drawn(eligible, row, rng)
            if allowed_lexemes is not None:
                eligible = [lexeme for lexeme in eligible if lexeme in allowed_lexemes]
            for lexeme in eligible:
                p = row[lexeme]
                share = p if w is None else (p / w if w > 0 else 0.0)
                if not (drawn or share > threshold):
                    continue
                on_tag = Arc(tag.start_word, tag.end_word, ArcKind.GESTURE, lexeme)
                copied = focus is not None and not focus.same_words(tag)
                n = 2 if copied else 1
                frames.append(
                    CandidateFrame(lexeme, tag, on_tag, "lexical-affiliate", p, w, drawn, n)
                )
                if focus is not None and copied:
                    on_focus = Arc(focus.start_word, focus.end_word, ArcKind.GESTURE, lexeme)
                    frames.append(CandidateFrame(lexeme, tag, on_focus, "focus", p, w, drawn, n))
    frames.sort(
        key=lambda f: (f.arc.start_word, f.arc.end_word, f.lexeme, f.tag.start_word, f.sync)
    )
    return tuple(frames)


def _drawn(lexemes: Sequence[str], row: Mapping[str, float], rng: np.random.Generator) -> list[str]:
    """One of `lexemes` drawn in proportion to `row[lexeme]` (P̃(l|s)); [] if none can be."""
    weights = np.array([row[lexeme] for lexeme in lexemes], dtype=np.float64)
    if len(lexemes) == 0 or not weights.sum() > 0:
        return []
    cumulative = np.cumsum(weights)
    k = int(np.searchsorted(cumulative, rng.random() * cumulative[-1], side="right"))
    return [lexemes[min(k, len(lexemes) - 1)]]
