"""What separates the speakers where the observers learn them, and whether generation carries it.

Per property a script shows (lexemes, handedness, whether a gesture keeps the previous one's
hand(s), start heights, rest poses), total-variation distances (`fidelity.total_variation`)
between pooled distributions:

    between held-out    the speakers' held-out re-creations, one against the other: what an
                        observer can learn to tell apart at most
    profile -> own      each speaker's build-part profile against its own held-out part: how
                        much the held-out part resembles what the generator was given
    generated -> own    each speaker's generated scripts against its own held-out part ...
    generated -> other  ... and against the other speakers' (the nearest): the property is
                        carried when own < other

The observers never see these figures; they diagnose why a test is weak (a property the
held-out part does not separate, or one the generator does not carry).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from gesture_schemas.profile import GestureProfile
from gesture_tools.evaluation.fidelity import distribution, total_variation
from gesture_tools.evaluation.style_model import ScriptFeatures


@dataclass(frozen=True)
class PropertySeparation:
    """One property's distances (module docstring); mappings are by speaker."""

    name: str
    between_held_out: float
    profile_to_own: Mapping[str, float]
    generated_to_own: Mapping[str, float]
    generated_to_other: Mapping[str, float]


_Values = Callable[[ScriptFeatures], Sequence[str]]
_ProfileShares = Callable[[GestureProfile], Mapping[str, float]]


def _hand_kept(features: ScriptFeatures) -> tuple[str, ...]:
    """Per pair of consecutive gestures, 'kept' if the second uses the same hand(s), else
    'changed'."""
    h = features.hands
    return tuple("kept" if a == b else "changed" for a, b in itertools.pairwise(h))


def _profile_hand_kept(profile: GestureProfile) -> dict[str, float]:
    """Σ_h P̂(h) P̂(h | h): the profile's share of consecutive gestures with the same hand(s)."""
    kept = sum(
        p * profile.handedness_bigram.get(h, {}).get(h, 0.0) for h, p in profile.handedness.items()
    )
    return {"kept": kept, "changed": 1.0 - kept}


PROPERTIES: tuple[tuple[str, _Values, _ProfileShares], ...] = (
    ("lexemes", lambda f: f.lexemes, lambda p: p.lexeme_frequency),
    ("handedness", lambda f: f.hands, lambda p: p.handedness),
    ("hand kept", _hand_kept, _profile_hand_kept),
    (
        "start heights",
        lambda f: f.heights,
        lambda p: distribution(g.start_position.height.value for g in p.gesture_db),
    ),
    (
        "rest poses",
        lambda f: f.rest_poses,
        lambda p: distribution(r.pose.value for r in p.retractions),
    ),
)


def _pooled(scripts: Sequence[ScriptFeatures], values: _Values) -> dict[str, float]:
    return distribution(v for f in scripts for v in values(f))


def separation(
    held_out: Mapping[str, Sequence[ScriptFeatures]],
    profiles: Mapping[str, GestureProfile],
    generated: Mapping[str, Sequence[ScriptFeatures]],
) -> tuple[PropertySeparation, ...]:
    """The distances of the module docstring for two or more speakers (the keys of
    `held_out`, which `profiles` and `generated` share); a property without values for some
    speaker is left out."""
    speakers = list(held_out)
    if len(speakers) < 2:
        raise ValueError("separation needs at least two speakers")
    out = []
    for name, values, profile_shares in PROPERTIES:
        held = {s: _pooled(held_out[s], values) for s in speakers}
        made = {s: _pooled(generated[s], values) for s in speakers}
        given = {s: dict(profile_shares(profiles[s])) for s in speakers}
        if not all(held.values()) or not all(made.values()) or not all(given.values()):
            continue
        out.append(
            PropertySeparation(
                name=name,
                between_held_out=min(
                    total_variation(held[a], held[b])
                    for i, a in enumerate(speakers)
                    for b in speakers[i + 1 :]
                ),
                profile_to_own={s: total_variation(given[s], held[s]) for s in speakers},
                generated_to_own={s: total_variation(made[s], held[s]) for s in speakers},
                generated_to_other={
                    s: min(total_variation(made[s], held[o]) for o in speakers if o != s)
                    for s in speakers
                },
            )
        )
    return tuple(out)
