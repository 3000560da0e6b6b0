"""Speech to script in one call: plan (`nova.planner`, §5), then write it out (`nova.script`, §5.3).

The two stages are separate packages that never import each other upwards: the planner knows
nothing of the script, the script reads the planner's trace. This module sits above both.
"""

from __future__ import annotations

from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech
from nova.planner.analysis import Analyzer
from nova.planner.generate import plan
from nova.planner.options import DEFAULT_OPTIONS, GenerationOptions
from nova.script.assemble import assemble_script


def generate_script(
    speech: TaggedSpeech,
    profile: GestureProfile,
    analyzer: Analyzer,
    *,
    seed: int,
    options: GenerationOptions = DEFAULT_OPTIONS,
) -> GestureScript:
    """The GestureScript of `speech` in the style of `profile`.

    Raises what `nova.planner.generate.plan` raises (analyzer mismatch, profile mismatch, an
    unknown rotation rule set, an unsupported language).
    """
    trace = plan(speech, profile, analyzer, seed=seed, options=options)
    return assemble_script(trace, speaker=profile.speaker)
