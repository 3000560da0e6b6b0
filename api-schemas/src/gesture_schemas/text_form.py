"""The text form of a gesture script, as in the appendix of Neff et al. (2008).

    render_text_script(script) -> str
    parse_text_script(text, *, speaker=None, generator=None, language=None, duration=None)
        -> GestureScript          raises TextScriptError(line_no, message)

The layout is the paper's::

    BEGIN_BODY_ROTATIONS
      ROTATE_BODY right 10.073230361
    END_BODY_ROTATIONS
    BEGIN_HEAD_ROTATIONS
      ROTATE_HEAD right 9.673230361
    END_HEAD_ROTATIONS
    #-----
    BEGIN_G_UNIT
      BEGIN_GESTURE
        # start time = 8.704
        # Triggered by: "civil war" AGGRESSION 10.473 - 11.188
        lexeme=Fist # from sample 32 (random)
        handedness=2H
        handshape=fist
        type=prep+stroke+hold
        stroke.trajectory=straight
        hold.time.duration=0.4880431763966211
        stroke.time.duration=0.6936347179353073
        stroke.time.end=9.897439842000004 # offset -1.291
        stroke.number=3
        mstroke.0.time.end=10.485929679
        mstroke.1.time.end=10.88846035
        stroke.position.start.2h_distance=0.6537408296950502
        stroke.position.start.height=shoulder
        ...
        # end time = 11.377
      END_GESTURE
      RETRACT_GESTURE pose=at-side
    END_G_UNIT

Everything after `#` on a line is a comment. Comments that the paper uses to carry data are
read back: `# start time = T` and `# end time = T` (gesture start and end), `# Triggered by:
"words" TAG start - end` (trigger words, semantic tag and times), `# sync'd with KIND words
"words"` (KIND `lexical-affiliate` or `focus`; the paper's `Init` means focus), `# from sample
N (choice)` after `lexeme=`, `# offset X` after `stroke.time.end=`, and `# start time = T` after
`RETRACT_GESTURE`. Decimal commas in comments (the paper's "8,704") are read as points.

Beyond the paper, so that render -> parse reproduces a script exactly: floats are written with
`repr` precision; `hold.time.start=` and `hold.position.*=` give an independent hold's start and
position; header comments before the first block carry the script fields (`# speaker = "jl"`,
`# generator = {...}`, `# language`, `# duration`, `# timing_source`, `# schema_version`, one
`# word = {...}` per word (with its phonemes, contract 1.1), `# face = {...}` (the 1.1 face
plan, which the paper's text form has no place for), all JSON); and `# provenance.FIELD =
JSON` carries provenance that the paper's comments cannot (source, scores, note, or a field
whose companions are absent).

Reading is strict about structure and keys (unknown keys, duplicates, missing required data and
invalid values are errors naming the line) and lenient about what the paper's own snippet
contains: a line `...` (its elision mark) is skipped, and value aliases (`belly` for Table III's
`abdomen`; spaces or underscores for hyphens) are accepted. When a header field is absent the
keyword arguments of `parse_text_script` supply it; given keyword arguments override the header.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Final, TypeVar

from pydantic import BaseModel, ValidationError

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
from gesture_schemas.face import FacePlan
from gesture_schemas.position import Position
from gesture_schemas.script import (
    Generator,
    Gesture,
    GestureScript,
    GestureUnit,
    Hold,
    Provenance,
    Retraction,
    RotationEvent,
    SelectionScores,
    Stroke,
)
from gesture_schemas.speech import Word

TEXT_SCRIPT_MEDIA_TYPE: Final = "text/x-gesture-script"
"""Media type of the text form."""

VALUE_ALIASES: Final[Mapping[str, Mapping[str, str]]] = {
    "height": {"belly": "abdomen", "stomach": "abdomen", "waist": "belt"},
    "sync": {"init": "focus", "lexical-affiliate": "lexical-affiliate", "focus": "focus"},
}
"""Accepted spellings by field, beyond the contract's (the paper writes 'belly')."""

DEFAULT_GENERATOR: Final = Generator(name="text-script", version="unknown")
"""Generator of a parsed script whose text names none."""

_INDENT = "  "
_SEPARATOR = "#-----"
_ELISION = "..."
_POSITION_FIELDS = ("2h_distance", "height", "distance", "radial", "inclination")
_PROVENANCE_FIELDS = tuple(Provenance.model_fields)
_HEADER_FIELDS = (
    "schema_version",
    "speaker",
    "generator",
    "language",
    "duration",
    "timing_source",
    "face",
)


class TextScriptError(ValueError):
    """The text is not a valid gesture script; `line_no` (1-based) names the line."""

    def __init__(self, line_no: int, message: str) -> None:
        self.line_no = line_no
        self.message = message
        super().__init__(f"line {line_no}: {message}")


# ----------------------------------------------------------------------------------- render


def _num(value: float) -> str:
    return repr(float(value))


def _json(value: Any) -> str:
    return json.dumps(value, ensure_ascii=False, sort_keys=True)


def _position_lines(prefix: str, position: Position) -> list[str]:
    lines = []
    if position.hand_separation is not None:
        lines.append(f"{prefix}.2h_distance={_num(position.hand_separation)}")
    lines += [
        f"{prefix}.height={position.height.value}",
        f"{prefix}.distance={position.distance.value}",
        f"{prefix}.radial={position.radial.value}",
        f"{prefix}.inclination={position.inclination.value}",
    ]
    return lines


_TAG_TOKEN = re.compile(r"^\S+$")


def _gesture_lines(gesture: Gesture) -> list[str]:
    prov = gesture.provenance
    covered: set[str] = set()
    lines = [f"# start time = {_num(gesture.start)}"]
    trigger = (prov.trigger_words, prov.semantic_tag, prov.trigger_start, prov.trigger_end)
    if all(v is not None for v in trigger) and _TAG_TOKEN.match(prov.semantic_tag or ""):
        lines.append(
            f"# Triggered by: {_json(prov.trigger_words)} {prov.semantic_tag} "
            f"{_num(prov.trigger_start or 0.0)} - {_num(prov.trigger_end or 0.0)}"
        )
        covered |= {"trigger_words", "semantic_tag", "trigger_start", "trigger_end"}
    if prov.sync is not None and prov.sync_words is not None:
        lines.append(f"# sync'd with {prov.sync} words {_json(prov.sync_words)}")
        covered |= {"sync", "sync_words"}
    lexeme_line = f"lexeme={gesture.lexeme}"
    if prov.sample is not None:
        choice = f" ({prov.sample_choice})" if prov.sample_choice is not None else ""
        lexeme_line += f" # from sample {prov.sample}{choice}"
        covered |= {"sample", "sample_choice"} if choice else {"sample"}
    lines += [
        lexeme_line,
        f"handedness={gesture.handedness.value}",
        f"handshape={gesture.handshape.value}",
        f"type={gesture.phase_structure.value}",
    ]
    stroke, hold = gesture.stroke, gesture.hold
    if stroke is not None:
        lines.append(f"# total stroke duration = {_num(stroke.last_end - stroke.start)}")
        trajectory = f"stroke.trajectory={stroke.trajectory.value}"
        if prov.sample is not None:
            trajectory += f" # from sample {prov.sample}"
        lines.append(trajectory)
    if hold is not None:
        lines.append(f"hold.time.duration={_num(hold.duration)}")
        lines.append(f"hold.time.start={_num(hold.start)}")
        if hold.position is not None:
            lines += _position_lines("hold.position", hold.position)
    if stroke is not None:
        lines.append(f"stroke.time.duration={_num(stroke.duration)}")
        end_line = f"stroke.time.end={_num(stroke.end)}"
        if prov.stroke_end_offset is not None:
            end_line += f" # offset {_num(prov.stroke_end_offset)}"
            covered.add("stroke_end_offset")
        lines.append(end_line)
        lines.append(f"stroke.number={stroke.count}")
        lines += [f"mstroke.{k}.time.end={_num(t)}" for k, t in enumerate(stroke.after_stroke_ends)]
        lines += _position_lines("stroke.position.start", stroke.start_position)
        lines += _position_lines("stroke.position.end", stroke.end_position)
    defaults = Provenance()
    for name in _PROVENANCE_FIELDS:
        value = getattr(prov, name)
        if name in covered or value == getattr(defaults, name):
            continue
        if isinstance(value, SelectionScores):
            value = value.model_dump(mode="json", exclude_none=True)
        lines.append(f"# provenance.{name} = {_json(value)}")
    lines.append(f"# end time = {_num(gesture.end)}")
    return lines


def render_text_script(script: GestureScript) -> str:
    """The text form of `script` (module docstring); ends with a newline."""
    out = [
        f"# schema_version = {_json(script.schema_version)}",
        f"# speaker = {_json(script.speaker)}",
        f"# generator = {_json(script.generator.model_dump(mode='json'))}",
    ]
    if script.language is not None:
        out.append(f"# language = {_json(script.language)}")
    out.append(f"# duration = {_num(script.duration)}")
    out.append(f"# timing_source = {_json(script.timing_source)}")
    out += [f"# word = {_json(word.model_dump(mode='json'))}" for word in script.words]
    if script.face is not None:
        out.append(f"# face = {_json(script.face.model_dump(mode='json'))}")
    out += ["", "BEGIN_BODY_ROTATIONS"]
    out += [
        f"{_INDENT}ROTATE_BODY {e.direction.value} {_num(e.start)}" for e in script.body_rotations
    ]
    out += ["END_BODY_ROTATIONS", "", "BEGIN_HEAD_ROTATIONS"]
    out += [
        f"{_INDENT}ROTATE_HEAD {e.direction.value} {_num(e.start)}" for e in script.head_rotations
    ]
    out += ["END_HEAD_ROTATIONS", ""]
    for unit in script.units:
        out += [_SEPARATOR, "BEGIN_G_UNIT"]
        for gesture in unit.gestures:
            out.append(f"{_INDENT}BEGIN_GESTURE")
            out += [f"{_INDENT * 2}{line}" for line in _gesture_lines(gesture)]
            out += [f"{_INDENT}END_GESTURE", ""]
        retraction = unit.retraction
        out.append(
            f"{_INDENT}RETRACT_GESTURE pose={retraction.pose.value} "
            f"# start time = {_num(retraction.start)}"
        )
        out += ["END_G_UNIT", ""]
    return "\n".join(out).rstrip("\n") + "\n"


# ------------------------------------------------------------------------------------ parse

_E = TypeVar("_E", bound=StrEnum)
_COMMENT_NUMBER = r"-?\d+(?:[.,]\d+)?(?:[eE][-+]?\d+)?"
_JSON_STRING = r'"(?:[^"\\]|\\.)*"'
_TIME_COMMENT = re.compile(rf"^(start|end) time\s*=\s*({_COMMENT_NUMBER})$")
_TRIGGER_COMMENT = re.compile(
    rf"^Triggered by:\s*({_JSON_STRING})\s+(\S+)\s+({_COMMENT_NUMBER})\s*-\s*({_COMMENT_NUMBER})"
    r"(?:\s+\[[^\]]*\])?$"
)
_SYNC_COMMENT = re.compile(rf"^sync'?d with\s+(\S+)\s+words\s+({_JSON_STRING})$")
_SAMPLE_COMMENT = re.compile(r"^from sample\s+(\d+)(?:\s*\(([^)]*)\))?$")
_OFFSET_COMMENT = re.compile(rf"^offset\s+({_COMMENT_NUMBER})$")
_PROVENANCE_COMMENT = re.compile(r"^provenance\.([a-z_]+)\s*=\s*(.+)$")
_HEADER_COMMENT = re.compile(r"^([a-z_]+)\s*=\s*(.+)$")
_MSTROKE_KEY = re.compile(r"^mstroke\.(\d+)\.time\.end$")
_ROTATE = re.compile(r"^ROTATE_(BODY|HEAD)\s+(\S+)\s+(\S+)$")
_RETRACT = re.compile(r"^RETRACT_GESTURE\s+pose\s*=\s*(\S+)$")
_BLOCK_WORDS = ("BEGIN_", "END_", "RETRACT_GESTURE", "ROTATE_")

_GESTURE_KEYS = frozenset(
    {
        "lexeme",
        "handedness",
        "handshape",
        "type",
        "stroke.trajectory",
        "stroke.time.duration",
        "stroke.time.end",
        "stroke.number",
        "hold.time.duration",
        "hold.time.start",
        *(
            f"{prefix}.{name}"
            for prefix in ("stroke.position.start", "stroke.position.end", "hold.position")
            for name in _POSITION_FIELDS
        ),
    }
)


def _comment_number(text: str) -> float:
    """A number of a comment; the paper writes decimal commas ("8,704")."""
    return float(text.replace(",", "."))


def _split_comment(line: str) -> tuple[str, str | None]:
    """(content, comment) of a line; comment without the `#` and stripped, or None."""
    content, hash_mark, comment = line.partition("#")
    return content.strip(), (comment.strip() if hash_mark else None)


def _enum_value(enum: type[_E], raw: str, line_no: int, what: str) -> _E:
    value = raw.strip().lower().replace("_", "-").replace(" ", "-")
    value = VALUE_ALIASES.get(what, {}).get(value, value)
    for member in enum:
        if member.value.lower() == value:
            return member
    valid = ", ".join(member.value for member in enum)
    raise TextScriptError(line_no, f"{what} {raw.strip()!r} is not valid; valid values: {valid}")


def _float_value(raw: str, line_no: int, what: str) -> float:
    try:
        value = float(raw)
    except ValueError:
        raise TextScriptError(line_no, f"{what} must be a number, got {raw!r}") from None
    if not math.isfinite(value):
        raise TextScriptError(line_no, f"{what} must be finite, got {raw!r}")
    return value


def _int_value(raw: str, line_no: int, what: str) -> int:
    try:
        return int(raw)
    except ValueError:
        raise TextScriptError(line_no, f"{what} must be an integer, got {raw!r}") from None


def _json_value(raw: str, line_no: int, what: str) -> Any:
    try:
        return json.loads(raw)
    except json.JSONDecodeError as error:
        raise TextScriptError(line_no, f"{what} is not valid JSON: {error.msg}") from None


def _validation_message(error: ValidationError) -> str:
    parts = []
    for item in error.errors()[:3]:
        where = ".".join(str(p) for p in item["loc"])
        message = str(item["msg"]).removeprefix("Value error, ")
        parts.append(f"{where}: {message}" if where else message)
    return "; ".join(parts)


_M = TypeVar("_M", bound=BaseModel)


def _build(line_no: int, what: str, model: type[_M], data: Mapping[str, Any]) -> _M:
    """`model` validated from `data`; a validation error becomes a TextScriptError."""
    try:
        return model.model_validate(dict(data))
    except ValidationError as error:
        raise TextScriptError(line_no, f"invalid {what}: {_validation_message(error)}") from None


@dataclass
class _GestureText:
    """What one BEGIN_GESTURE .. END_GESTURE block said, with the line of each key."""

    begin_line: int
    values: dict[str, tuple[str, int]] = field(default_factory=dict)
    after_strokes: dict[int, tuple[float, int]] = field(default_factory=dict)
    start_s: float | None = None
    end_s: float | None = None
    provenance: dict[str, Any] = field(default_factory=dict)

    def set(self, key: str, value: str, line_no: int) -> None:
        if key in self.values:
            raise TextScriptError(
                line_no, f"{key} given twice (first on line {self.values[key][1]})"
            )
        self.values[key] = (value, line_no)

    def set_provenance(self, name: str, value: Any, line_no: int) -> None:
        if name in self.provenance:
            raise TextScriptError(line_no, f"provenance {name} given twice")
        self.provenance[name] = value

    def has_prefix(self, prefix: str) -> bool:
        return any(key.startswith(prefix) for key in self.values)

    def required(self, key: str, end_line: int) -> tuple[str, int]:
        if key not in self.values:
            raise TextScriptError(end_line, f"gesture from line {self.begin_line} has no {key}=")
        return self.values[key]

    def position(self, prefix: str, end_line: int) -> Position | None:
        if not self.has_prefix(prefix + "."):
            return None
        height, h_line = self.required(f"{prefix}.height", end_line)
        distance, d_line = self.required(f"{prefix}.distance", end_line)
        radial, r_line = self.required(f"{prefix}.radial", end_line)
        fields: dict[str, Any] = {
            "height": _enum_value(Height, height, h_line, "height"),
            "distance": _enum_value(Distance, distance, d_line, "distance"),
            "radial": _enum_value(Radial, radial, r_line, "radial"),
        }
        if f"{prefix}.inclination" in self.values:
            raw, line = self.values[f"{prefix}.inclination"]
            fields["inclination"] = _enum_value(Inclination, raw, line, "inclination")
        if f"{prefix}.2h_distance" in self.values:
            raw, line = self.values[f"{prefix}.2h_distance"]
            fields["hand_separation"] = _float_value(raw, line, "2h_distance")
        return _build(h_line, prefix, Position, fields)

    def read_comment(self, comment: str, key: str | None, line_no: int) -> None:
        """Take the data a comment carries (module docstring); ignore any other comment."""
        if key == "lexeme" and (m := _SAMPLE_COMMENT.match(comment)):
            self.set_provenance("sample", int(m.group(1)), line_no)
            if m.group(2):
                self.set_provenance("sample_choice", m.group(2).strip(), line_no)
        elif key == "stroke.time.end" and (m := _OFFSET_COMMENT.match(comment)):
            self.set_provenance("stroke_end_offset", _comment_number(m.group(1)), line_no)
        elif key is not None:
            return
        elif m := _TIME_COMMENT.match(comment):
            value = _comment_number(m.group(2))
            if m.group(1) == "start":
                self.start_s = value
            else:
                self.end_s = value
        elif m := _TRIGGER_COMMENT.match(comment):
            self.set_provenance(
                "trigger_words", _json_value(m.group(1), line_no, "trigger"), line_no
            )
            self.set_provenance("semantic_tag", m.group(2), line_no)
            self.set_provenance("trigger_start", _comment_number(m.group(3)), line_no)
            self.set_provenance("trigger_end", _comment_number(m.group(4)), line_no)
        elif m := _SYNC_COMMENT.match(comment):
            kind = m.group(1).lower()
            sync = VALUE_ALIASES["sync"].get(kind)
            if sync is None:
                raise TextScriptError(
                    line_no, f"sync kind {m.group(1)!r} is not lexical-affiliate or focus"
                )
            self.set_provenance("sync", sync, line_no)
            self.set_provenance("sync_words", _json_value(m.group(2), line_no, "words"), line_no)
        elif m := _PROVENANCE_COMMENT.match(comment):
            name = m.group(1)
            if name not in _PROVENANCE_FIELDS:
                raise TextScriptError(
                    line_no,
                    f"unknown provenance field {name!r}; known: {', '.join(_PROVENANCE_FIELDS)}",
                )
            self.set_provenance(name, _json_value(m.group(2), line_no, name), line_no)

    def gesture(self, end_line: int) -> Gesture:
        lexeme, _ = self.required("lexeme", end_line)
        hand_raw, hand_line = self.required("handedness", end_line)
        shape_raw, shape_line = self.required("handshape", end_line)
        type_raw, type_line = self.required("type", end_line)
        structure = _enum_value(PhaseStructure, type_raw, type_line, "type")
        if self.after_strokes and not structure.has_stroke:
            raise TextScriptError(end_line, f"type {structure.value} has no stroke but mstroke.*")
        stroke = self._stroke(end_line) if structure.has_stroke else None
        hold = self._hold(structure, stroke, end_line) if structure.has_hold else None
        if not structure.has_stroke and self.has_prefix("stroke.time."):
            raise TextScriptError(end_line, f"type {structure.value} has no stroke but stroke.time")
        if not structure.has_hold and self.has_prefix("hold."):
            raise TextScriptError(end_line, f"type {structure.value} has no hold but hold.*")
        start = self.start_s
        if start is None:
            start = stroke.start if stroke is not None else hold.start if hold is not None else 0.0
        end = self.end_s
        if end is None:
            if hold is not None:
                end = hold.start + hold.duration
            else:
                end = stroke.last_end if stroke is not None else start
        provenance = dict(self.provenance)
        if "scores" in provenance and isinstance(provenance["scores"], dict):
            scores = provenance["scores"]
            provenance["scores"] = _build(end_line, "provenance scores", SelectionScores, scores)
        return _build(
            self.begin_line,
            f"gesture (lines {self.begin_line}-{end_line})",
            Gesture,
            {
                "lexeme": lexeme,
                "handedness": _enum_value(Handedness, hand_raw, hand_line, "handedness"),
                "handshape": _enum_value(Handshape, shape_raw, shape_line, "handshape"),
                "phase_structure": structure,
                "start": start,
                "end": end,
                "stroke": stroke,
                "hold": hold,
                "provenance": _build(end_line, "provenance", Provenance, provenance),
            },
        )

    def _stroke(self, end_line: int) -> Stroke:
        end_raw, end_at = self.required("stroke.time.end", end_line)
        duration_raw, duration_at = self.required("stroke.time.duration", end_line)
        ordinals = sorted(self.after_strokes)
        if ordinals != list(range(len(ordinals))):
            raise TextScriptError(
                end_line, f"mstroke indices must be 0, 1, 2, ... without gaps; got {ordinals}"
            )
        after = tuple(self.after_strokes[k][0] for k in ordinals)
        count = 1 + len(after)
        if "stroke.number" in self.values:
            raw, line = self.values["stroke.number"]
            count = _int_value(raw, line, "stroke.number")
        trajectory = Trajectory.STRAIGHT
        if "stroke.trajectory" in self.values:
            raw, line = self.values["stroke.trajectory"]
            trajectory = _enum_value(Trajectory, raw, line, "trajectory")
        start_position = self.position("stroke.position.start", end_line)
        if start_position is None:
            raise TextScriptError(
                end_line, f"gesture from line {self.begin_line} has no stroke.position.start.*"
            )
        end_position = self.position("stroke.position.end", end_line) or start_position
        return _build(
            end_at,
            "stroke",
            Stroke,
            {
                "end": _float_value(end_raw, end_at, "stroke.time.end"),
                "duration": _float_value(duration_raw, duration_at, "stroke.time.duration"),
                "count": count,
                "after_stroke_ends": after,
                "trajectory": trajectory,
                "start_position": start_position,
                "end_position": end_position,
            },
        )

    def _hold(self, structure: PhaseStructure, stroke: Stroke | None, end_line: int) -> Hold:
        duration_raw, duration_at = self.required("hold.time.duration", end_line)
        duration = _float_value(duration_raw, duration_at, "hold.time.duration")
        if "hold.time.start" in self.values:
            raw, line = self.values["hold.time.start"]
            start = _float_value(raw, line, "hold.time.start")
        elif stroke is not None:
            start = stroke.last_end
        elif self.end_s is not None:
            start = self.end_s - duration
        else:
            raise TextScriptError(
                end_line, "an independent hold needs hold.time.start= or a '# end time' comment"
            )
        position = None
        if not structure.has_stroke:
            # The paper gives an h-gesture's location as the "gesture start location".
            position = self.position("hold.position", end_line) or self.position(
                "stroke.position.start", end_line
            )
            if position is None:
                raise TextScriptError(end_line, "an independent hold needs hold.position.*")
        elif self.has_prefix("hold.position."):
            raise TextScriptError(end_line, "hold.position.* only belongs to prep+hold gestures")
        return _build(
            duration_at, "hold", Hold, {"start": start, "duration": duration, "position": position}
        )


@dataclass
class _UnitText:
    begin_line: int
    gestures: list[Gesture] = field(default_factory=list)
    retraction: tuple[RestPose, float | None, int] | None = None


def parse_text_script(
    text: str,
    *,
    speaker: str | None = None,
    generator: Generator | None = None,
    language: str | None = None,
    duration: float | None = None,
) -> GestureScript:
    """The GestureScript written in `text` (module docstring).

    Raises:
        TextScriptError: the text is malformed or describes an invalid script; names the line.
    """
    header: dict[str, tuple[Any, int]] = {}
    words: list[Word] = []
    body: list[RotationEvent] = []
    head: list[RotationEvent] = []
    units: list[GestureUnit] = []
    block: str | None = None
    block_line = 0
    unit: _UnitText | None = None
    gesture: _GestureText | None = None
    lines = text.splitlines()

    for line_no, raw_line in enumerate(lines, start=1):
        content, comment = _split_comment(raw_line)
        if content == _ELISION or (not content and comment is None):
            continue
        if gesture is not None:
            if content == "END_GESTURE":
                assert unit is not None
                unit.gestures.append(gesture.gesture(line_no))
                gesture = None
                continue
            key: str | None = None
            if content.startswith(_BLOCK_WORDS):
                raise TextScriptError(
                    line_no,
                    f"expected key=value or END_GESTURE, got {content!r}: the gesture from line "
                    f"{gesture.begin_line} is not closed",
                )
            if content:
                key, equals, value = content.partition("=")
                key, value = key.strip(), value.strip()
                if not equals or not value:
                    raise TextScriptError(
                        line_no, f"expected key=value or END_GESTURE, got {content!r}"
                    )
                if m := _MSTROKE_KEY.match(key):
                    ordinal = int(m.group(1))
                    if ordinal in gesture.after_strokes:
                        raise TextScriptError(line_no, f"{key} given twice")
                    gesture.after_strokes[ordinal] = (_float_value(value, line_no, key), line_no)
                elif key in _GESTURE_KEYS:
                    gesture.set(key, value, line_no)
                else:
                    raise TextScriptError(
                        line_no,
                        f"unknown key {key!r}; known keys: {', '.join(sorted(_GESTURE_KEYS))}, "
                        "mstroke.K.time.end",
                    )
            if comment is not None:
                gesture.read_comment(comment, key, line_no)
            continue
        if not content:
            if block is None and unit is None and comment is not None:
                _read_header(comment, line_no, header, words)
            continue
        if block is not None:
            if content == f"END_{block}_ROTATIONS":
                block = None
                continue
            m = _ROTATE.match(content)
            if m is None or m.group(1) != block:
                raise TextScriptError(
                    line_no,
                    f"expected 'ROTATE_{block} <direction> <time>' or END_{block}_ROTATIONS, "
                    f"got {content!r}",
                )
            direction = _enum_value(RotationDirection, m.group(2), line_no, "direction")
            time_s = _float_value(m.group(3), line_no, "rotation time")
            event = _build(
                line_no, "rotation", RotationEvent, {"direction": direction, "start": time_s}
            )
            (body if block == "BODY" else head).append(event)
            continue
        if unit is not None:
            if content == "BEGIN_GESTURE":
                if unit.retraction is not None:
                    raise TextScriptError(line_no, "BEGIN_GESTURE after RETRACT_GESTURE")
                gesture = _GestureText(line_no)
                continue
            if m := _RETRACT.match(content):
                if unit.retraction is not None:
                    raise TextScriptError(line_no, "a unit has one RETRACT_GESTURE")
                pose = _enum_value(RestPose, m.group(1), line_no, "pose")
                start = None
                if comment is not None and (t := _TIME_COMMENT.match(comment)):
                    start = _comment_number(t.group(2))
                unit.retraction = (pose, start, line_no)
                continue
            if content == "END_G_UNIT":
                units.append(_finish_unit(unit, line_no))
                unit = None
                continue
            raise TextScriptError(
                line_no, f"expected BEGIN_GESTURE, RETRACT_GESTURE or END_G_UNIT, got {content!r}"
            )
        if content in ("BEGIN_BODY_ROTATIONS", "BEGIN_HEAD_ROTATIONS"):
            block = content.split("_")[1]
            block_line = line_no
            continue
        if content == "BEGIN_G_UNIT":
            unit = _UnitText(line_no)
            continue
        raise TextScriptError(
            line_no,
            f"expected BEGIN_BODY_ROTATIONS, BEGIN_HEAD_ROTATIONS or BEGIN_G_UNIT, got {content!r}",
        )

    last = max(len(lines), 1)
    if gesture is not None:
        raise TextScriptError(last, f"BEGIN_GESTURE on line {gesture.begin_line} is not closed")
    if unit is not None:
        raise TextScriptError(last, f"BEGIN_G_UNIT on line {unit.begin_line} is not closed")
    if block is not None:
        raise TextScriptError(last, f"BEGIN_{block}_ROTATIONS on line {block_line} is not closed")
    return _script(header, words, body, head, units, speaker, generator, language, duration)


def _read_header(
    comment: str, line_no: int, header: dict[str, tuple[Any, int]], words: list[Word]
) -> None:
    m = _HEADER_COMMENT.match(comment)
    if m is None:
        return
    name, raw = m.group(1), m.group(2)
    if name == "word":
        value = _json_value(raw, line_no, "word")
        if not isinstance(value, dict):
            raise TextScriptError(line_no, "a word header must be a JSON object")
        words.append(_build(line_no, "word", Word, value))
    elif name in _HEADER_FIELDS:
        if name in header:
            raise TextScriptError(line_no, f"header {name} given twice")
        header[name] = (_json_value(raw, line_no, name), line_no)


def _finish_unit(unit: _UnitText, line_no: int) -> GestureUnit:
    if not unit.gestures:
        raise TextScriptError(line_no, f"the unit from line {unit.begin_line} has no gesture")
    if unit.retraction is None:
        raise TextScriptError(
            line_no, f"the unit from line {unit.begin_line} has no RETRACT_GESTURE pose=..."
        )
    pose, start, retract_line = unit.retraction
    retraction_start = unit.gestures[-1].end if start is None else start
    gestures = tuple(unit.gestures)
    return _build(
        unit.begin_line,
        f"unit (lines {unit.begin_line}-{line_no})",
        GestureUnit,
        {
            "gestures": gestures,
            "retraction": _build(
                retract_line, "retraction", Retraction, {"pose": pose, "start": retraction_start}
            ),
        },
    )


def _script(
    header: dict[str, tuple[Any, int]],
    words: list[Word],
    body: list[RotationEvent],
    head: list[RotationEvent],
    units: list[GestureUnit],
    speaker: str | None,
    generator: Generator | None,
    language: str | None,
    duration: float | None,
) -> GestureScript:
    def pick(name: str, given: Any) -> Any:
        if given is not None:
            return given
        return header[name][0] if name in header else None

    first_line = min((line for _, line in header.values()), default=1)
    chosen_speaker = pick("speaker", speaker)
    if chosen_speaker is None:
        raise TextScriptError(
            first_line, "no '# speaker = \"...\"' header and no speaker= argument"
        )
    chosen_generator = generator
    if chosen_generator is None and "generator" in header:
        raw, line = header["generator"]
        if not isinstance(raw, dict):
            raise TextScriptError(line, "the generator header must be a JSON object")
        chosen_generator = _build(line, "generator", Generator, raw)
    chosen_duration = pick("duration", duration)
    if chosen_duration is None:
        times = [e.start for e in (*body, *head)] + [w.end for w in words]
        times += [u.retraction.start for u in units]
        chosen_duration = max(times, default=0.0)
    fields: dict[str, Any] = {
        "speaker": chosen_speaker,
        "generator": chosen_generator or DEFAULT_GENERATOR,
        "language": pick("language", language),
        "duration": chosen_duration,
        "words": tuple(words),
        "body_rotations": tuple(body),
        "head_rotations": tuple(head),
        "units": tuple(units),
    }
    for name in ("schema_version", "timing_source"):
        if name in header:
            fields[name] = header[name][0]
    if "face" in header:
        raw, line = header["face"]
        if not isinstance(raw, dict):
            raise TextScriptError(line, "the face header must be a JSON object")
        fields["face"] = _build(line, "face", FacePlan, raw)
    return _build(first_line, "script", GestureScript, fields)
