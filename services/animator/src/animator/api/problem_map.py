"""How the animator's HTTP layer presents its core's errors: status and title per class.

The core (`animator.character`, `animator.lexicon`, `animator.planning`, `animator.sim`) raises
`DomainError`s that carry no HTTP status; this table is the one place that gives them one. The
nearest mapped class of an error's MRO wins.
"""

from __future__ import annotations

from typing import Final

from animator.character.avatar_store import AvatarExistsError
from animator.character.character import CharacterError, UnknownCharacterError
from animator.character.mannequin import NoMannequinError
from animator.character.vrm_document import AvatarError
from animator.face.segments import FaceInputError
from animator.lexicon.animation_lexicon import LexiconError, UnknownLexemeError
from animator.planning.errors import ScriptRealizationError
from animator.sim.errors import (
    ClipTooLongError,
    DynamicSimulationError,
    GainTableError,
    SimulationError,
    TrackShapeError,
)
from service_common.problems import ProblemKind, ProblemMap

ANIMATOR_PROBLEMS: Final[ProblemMap] = {
    # Shipped data that does not load is the server's fault.
    CharacterError: ProblemKind(500, "Character Error"),
    UnknownCharacterError: ProblemKind(404, "Not Found"),
    LexiconError: ProblemKind(500, "Animation Lexicon Error"),
    UnknownLexemeError: ProblemKind(404, "Not Found"),
    # A script the contract accepts but this animator cannot animate.
    ScriptRealizationError: ProblemKind(422, "Script Cannot Be Animated"),
    # Uploaded avatars (VRM 1.0): unusable files, taken ids, previews they cannot have.
    AvatarError: ProblemKind(422, "Unusable Avatar"),
    AvatarExistsError: ProblemKind(409, "Conflict"),
    NoMannequinError: ProblemKind(422, "No Preview For This Avatar"),
    # Phonemes the face cannot shape (times, symbols).
    FaceInputError: ProblemKind(422, "Face Cannot Be Animated"),
    # The MuJoCo realization (§6.6).
    SimulationError: ProblemKind(500, "Simulation Error"),
    DynamicSimulationError: ProblemKind(422, "Dynamic Simulation Diverged"),
    ClipTooLongError: ProblemKind(413, "Clip Too Long For Simulation"),
    GainTableError: ProblemKind(500, "Gain Table Error"),
    TrackShapeError: ProblemKind(500, "Invalid Control Targets"),
}
"""Every animator core error class and the problem it becomes."""
