"""Per-request generation options: the paper's constants of §5.2 as overridable defaults."""

from __future__ import annotations

from typing import Final, Literal, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

CREATION_THRESHOLD: Final = 0.1
"""§5.2.1: a frame of lexeme l is created for tag s iff P̂(l|s) > 0.1."""
TAG_WEIGHT: Final = 0.6
"""§5.2.2: weight of P̂(g_i|s) in the gesture sequence score."""
BIGRAM_WEIGHT: Final = 0.4
"""§5.2.2: weight of the lexeme bigram P̂(g_i|g_{i-1})."""
HANDEDNESS_LEXEME_WEIGHT: Final = 0.5
"""§5.2.2: weight of P̂(h_i|g_i)."""
HANDEDNESS_PRIOR_WEIGHT: Final = 0.2
"""§5.2.2: weight of P̂(h_i)."""
HANDEDNESS_BIGRAM_WEIGHT: Final = 0.3
"""§5.2.2: weight of P̂(h_i|h_{i-1})."""


class GenerationOptions(BaseModel):
    """Options of one generation request; every default is the paper's (§5.2)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    creation_threshold: float = Field(
        default=CREATION_THRESHOLD,
        ge=0.0,
        lt=1.0,
        description="§5.2.1: create a frame of lexeme l for tag s iff P̂(l|s) > this.",
    )
    focus_copies: bool = Field(
        default=True,
        description="§5.2.1: also place a copy of each frame on the nearest focus of the rheme.",
    )
    tag_weight: float = Field(
        default=TAG_WEIGHT,
        ge=0.0,
        le=100.0,
        allow_inf_nan=False,
        description="§5.2.2: weight w_s of P̂(g_i|s).",
    )
    bigram_weight: float = Field(
        default=BIGRAM_WEIGHT,
        ge=0.0,
        le=100.0,
        allow_inf_nan=False,
        description="§5.2.2: weight w_b of the lexeme bigram P̂(g_i|g_{i-1}).",
    )
    handedness_lexeme_weight: float = Field(
        default=HANDEDNESS_LEXEME_WEIGHT,
        ge=0.0,
        le=100.0,
        allow_inf_nan=False,
        description="§5.2.2: weight of P̂(h_i|g_i).",
    )
    handedness_prior_weight: float = Field(
        default=HANDEDNESS_PRIOR_WEIGHT,
        ge=0.0,
        le=100.0,
        allow_inf_nan=False,
        description="§5.2.2: weight of P̂(h_i).",
    )
    handedness_bigram_weight: float = Field(
        default=HANDEDNESS_BIGRAM_WEIGHT,
        ge=0.0,
        le=100.0,
        allow_inf_nan=False,
        description="§5.2.2: weight of P̂(h_i|h_{i-1}).",
    )
    handedness_combination: Literal["paper", "bayes", "keep"] = Field(
        default="paper",
        description=(
            "'paper': §5.2.2's weighted mixture of P̂(h|g), P̂(h) and P̂(h_i|h_{i-1}) (the three "
            "weights above). 'bayes' (beyond the paper): the two conditionals combined as "
            "evidence, P(h_i|h_{i-1}, g_i) ∝ P̂(h_i|h_{i-1}) P̂(h_i|g_i) / P̂(h_i), which keeps a "
            "speaker's habit of staying with the same hand(s); the weights are not used. "
            "'keep' (beyond the paper): the paper's mixture, and on top of it each gesture keeps "
            "the previous hand(s) with a probability set so that the share of kept transitions "
            "is the profile's own (Fig. 9's self-loops) while the mix of hands stays the "
            "mixture's (nova.planner.handedness)."
        ),
    )
    lexemes: Literal["animated", "all"] = Field(
        default="animated",
        description=(
            "'animated' (beyond the paper): create frames only for lexemes the animator models "
            "(the registry's animated flag), so every script can be animated. 'all': the "
            "paper's creation over every lexeme of the profile (§5.2.1); the paper's animator "
            "modelled 28 of its 39 lexemes and never met the rest (§3.1, footnote 7)."
        ),
    )
    tag_lexemes: Literal["paper", "pooled"] = Field(
        default="paper",
        description=(
            "'paper': P̂(l|s) as the profile has it, frames iff P̂(l|s) > the threshold (§5.2.1). "
            "'pooled' (beyond the paper): P̂(l|s) pooled with the speaker's lexeme mix by how "
            "often the corpus saw s (prior strength fitted leave-one-out on the profile), frames "
            "iff l's share of s's gestures exceeds the threshold, and selection weighted by the "
            "odds that s carries a gesture at all (nova.planner.tag_lexemes)."
        ),
    )
    selection: Literal["map", "sample"] = Field(
        default="map",
        description=(
            "'map': the paper's most likely gesture and handedness sequences (§5.2.2). 'sample' "
            "(beyond the paper): both drawn with probability proportional to their scores, "
            "seeded."
        ),
    )
    gesture_rate_per_min: float | None = Field(
        default=None,
        ge=0.0,
        le=600.0,
        allow_inf_nan=False,
        description="Gestures per minute; absent: the profile's rate (§4.2).",
    )
    theta_unit_s: float | None = Field(
        default=None,
        ge=0.0,
        le=600.0,
        allow_inf_nan=False,
        description="θ_unit in s (§5.2.3): units closer than this merge; absent: the profile's.",
    )
    theta_unit_source: Literal["fitted", "paper"] = Field(
        default="fitted",
        description=(
            "Where θ_unit comes from when theta_unit_s is absent. 'fitted' (beyond the paper): "
            "the profile's per-speaker unit_formation.theta_unit_s when it has one, else its "
            "theta_unit. 'paper': the profile's theta_unit (§5.2.3's 1.5 s as built)."
        ),
    )
    rest_poses: Literal["paper", "matched", "matched_time"] = Field(
        default="paper",
        description=(
            "'paper': §5.2.4's rule, the rest pose by the gap to the next unit with the "
            "profile's retraction_thresholds (learned on the corpus's gaps; the last unit goes "
            "to in-pockets). 'matched' (beyond the paper): the same order (shorter gap, nearer "
            "to clasped; the last unit farthest), with thresholds at the quantiles of the "
            "corpus's pose shares among the script's own gaps, so that the mix of poses is the "
            "speaker's although generated gaps are longer than the corpus's. 'matched_time' "
            "(beyond the paper): the same order, with the shares of the corpus's rest *time* "
            "between units in each pose instead of its units, so that the time an onlooker "
            "sees in each pose is the speaker's (nova.planner.rest_poses)."
        ),
    )
    rotations: bool = Field(default=True, description="Generate head and body rotations (§5.3).")
    face: Literal["plan", "none"] = Field(
        default="plan",
        description=(
            "'plan' (paper §6): give every word its phonemes (those of the speech input, else "
            "G2P in the word's span) and plan eyebrow raises and blinks in the speaker's face "
            "style into the script's `face` (contract 1.1). 'none': no phonemes added, no face."
        ),
    )

    @model_validator(mode="after")
    def _weights_not_all_zero(self) -> Self:
        if self.tag_weight + self.bigram_weight <= 0.0:
            raise ValueError("tag_weight + bigram_weight must be > 0 (paper: 0.6 and 0.4)")
        total = (
            self.handedness_lexeme_weight
            + self.handedness_prior_weight
            + self.handedness_bigram_weight
        )
        if total <= 0.0:
            raise ValueError(
                "the three handedness weights must not all be 0 (paper: 0.5, 0.2, 0.3)"
            )
        return self


DEFAULT_OPTIONS: Final = GenerationOptions()
"""The paper's settings."""
