"""Gesture scripts built in code: single gestures for inspection and the benchmark's dense script.

`dense_script` has the appendix's density (paper §6.6: a 58 s sequence; the appendix shows about
three gestures per unit), cycling through the animated lexemes, with head and body rotations.
"""

from __future__ import annotations

from gesture_schemas.enums import (
    Distance,
    Handedness,
    Handshape,
    Height,
    Inclination,
    PhaseStructure,
    Radial,
    RestPose,
    RotationDirection,
    Trajectory,
)
from gesture_schemas.position import Position
from gesture_schemas.script import (
    Generator,
    Gesture,
    GestureScript,
    GestureUnit,
    Hold,
    Retraction,
    RotationEvent,
    Stroke,
)

DEMO_HANDSHAPES: dict[str, Handshape] = {
    "Fist": Handshape.FIST,
    "PointingAbstract": Handshape.INDEX,
    "PointingPerson": Handshape.INDEX,
    "PointingPlace": Handshape.INDEX,
    "PointingSelf": Handshape.INDEX,
    "RaisedIndexfinger": Handshape.INDEX,
    "Cup": Handshape.CUPPED,
    "FingerRing": Handshape.RING,
    "Stop": Handshape.OPEN_FLAT,
    "Chop": Handshape.OPEN_FLAT,
    "Count": Handshape.OPEN_SPREAD,
}


def position(
    height: Height = Height.CHEST,
    distance: Distance = Distance.NORMAL,
    radial: Radial = Radial.FRONT,
    inclination: Inclination = Inclination.NORMAL,
    hand_separation: float | None = None,
) -> Position:
    return Position(
        height=height,
        distance=distance,
        radial=radial,
        inclination=inclination,
        hand_separation=hand_separation,
    )


def gesture(
    lexeme: str,
    stroke_end_s: float,
    *,
    handedness: Handedness = Handedness.RH,
    stroke_s: float = 0.4,
    count: int = 1,
    after_stroke_s: float = 0.35,
    hold_s: float = 0.0,
    start: Position | None = None,
    end: Position | None = None,
    trajectory: Trajectory = Trajectory.STRAIGHT,
    handshape: Handshape | None = None,
    start_s: float | None = None,
) -> Gesture:
    """A prep+stroke(+hold) gesture whose main stroke ends at `stroke_end_s`; it starts at
    `start_s` (default: 0.4 s before the stroke)."""
    start = start or position(Height.ABDOMEN, Distance.CLOSE, Radial.FRONT)
    end = end or position(Height.CHEST, Distance.NORMAL, Radial.FRONT)
    after = tuple(stroke_end_s + after_stroke_s * (i + 1) for i in range(count - 1))
    last = after[-1] if after else stroke_end_s
    hold = Hold(start=last, duration=hold_s) if hold_s > 0 else None
    return Gesture(
        lexeme=lexeme,
        handedness=handedness,
        handshape=handshape or DEMO_HANDSHAPES.get(lexeme, Handshape.OPEN_RELAXED),
        phase_structure=PhaseStructure.PREP_STROKE_HOLD if hold else PhaseStructure.PREP_STROKE,
        start=max(0.0, stroke_end_s - stroke_s - 0.4) if start_s is None else start_s,
        end=last + hold_s,
        stroke=Stroke(
            end=stroke_end_s,
            duration=stroke_s,
            count=count,
            after_stroke_ends=after,
            trajectory=trajectory,
            start_position=start,
            end_position=end,
        ),
        hold=hold,
    )


def script_of(
    units: list[tuple[list[Gesture], RestPose, float]],
    *,
    duration_s: float | None = None,
    body: tuple[RotationEvent, ...] = (),
    head: tuple[RotationEvent, ...] = (),
    speaker: str = "default",
) -> GestureScript:
    """A script from (gestures, rest pose, retraction start) triples."""
    built = tuple(
        GestureUnit(gestures=tuple(gs), retraction=Retraction(pose=pose, start=retract_s))
        for gs, pose, retract_s in units
    )
    end = max((u.retraction.start for u in built), default=0.0) + 1.0
    return GestureScript(
        speaker=speaker,
        generator=Generator(name="animator-demo", version="1", seed=0),
        duration=duration_s if duration_s is not None else end,
        body_rotations=body,
        head_rotations=head,
        units=built,
    )


def single_gesture_script(
    lexeme: str,
    *,
    handedness: Handedness = Handedness.RH,
    count: int = 1,
    start: Position | None = None,
    end: Position | None = None,
    trajectory: Trajectory = Trajectory.STRAIGHT,
    stroke_s: float = 0.5,
    rest: RestPose = RestPose.AT_SIDE,
) -> GestureScript:
    """One gesture: prep from rest, stroke ending at 1.6 s, a short hold, retraction."""
    g = gesture(
        lexeme, 1.6, handedness=handedness, stroke_s=stroke_s, count=count, start=start,
        end=end, trajectory=trajectory, hold_s=0.3,
    )  # fmt: skip
    return script_of([([g], rest, g.end)])


_LEXEME_CYCLE = (
    ("Cup", Handedness.BOTH), ("PointingAbstract", Handedness.RH), ("Shrug", Handedness.BOTH),
    ("Beat", Handedness.RH), ("Progressive", Handedness.BOTH), ("Dismiss", Handedness.BOTH),
    ("Wipe", Handedness.BOTH), ("Calm", Handedness.BOTH), ("RaisedIndexfinger", Handedness.LH),
    ("Fist", Handedness.RH), ("Frame", Handedness.BOTH), ("Umbrella", Handedness.LH),
    ("FlingDown", Handedness.RH), ("HandClap", Handedness.BOTH), ("Eruptive", Handedness.BOTH),
    ("PointingPerson", Handedness.RH), ("Chop", Handedness.RH), ("Sweep", Handedness.LH),
    ("Regressive", Handedness.RH), ("WeighOptions", Handedness.BOTH), ("Doubt", Handedness.RH),
    ("Stop", Handedness.LH), ("Count", Handedness.RH), ("Measure", Handedness.BOTH),
    ("FingerRing", Handedness.RH),
)  # fmt: skip
_POSITIONS = (
    (position(Height.ABDOMEN, Distance.CLOSE, Radial.FRONT),
     position(Height.CHEST, Distance.NORMAL, Radial.FRONT)),
    (position(Height.CHEST, Distance.CLOSE, Radial.FRONT),
     position(Height.SHOULDER, Distance.NORMAL, Radial.SIDE)),
    (position(Height.CHEST, Distance.NORMAL, Radial.INWARD),
     position(Height.CHEST, Distance.NORMAL, Radial.OUT)),
    (position(Height.SHOULDER, Distance.CLOSE, Radial.FRONT),
     position(Height.ABDOMEN, Distance.NORMAL, Radial.FRONT)),
)  # fmt: skip


def dense_script(
    duration_s: float = 58.0, units: int = 8, gestures: int = 25, speaker: str = "default"
) -> GestureScript:
    """A script of `gestures` gestures in `units` units over `duration_s` seconds."""
    per_unit = [gestures // units + (1 if u < gestures % units else 0) for u in range(units)]
    unit_span = duration_s / units
    built: list[tuple[list[Gesture], RestPose, float]] = []
    k = 0
    rests = (RestPose.AT_SIDE, RestPose.CLASPED, RestPose.AT_SIDE, RestPose.IN_POCKETS)
    for u, n in enumerate(per_unit):
        t = u * unit_span + 1.2
        gs: list[Gesture] = []
        for _ in range(n):
            lexeme, hands = _LEXEME_CYCLE[k % len(_LEXEME_CYCLE)]
            start, end = _POSITIONS[k % len(_POSITIONS)]
            count = 3 if lexeme in ("Progressive", "Regressive") else (2 if k % 3 == 0 else 1)
            g = gesture(
                lexeme, t + 0.5, handedness=hands, stroke_s=0.45, count=count, start=start,
                end=end, hold_s=0.25 if k % 2 else 0.0,
                trajectory=Trajectory.CURVED if k % 4 == 1 else Trajectory.STRAIGHT,
            )  # fmt: skip
            gs.append(g)
            t = g.end + 0.45
            k += 1
        built.append((gs, rests[u % len(rests)], gs[-1].end))
    directions = (RotationDirection.LEFT, RotationDirection.FRONT, RotationDirection.RIGHT,
                  RotationDirection.FRONT)  # fmt: skip
    body = tuple(
        RotationEvent(direction=directions[i % 4], start=2.0 + i * duration_s / 10)
        for i in range(10)
    )
    gaze = (RotationDirection.LEFT_FRONT, RotationDirection.RIGHT, RotationDirection.FRONT,
            RotationDirection.LEFT, RotationDirection.RIGHT_FRONT)  # fmt: skip
    head = tuple(
        RotationEvent(direction=gaze[i % 5], start=1.7 + i * duration_s / 24) for i in range(24)
    )
    return script_of(built, duration_s=duration_s, body=body, head=head, speaker=speaker)


def with_hands(script: GestureScript, hands: tuple[Handedness, ...]) -> GestureScript:
    """`script` with its gestures' handedness set to `hands` in turn, gesture k of each unit
    taking `hands[k % len(hands)]`."""
    data = script.model_dump()
    for unit in data["units"]:
        for k, g in enumerate(unit["gestures"]):
            g["handedness"] = hands[k % len(hands)].value
    return GestureScript.model_validate(data)
