"""Gesture frames (§5.1): feature structures on gesture arcs, enriched stage by stage.

`CandidateFrame` (creation, §5.2.1: lexeme) -> `SelectedFrame` (selection, §5.2.2: its place in
the most likely sequence) -> `SpecifiedFrame` (handedness and handshape, §5.2.2). Units
(§5.2.3) group specified frames; unit planning (§5.2.4) turns them into `PlannedGesture`s
(`nova.planner.unit_planning`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from gesture_schemas.enums import Handedness, Handshape
from nova.planner.graph import Arc

SyncKind = Literal["lexical-affiliate", "focus"]


@dataclass(frozen=True)
class CandidateFrame:
    """An underspecified gesture of lexeme `lexeme` triggered by the tag arc `tag`.

    Attributes:
        lexeme: lexeme name.
        tag: the semantic-tag arc that triggered it (the lexical affiliate).
        arc: the gesture arc: the words the stroke is timed to; the tag's words, or the
            nearest focus for a focus copy.
        sync: 'lexical-affiliate' when `arc` is the tag's words, 'focus' for a copy.
        p_lexeme_given_tag: P̂(l|s) of the profile, > the creation threshold; with
            `tag_lexemes: "pooled"` the pooled P̃(l|s) (`nova.planner.tag_lexemes`).
        p_gesture_given_tag: with `tag_lexemes: "pooled"`, w̃(s) = Σ_l P̃(l|s), the
            probability that the tag carries a gesture at all; None for the paper's creation.
        drawn: the lexeme was drawn from P̃(·|s) at creation (pooled, sampling), so the draw
            has already weighted it by its share and selection must not weight it again.
        placements: how many candidates carry this tag's frame (2 with a focus copy): the
            tag's one chance w̃ of a gesture is shared among them (`gesture_odds`).
    """

    lexeme: str
    tag: Arc
    arc: Arc
    sync: SyncKind
    p_lexeme_given_tag: float
    p_gesture_given_tag: float | None = None
    drawn: bool = False
    placements: int = 1

    @property
    def lexeme_share(self) -> float:
        """P(l | s carries a gesture): P̃/w̃ when pooled, 1 once drawn from it, else P̂(l|s)."""
        if self.p_gesture_given_tag is None:
            return self.p_lexeme_given_tag
        if self.drawn:
            return 1.0
        return self.p_lexeme_given_tag / self.p_gesture_given_tag

    @property
    def gesture_odds(self) -> float:
        """w/(1 − w) with w = w̃/placements, the conditional-Bernoulli weight of a gesture at s;
        1 for the paper's. A tag's frame and its focus copy share the tag's w̃: counted whole
        for both, the candidates' total gesture probability was twice the tags' (so the
        exact-N selection became a contest that the tags of highest w̃ won)."""
        if self.p_gesture_given_tag is None:
            return 1.0
        w = self.p_gesture_given_tag / self.placements
        return w / (1.0 - w)


@dataclass(frozen=True)
class SelectedFrame:
    """A candidate chosen for the gesture sequence, with the factors that scored it."""

    candidate: CandidateFrame
    previous_lexeme: str
    """Lexeme of the previous selected gesture, '^' for the first."""
    p_lexeme_given_previous: float
    """Bigram P̂(g_i|g_{i-1})."""
    lexeme_score: float
    """w_s·P̂(g_i|s) + w_b·P̂(g_i|g_{i-1})."""

    @property
    def lexeme(self) -> str:
        return self.candidate.lexeme

    @property
    def arc(self) -> Arc:
        return self.candidate.arc


@dataclass(frozen=True)
class HandednessChoice:
    """Handedness of one gesture and the factors of §5.2.2 that chose it."""

    handedness: Handedness
    p_given_lexeme: float
    p_prior: float
    p_given_previous: float
    score: float


@dataclass(frozen=True)
class SpecifiedFrame:
    """A selected frame with handedness and handshape: the input of unit creation."""

    selected: SelectedFrame
    hands: HandednessChoice
    handshape: Handshape

    @property
    def lexeme(self) -> str:
        return self.selected.candidate.lexeme

    @property
    def arc(self) -> Arc:
        return self.selected.candidate.arc

    @property
    def handedness(self) -> Handedness:
        return self.hands.handedness
