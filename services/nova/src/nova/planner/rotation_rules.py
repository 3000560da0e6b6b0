"""Per-speaker head and body rotation rules (§5.3), authored in `nova/data/rotation_rules/`.

A rule set (`<name>.json`) holds body rules and head-gaze settings:

* A body rule fires on an arc of the generation graph (`utterance`, `theme`, `rheme`, `focus`
  or `monologue`), optionally only on a monologue `label`, and optionally only when one of its
  keywords occurs among the arc's words (`keywords`: compared lower-case without edge
  punctuation; `keywords_case_sensitive`: compared as written). When it fires the body turns to
  one of `directions` (`choice`: `fixed` = the first, `alternate` = the other one each time,
  starting with a seeded draw, `random` = a seeded draw) `lead_s` before the arc starts. With
  `until: "arc-end"` it turns back to front `return_after_s` after the arc ends; with
  `until: "next-rule"` it stays until another rule fires or, `return_after_s` after the turn,
  the next utterance end returns it to front.
* `head`: `anticipation_s` (the head turns this long before each body turn, §5.3),
  `random_rate_per_min` and `random_directions` (random gaze shifts between body turns) and
  `min_gap_s` (no two head turns closer than this).
* `requires_labels`: the body rules apply only to input with monologue labels; otherwise the
  body rules of rule set `fallback` are used (JL's jokes need labels; MR's rules are the
  default for other text, §5.3).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from typing import Final, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from gesture_schemas.enums import MonologueLabel, RotationDirection
from nova.planner.data_files import data_files_in, data_path, read_data_text
from nova.planner.errors import PlannerDataError, UnknownRuleSetError
from service_common.authored_data import parse_authored

RULES_DIR = "rotation_rules"
HEAD_ANTICIPATION_S: Final = 0.4
"""§5.3: the head turns a little before the body; the appendix's ROTATE_HEAD right 9.673 s
precedes ROTATE_BODY right 10.073 s by 0.4 s."""


class _RuleModel(BaseModel):
    """Authored data: strict types (no "false" for a bool), frozen, unknown keys refused."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True)


class BodyRule(_RuleModel):
    """One body rotation rule (see the module docstring)."""

    id: str = Field(min_length=1)
    arc: Literal["utterance", "theme", "rheme", "focus", "monologue"]
    label: MonologueLabel | None = None
    keywords: Mapping[str, tuple[str, ...]] = Field(default_factory=dict)
    keywords_case_sensitive: Mapping[str, tuple[str, ...]] = Field(default_factory=dict)
    directions: tuple[RotationDirection, ...] = Field(min_length=1)
    choice: Literal["fixed", "alternate", "random"] = "fixed"
    lead_s: float = Field(default=0.0, ge=0.0, le=10.0)
    until: Literal["arc-end", "next-rule"] = "arc-end"
    return_after_s: float = Field(default=0.0, ge=0.0, le=600.0)

    @model_validator(mode="after")
    def _body_directions(self) -> BodyRule:
        allowed = (RotationDirection.LEFT, RotationDirection.FRONT, RotationDirection.RIGHT)
        bad = [d.value for d in self.directions if d not in allowed]
        if bad:
            raise ValueError(f"body rules turn left, front or right, not {bad}")
        if self.label is not None and self.arc != "monologue":
            raise ValueError("'label' only applies to monologue arcs")
        return self

    @property
    def has_keywords(self) -> bool:
        return any(self.keywords.values()) or any(self.keywords_case_sensitive.values())


class HeadSettings(_RuleModel):
    """Head-gaze settings of a rule set."""

    anticipation_s: float = Field(default=HEAD_ANTICIPATION_S, ge=0.0, le=5.0)
    random_rate_per_min: float = Field(default=0.0, ge=0.0, le=120.0)
    random_directions: tuple[RotationDirection, ...] = Field(min_length=1)
    min_gap_s: float = Field(default=1.0, gt=0.0, le=60.0)


class RuleSet(_RuleModel):
    """A speaker's rotation rules (one file of `nova/data/rotation_rules/`)."""

    model_config = ConfigDict(populate_by_name=True)

    comment: str | None = Field(default=None, alias="_comment")
    name: str = Field(pattern=r"^[a-z][a-z0-9-]*$")
    requires_labels: bool = False
    fallback: str | None = None
    body_rules: tuple[BodyRule, ...] = ()
    head: HeadSettings


def parse_rule_set(text: str, where: str) -> RuleSet:
    """One rule-set file.

    Raises:
        PlannerDataError: a wrong type, an unknown key, a missing field or a failed check, named.
    """
    return parse_authored(RuleSet, text, where, PlannerDataError)


@functools.cache
def rule_sets() -> Mapping[str, RuleSet]:
    """Every packaged rule set by name, loaded and validated once.

    Raises:
        PlannerDataError: a file is malformed, its name differs from its file name, or a
            fallback names no rule set.
    """
    found: dict[str, RuleSet] = {}
    for file_name in data_files_in(RULES_DIR):
        where = data_path(f"{RULES_DIR}/{file_name}")
        rules = parse_rule_set(read_data_text(f"{RULES_DIR}/{file_name}"), where)
        if f"{rules.name}.json" != file_name:
            raise PlannerDataError(where, "name", f"{rules.name!r} must match the file name")
        found[rules.name] = rules
    for rules in found.values():
        if rules.fallback is not None and rules.fallback not in found:
            raise PlannerDataError(
                f"nova/data/{RULES_DIR}/{rules.name}.json",
                "fallback",
                f"names unknown rule set {rules.fallback!r}; known: {', '.join(sorted(found))}",
            )
    return found


def rule_set(name: str) -> RuleSet:
    """The rule set `name`.

    Raises:
        UnknownRuleSetError: there is none; lists the known ones.
    """
    sets = rule_sets()
    if name not in sets:
        raise UnknownRuleSetError(name, sets)
    return sets[name]
