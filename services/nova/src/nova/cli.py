"""The `nova` command line (argparse).

    nova profile build CORPUS [--mapping FILE] [--speaker ID] [--language LANG]
                       [--smoothing none|additive] [--alpha A] -o PROFILE
    nova profile show PROFILE [--json]
    nova recreate CORPUS --from S --to S [--mapping FILE] [--profile PROFILE] [-o FILE]
    nova tags coverage FILE... [--language LANG] [--mapping FILE] [--top N] [--show]

Errors print one line `nova: error: …` on stderr and exit with status 2, never a traceback.
Commands register themselves: a module adds a function `(subparsers) -> None` to `COMMANDS`
(or calls `command_group(subparsers, "tags", …)` to share a group); each sets `handler`, a
function `(argparse.Namespace) -> int`.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TextIO, cast

from pydantic import ValidationError

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_schemas.profile import GestureProfile, Smoothing
from service_common.domain_errors import DomainError

EXIT_OK = 0
EXIT_ERROR = 2

Registrar = Callable[["argparse._SubParsersAction[argparse.ArgumentParser]"], None]


class CliError(Exception):
    """A usage or input problem reported as one line with exit status 2."""


def command_group(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], name: str, help: str
) -> argparse._SubParsersAction[argparse.ArgumentParser]:
    """The sub-command group `name` (created on first use), e.g. `nova profile …`."""
    existing = subparsers.choices.get(name)
    if existing is not None:
        for action in existing._actions:
            if isinstance(action, argparse._SubParsersAction):
                return action
    parser = subparsers.add_parser(name, help=help, description=help)
    group = parser.add_subparsers(dest=f"{name}_command", metavar="COMMAND")
    parser.set_defaults(handler=lambda _args: _group_usage(parser))
    return group


def _group_usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return EXIT_ERROR


# -- shared helpers -------------------------------------------------------------------------


def _read(path: str, what: str, *, limited: bool = True) -> bytes:
    """The bytes of `path`; with `limited`, a file over the import size limit
    (`nova.corpus.limits.DEFAULT_MAX_BYTES`) is refused before it is read."""
    from nova.corpus.limits import DEFAULT_LIMITS

    try:
        if limited:
            DEFAULT_LIMITS.check_bytes(Path(path).stat().st_size, f"{what} file {path!r}")
        return Path(path).read_bytes()
    except OSError as error:
        raise CliError(f"cannot read {what} {path!r}: {error.strerror or error}") from None


def _import(args: argparse.Namespace) -> AnnotatedCorpus:
    from nova.corpus.assemble import ImportOptions
    from nova.corpus.load import import_corpus
    from nova.corpus.mapping import load_mapping

    data = _read(args.corpus, "corpus")
    mapping = load_mapping(_read(args.mapping, "mapping"), args.mapping) if args.mapping else None
    corpus = import_corpus(
        data,
        file_name=Path(args.corpus).name,
        format=args.format,
        mapping=mapping,
        options=ImportOptions(speaker=args.speaker, language=args.language),
    )
    if args.speaker and corpus.speaker != args.speaker:
        corpus = corpus.model_copy(update={"speaker": args.speaker})
    return corpus


def _add_import_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("corpus", metavar="CORPUS", help="ANVIL (.anvil), ELAN (.eaf) or .json")
    parser.add_argument("--mapping", metavar="FILE", help="track mapping JSON (default: paper's)")
    parser.add_argument("--speaker", metavar="ID", help="speaker id (default: from the file)")
    parser.add_argument("--language", metavar="LANG", help="language, e.g. en (default: file's)")
    parser.add_argument(
        "--format", choices=("anvil", "elan", "json"), help="corpus format (default: extension)"
    )


def _write_output(text: str, output: str | None, stdout: TextIO) -> None:
    if output is None or output == "-":
        stdout.write(text)
        return
    from nova.profile.store import atomic_write_bytes

    try:
        atomic_write_bytes(Path(output), text.encode("utf-8"))
    except OSError as error:
        raise CliError(f"cannot write {output!r}: {error.strerror or error}") from None


def _load_profile(path: str) -> GestureProfile:
    try:
        return GestureProfile.model_validate_json(_read(path, "profile", limited=False))
    except ValidationError as error:
        first = error.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "(top level)"
        raise CliError(f"{path!r} is not a GestureProfile: {where}: {first['msg']}") from None


# -- nova profile ---------------------------------------------------------------------------


def _smoothing(args: argparse.Namespace) -> Smoothing:
    if args.smoothing == "none":
        if args.alpha is not None:
            raise CliError("--alpha applies only to --smoothing additive")
        return Smoothing(method="none", alpha=0.0)
    alpha = 0.5 if args.alpha is None else args.alpha
    try:
        return Smoothing(method="additive", alpha=alpha)
    except ValidationError:
        raise CliError(f"--alpha must be between 0 and 10, got {alpha}") from None


def _profile_build(args: argparse.Namespace) -> int:
    from nova.profile.builder import BuilderOptions, build_profile
    from nova.profile.store import profile_bytes
    from nova.speech import SpeechAnalyzer

    smoothing = _smoothing(args)
    corpus = _import(args)
    profile = build_profile(
        corpus,
        analyzer=SpeechAnalyzer.load(),
        smoothing=smoothing,
        mapping_name=corpus.source.mapping,
        builder_options=BuilderOptions(speaker=args.speaker, rotation_rules=args.rotation_rules),
    )
    _write_output(profile_bytes(profile).decode("utf-8"), args.output, args.stdout)
    if args.output not in (None, "-"):
        print(
            f"nova: wrote profile {profile.speaker!r} ({profile.gesture_count} gestures, "
            f"{profile.unit_count} units) to {args.output}",
            file=sys.stderr,
        )
    return EXIT_OK


def _profile_show(args: argparse.Namespace) -> int:
    from nova.profile.summary import render_text, summarize

    summary = summarize(_load_profile(args.profile))
    if args.json:
        args.stdout.write(summary.model_dump_json(indent=2) + "\n")
    else:
        args.stdout.write(render_text(summary))
    return EXIT_OK


def register_profile(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    group = command_group(subparsers, "profile", "build and inspect gesture profiles (§4.2)")
    build = group.add_parser("build", help="build a profile from an annotated corpus")
    _add_import_arguments(build)
    build.add_argument(
        "--smoothing",
        choices=("none", "additive"),
        default="additive",
        help="none: the paper's ML estimates; additive: Lidstone (default)",
    )
    build.add_argument("--alpha", type=float, help="pseudo-count for additive (default 0.5)")
    build.add_argument("--rotation-rules", default="mr", help="rotation rule set (default mr)")
    build.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="PROFILE",
        help="where to write the profile JSON ('-' for stdout)",
    )
    build.set_defaults(handler=_profile_build)
    show = group.add_parser("show", help="print a profile summary (Tables I, II, Fig. 9)")
    show.add_argument("profile", metavar="PROFILE", help="profile JSON file")
    show.add_argument("--json", action="store_true", help="print the summary as JSON")
    show.set_defaults(handler=_profile_show)


# -- nova recreate --------------------------------------------------------------------------


def _recreate(args: argparse.Namespace) -> int:
    from nova.recreation import recreate

    corpus = _import(args)
    profile = _load_profile(args.profile) if args.profile else None
    script = recreate(
        corpus,
        start_s=args.start,
        end_s=args.end,
        speaker_profile=profile,
        time_origin=args.time_origin,
    )
    _write_output(script.model_dump_json(indent=2) + "\n", args.output, args.stdout)
    return EXIT_OK


def register_recreate(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "recreate", help="re-create an annotated segment as a gesture script (Fig. 2)"
    )
    _add_import_arguments(parser)
    parser.add_argument(
        "--from",
        dest="start",
        type=float,
        required=True,
        metavar="S",
        help="segment start in seconds",
    )
    parser.add_argument(
        "--to", dest="end", type=float, required=True, metavar="S", help="segment end in seconds"
    )
    parser.add_argument("--profile", metavar="PROFILE", help="profile built from this corpus")
    parser.add_argument(
        "--time-origin",
        choices=("segment", "corpus"),
        default="segment",
        help="script times from the segment start (default) or corpus times",
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="output file (default stdout)")
    parser.set_defaults(handler=_recreate)


# -- nova tags -----------------------------------------------------------------------------

CORPUS_SUFFIXES = (".anvil", ".eaf", ".json")
"""Files `nova tags coverage` reads as annotated corpora (their words); others are plain text."""


def _coverage_input(path: str, args: argparse.Namespace) -> tuple[str, tuple[str, ...], str | None]:
    """(name, words, language) of one FILE: a corpus's words and language, or a text file's
    words with the language of --language or of a name ending in `.<language>.txt`."""
    from nova.speech import split_words
    from nova.speech.coverage_report import language_for

    if path.lower().endswith(CORPUS_SUFFIXES):
        from nova.corpus.assemble import ImportOptions
        from nova.corpus.load import import_corpus
        from nova.corpus.mapping import load_mapping

        mapping = (
            load_mapping(_read(args.mapping, "mapping"), args.mapping) if args.mapping else None
        )
        corpus = import_corpus(
            _read(path, "corpus"),
            file_name=Path(path).name,
            mapping=mapping,
            options=ImportOptions(language=args.language),
        )
        return path, tuple(w.text for w in corpus.words), args.language or corpus.language
    try:
        text = sys.stdin.read() if path == "-" else _read(path, "text").decode("utf-8")
    except UnicodeDecodeError as error:
        raise CliError(f"{path!r} is not UTF-8 text (byte offset {error.start})") from None
    return path, tuple(split_words(text)), language_for(path, args.language)


def _tags_coverage(args: argparse.Namespace) -> int:
    from nova.speech import SpeechAnalyzer, SpeechError
    from nova.speech.coverage_report import CoverageEntry, write_report

    if args.top < 1:
        raise CliError(f"--top must be at least 1, got {args.top}")
    inputs = [_coverage_input(path, args) for path in args.files]
    analyzer = SpeechAnalyzer.load()
    entries: list[CoverageEntry] = []
    for name, words, language in inputs:
        if language is None:
            raise CliError(
                f"no language for {name!r}: pass --language, or name the file *.<lang>.txt"
            )
        try:
            analysis = analyzer.analyze(words, language)
        except SpeechError as error:
            raise CliError(f"{name}: {error}") from None
        entries.append(CoverageEntry(name, language, words, analysis))
    write_report(entries, analyzer, args.stdout, top=args.top, show=args.show)
    return EXIT_OK


def register_tags(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    group = command_group(subparsers, "tags", "semantic tags of speech (§4.2, Table VII)")
    coverage = group.add_parser(
        "coverage",
        help="share of words that get a semantic tag (§5.1: 39%%) and the most frequent tags",
        description="Tag coverage of text files and annotated corpora (.anvil, .eaf, .json: "
        "their words and language), one line each, then all inputs together.",
    )
    coverage.add_argument(
        "files", nargs="+", metavar="FILE", help="text file, corpus file, or '-' for stdin"
    )
    coverage.add_argument("-l", "--language", metavar="LANG", help="language of every input")
    coverage.add_argument("--mapping", metavar="FILE", help="track mapping for corpus files")
    coverage.add_argument(
        "-n", "--top", type=int, default=10, metavar="N", help="tags to list (default 10)"
    )
    coverage.add_argument("--show", action="store_true", help="print the words with tag spans")
    coverage.set_defaults(handler=_tags_coverage)


COMMANDS: list[Registrar] = [register_profile, register_recreate, register_tags]
"""Every command registrar; append yours."""


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line and exit status 2 (argparse's own status for them)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_ERROR, f"nova: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="nova", description="NOVA gesture planner (Neff et al. 2008).")
    subparsers = cast(
        "argparse._SubParsersAction[argparse.ArgumentParser]",
        parser.add_subparsers(dest="command", metavar="COMMAND"),
    )
    for register in COMMANDS:
        register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None, *, stdout: TextIO | None = None) -> int:
    """Run `nova` with `argv` (default sys.argv[1:]); returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # usage errors (status 2) and --help (0)
        return exit_.code if isinstance(exit_.code, int) else EXIT_ERROR
    args.stdout = stdout or sys.stdout
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help(sys.stderr)
        return EXIT_ERROR
    try:
        status: int = handler(args)
        return status
    except (CliError, DomainError, ValueError) as error:
        # DomainError covers corpus, profile and re-creation errors; the speech module's
        # errors are ValueErrors.
        message = error.detail if isinstance(error, DomainError) else str(error)
        print(f"nova: error: {' '.join(message.split())}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":
    raise SystemExit(main())
