"""Regenerate the demo corpora and their profiles: ``python -m gesture_tools.demo.build``.

Writes ``nova/data/corpora/<corpus_id>.json`` (``AnnotatedCorpus``, one line,
``model_dump_json(indent=None)``) and ``nova/data/profiles/<profile_id>.json`` (built by
:func:`nova.profile.builder.build_profile` from that corpus, in the profile store's form).
``--check`` writes nothing and exits with status 1 if a committed file differs from what the
seeds regenerate.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.profile import GestureProfile
from gesture_tools.demo.corpus import DemoCorpus, build_demo_corpus, corpus_json
from gesture_tools.demo.data_files import load_demo_spec
from gesture_tools.demo.spec import SpeakerSpec
from nova.profile.builder import BuilderOptions, build_profile
from nova.profile.store import profile_bytes
from nova.speech import SpeechAnalyzer

CORPORA_DIRECTORY = "data/corpora"
PROFILES_DIRECTORY = "data/profiles"


@dataclass(frozen=True)
class DemoBuild:
    """One demo speaker's generated corpus and the profile built from it."""

    spec: SpeakerSpec
    demo: DemoCorpus
    profile: GestureProfile

    @property
    def corpus_bytes(self) -> bytes:
        """The committed form of the corpus."""
        return corpus_json(self.demo.corpus).encode("utf-8")

    @property
    def profile_bytes(self) -> bytes:
        """The committed form of the profile (the profile store's format)."""
        return profile_bytes(self.profile)


def build_speaker_profile(
    spec: SpeakerSpec, corpus: AnnotatedCorpus, analyzer: SpeechAnalyzer
) -> GestureProfile:
    """The shipped profile of a demo speaker: the builder's profile of its corpus, with the
    profile id, display name, description, rotation rules and face style of ``speakers.json``."""
    return build_profile(
        corpus,
        analyzer=analyzer,
        builder_options=BuilderOptions(
            speaker=spec.profile_id,
            display_name=spec.display_name,
            description=spec.description,
            rotation_rules=spec.rotation_rules,
            face=spec.face,
        ),
    )


def build_demo(speaker_ids: Sequence[str] | None = None) -> tuple[DemoBuild, ...]:
    """Generate the corpora and profiles of the named demo speakers (default: all)."""
    spec = load_demo_spec()
    speakers = spec.speakers if not speaker_ids else tuple(spec.speaker(s) for s in speaker_ids)
    analyzer = SpeechAnalyzer.load()
    builds = []
    for speaker in speakers:
        demo = build_demo_corpus(speaker, analyzer)
        profile = build_speaker_profile(speaker, demo.corpus, analyzer)
        builds.append(DemoBuild(speaker, demo, profile))
    return tuple(builds)


def package_data_path(relative: str) -> Path:
    """A path under the ``nova`` package directory (the source tree in an editable install)."""
    return Path(str(resources.files("nova").joinpath(relative)))


def corpus_path(spec: SpeakerSpec, root: Path | None = None) -> Path:
    """Where the corpus of ``spec`` is committed."""
    return (root or package_data_path(CORPORA_DIRECTORY)) / f"{spec.corpus_id}.json"


def profile_path(spec: SpeakerSpec, root: Path | None = None) -> Path:
    """Where the profile of ``spec`` is committed."""
    return (root or package_data_path(PROFILES_DIRECTORY)) / f"{spec.profile_id}.json"


def _write_atomic(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_suffix(path.suffix + ".tmp")
    temporary.write_bytes(data)
    temporary.replace(path)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m gesture_tools.demo.build", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--speaker", action="append", help="corpus id (default: all)")
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    parser.add_argument("--corpora-dir", type=Path, help="write corpora here instead")
    parser.add_argument("--profiles-dir", type=Path, help="write profiles here instead")
    args = parser.parse_args(argv)
    status = 0
    for build in build_demo(args.speaker):
        outputs = (
            (corpus_path(build.spec, args.corpora_dir), build.corpus_bytes),
            (profile_path(build.spec, args.profiles_dir), build.profile_bytes),
        )
        for path, data in outputs:
            if args.check:
                same = path.is_file() and path.read_bytes() == data
                print(f"{'same' if same else 'DIFFERS'}  {path}")
                status |= 0 if same else 1
            else:
                _write_atomic(path, data)
                print(f"wrote {path} ({len(data)} bytes)")
    return status


if __name__ == "__main__":
    sys.exit(main())
