"""The face: lip-sync with coarticulation, eyebrow raises and blinks (paper §6), on morph targets
named as ARKit blendshapes.

* `segments` — the animator's value objects for phonemes, raises and blinks;
* `coarticulation_data`, `coarticulation` — Cohen & Massaro's dominance model (1993);
* `face_shapes`, `envelopes` — how articulators, raises and blinks drive the targets;
* `face_tracks` — the per-frame weights of a clip;
* `face_mesh` — the face geometry of the head and its morph targets;
* `script_face` — reading the face of a gesture script (contract 1.1), attaching it to a motion.
"""
