"""Synthetic demo corpora of the speakers JL and MR, reconstructed from the published statistics
of Neff, Kipp, Albrecht & Seidel 2008 (Tables I, II, V and Fig. 9); not the original annotations,
which are not public. The monologue texts were written for this project.

    python -m gesture_tools.demo.build    regenerate nova/data/corpora/ and nova/data/profiles/
    python -m gesture_tools.demo.report   compare targets, corpora and built profiles

    build_demo_corpus(spec, analyzer) -> DemoCorpus      one corpus from its spec and seed
    build_demo(speaker_ids=None) -> tuple[DemoBuild, ...] corpora and profiles, as shipped
    load_demo_spec() -> DemoSpec                          gesture_tools/demo/data/speakers.json

The pipeline, one module per step: :mod:`~gesture_tools.demo.texts` (parsing),
:mod:`~gesture_tools.demo.timing` (word durations), :mod:`~gesture_tools.demo.information_structure`
(theme/rheme/focus), :mod:`~gesture_tools.demo.gestures` (units, gestures and phases; it names the
modules of each step), :mod:`~gesture_tools.demo.corpus` (the AnnotatedCorpus). Errors:
:mod:`~gesture_tools.demo.errors` (root ``DemoError``). Data: ``gesture_tools/demo/data`` (see its
README.md).
"""

from gesture_tools.demo.corpus import DemoCorpus, build_demo_corpus, corpus_json
from gesture_tools.demo.data_files import load_demo_spec
from gesture_tools.demo.errors import DemoBuildError, DemoDataError, DemoError, DemoTextError

__all__ = [
    "DemoBuildError",
    "DemoCorpus",
    "DemoDataError",
    "DemoError",
    "DemoTextError",
    "build_demo_corpus",
    "corpus_json",
    "load_demo_spec",
]
