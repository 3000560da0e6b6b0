"""Writing the generation graph out as a GestureScript v1 (§5.3): units, rotations, provenance.

assemble_script(trace, speaker=...) -> GestureScript     (assemble)
gesture_provenance(gesture, graph) -> Provenance                 (provenance)
request_seed(speaker, speech, options) -> int                    (seed)
"""

from nova.script.assemble import GENERATOR_NAME, assemble_script, generator_version
from nova.script.provenance import gesture_provenance
from nova.script.seed import MAX_SEED, request_seed

__all__ = [
    "GENERATOR_NAME",
    "MAX_SEED",
    "assemble_script",
    "generator_version",
    "gesture_provenance",
    "request_seed",
]
