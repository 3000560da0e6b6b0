"""Evaluation of generated gestures on novel text: style, fidelity, timing (`make eval`).

    python -m gesture_tools.evaluation [--seeds N] [--no-timing] [--json PATH]    the table (README)
    python -m gesture_tools.evaluation.rotations [--rotations 0,1,2,3,4] [--no-motion]
                                              the ceiling and study over the split's rotations

Modules, one idea each:

    texts            the novel texts (tests/data/evaluation; set B in texts-b, frozen)
    corpus_split     a demo corpus split by segment into a build part and a held-out part
    split_balance    how alike the two parts are, against random segment splits
    study            §7.1's study: build-part profiles, observer learned from held-out scripts
    script_observer  a speaker learned from scripts: lexemes, hands, unit sizes, rate, space
    observer_terms   which of the script observer's factors carry the signal (a diagnosis)
    motion_features  what an onlooker sees of a clip: wrists' space, amplitude, hands, rate, rest
    motion_observer  a speaker learned from clips' motion features (per-feature Gaussians)
    motion_study     the study by the motion observer (kinematic clips from the animator core)
    lexeme_mix       the lexeme mix traced through the planner's stages (a diagnosis)
    hand_mix         LH / RH / 2H traced from the annotation to the motion (a diagnosis)
    held_out_separation  what separates the speakers' held-out parts; carried by generation?
    bootstrap        seeded percentile bootstrap interval of an accuracy
    cluster_bootstrap  the same interval resampling clusters (segments, texts x seeds)
    rotation_study   the ceiling and the study over the rotations of the alternate split
    rotation_pool    judgements of several rotations pooled, with cluster intervals
    rotation_report, rotations  its printed table and its command (not in `make eval`)
    style_model      log L(script | profile): the upper-bound classifier
    recognizability  §7.1's Test 1 (one script) and Test 2 (side by side) by either scorer
    fidelity         total variation of generated vs profile (and Table I) distributions
    stroke_timing    stroke ends measured in the wrist motion of a clip vs the script
    timing_summary   pooled stroke-end errors
    animatable       whether the animator can realize a script (animated lexemes only)
    paper_results    Table I and §7.1's rates (data/paper_results.json)
    run, report      one run and its printed table
    errors           EvaluationError and its subclasses

The timing part runs both services with `gesture_tools.launch`.
"""
