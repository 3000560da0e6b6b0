"""NOVA gesture generation (§5): from tagged speech to a speaker-specific gesture plan.

    plan(speech, profile, analyzer, seed=, options=) -> GenerationTrace: every stage's output
    GenerationOptions: the paper's constants as per-request defaults              (options)

The script is written from the trace by `nova.script`; `nova.pipeline.generate_script` runs both.

Stages, one module each: graph (§5.1), creation (§5.2.1), selection, handedness, handshape
(§5.2.2), units (§5.2.3), unit_planning (§5.2.4), rotations (§5.3). Errors are drawn in
`nova.planner.errors`. Nothing is loaded at import time.
"""

from nova.planner.errors import (
    AnalysisMismatchError,
    PlannerDataError,
    PlanningError,
    ProfileMismatchError,
    UnknownRuleSetError,
)
from nova.planner.generate import GenerationTrace, plan
from nova.planner.options import DEFAULT_OPTIONS, GenerationOptions

__all__ = [
    "DEFAULT_OPTIONS",
    "AnalysisMismatchError",
    "GenerationOptions",
    "GenerationTrace",
    "PlannerDataError",
    "PlanningError",
    "ProfileMismatchError",
    "UnknownRuleSetError",
    "plan",
]
