"""`python -m bench [--smoke] [--json PATH] [--job-items N] [--only PART ...]`: the benchmark
table on stdout (`make bench`).

Run from the repository root. `--smoke` measures one iteration of each figure (for the test
that checks the table prints); the numbers of a smoke run mean nothing.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path

from bench.admission import admission_figures
from bench.avatars import avatar_figures
from bench.figures import Figure, Missing, Row, render_table
from bench.http_latency import ANIMATE_REQUESTS, ROUNDS, latency_figures
from bench.in_process import dynamic_figures, kinematic_figures, planning_figures
from bench.jobs import ITEMS as JOB_ITEMS
from bench.jobs import job_figures
from bench.machine import Machine, pinned_to_one_core
from bench.viewer import LABEL, viewer_figures

IN_PROCESS_PARTS = ("planning", "kinematic", "dynamic", "avatars")
"""The in-process parts of the table, in its order (`--only` picks some)."""
HTTP_PARTS = ("animate", "admission", "viewer")
"""The parts measured against both services started here, in the table's order: `/v1/animate`
latency and throughput (`bench.http_latency`), admission control (`bench.admission`), the
viewer in Chromium (`bench.viewer`)."""


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m bench", description=__doc__)
    parser.add_argument("--smoke", action="store_true", help="one iteration of each figure")
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    parser.add_argument("--no-http", action="store_true", help="skip the /v1/animate figures")
    parser.add_argument(
        "--job-items",
        type=int,
        default=JOB_ITEMS,
        help=f"items of the batch-job figures' job (default {JOB_ITEMS}; `python -m bench.jobs` "
        "runs those figures alone)",
    )
    parser.add_argument(
        "--only",
        nargs="+",
        choices=IN_PROCESS_PARTS + HTTP_PARTS,
        default=None,
        help="only these parts (no job figures), e.g. `--only planning` for the planning rows "
        "with the face's share of them, `--only admission` for the 64-client figures",
    )
    return parser


def _guarded(label: str, measure: Callable[[int], list[Row]], repeats: int) -> list[Row]:
    """`measure(repeats)`, or one Missing row saying how a component failed: one broken part
    of the build must not hide the other figures."""
    started_s = time.perf_counter()
    try:
        return measure(repeats)
    except Exception as error:  # any failure of the measured code is reported, not raised
        first_line = (str(error).splitlines() or [""])[0][:240]
        return [Missing(label, f"failed: {type(error).__name__}: {first_line}")]
    finally:
        # Progress on stderr: a full run takes minutes, and this says where they went.
        print(f"bench: {label}: {time.perf_counter() - started_s:.1f} s", file=sys.stderr)


def _http_rows(
    requests: int, clicks: int, parts: Sequence[str] = HTTP_PARTS, rounds: int = ROUNDS
) -> list[Row]:
    from gesture_tools.launch.errors import ServicesError
    from gesture_tools.launch.launched import launched_services

    # NOVA's data directory: a fresh one, so that no user-built profile is in the way.
    with tempfile.TemporaryDirectory(prefix="bench-nova-") as data_dir:
        try:
            with launched_services(env={"NOVA_DATA_DIR": data_dir}) as services:
                rows = (
                    latency_figures(services.nova_url, requests, services.process.pid, rounds)
                    if "animate" in parts
                    else []
                )
                if "admission" in parts:
                    rows += _guarded(
                        "admission control",
                        lambda n: admission_figures(
                            services.nova_url, services.animator_url, n < 2, services.process.pid
                        ),
                        requests,
                    )
                if "viewer" in parts:
                    rows += _guarded(LABEL, lambda n: viewer_figures(services.nova_url, n), clicks)
                return rows
        except (ServicesError, RuntimeError) as error:
            return [Missing("/v1/animate latency", str(error).splitlines()[0][:300])]


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    smoke = args.smoke
    machine = Machine.here()
    parts = {
        "planning": ("planning", planning_figures, 50),
        "kinematic": ("kinematic → .glb", kinematic_figures, 20),
        "dynamic": ("dynamic simulation", dynamic_figures, 3),
        "avatars": ("avatars", avatar_figures, 10),
    }
    chosen = args.only or IN_PROCESS_PARTS
    with pinned_to_one_core() as core:
        rows: list[Row] = []
        for part in IN_PROCESS_PARTS:
            if part in chosen:
                label, measure, repeats = parts[part]
                rows += _guarded(label, measure, 1 if smoke else repeats)
    http_parts = [part for part in HTTP_PARTS if args.only is None or part in args.only]
    if not args.no_http and http_parts:
        rows += _http_rows(
            1 if smoke else ANIMATE_REQUESTS, 1 if smoke else 10, http_parts, 1 if smoke else ROUNDS
        )
    if not args.no_http and args.only is None:
        rows += _guarded("batch jobs", job_figures, 2 if smoke else max(1, args.job_items))
    title = (
        f"{machine.header()}\n"
        f"in-process figures marked (1 core) ran pinned to CPU {core} (os.sched_setaffinity); "
        f"the services of the /v1/animate figures ran unpinned{' — SMOKE RUN' if smoke else ''}\n"
    )
    print(render_table(title, rows))
    if args.json is not None:
        document = {
            "machine": asdict(machine),
            "pinned_cpu": core,
            "smoke": smoke,
            "figures": {r.key: r.value for r in rows if isinstance(r, Figure)},
            "missing": {r.label: r.reason for r in rows if isinstance(r, Missing)},
        }
        args.json.write_text(json.dumps(document, indent=2) + "\n", encoding="utf-8")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
