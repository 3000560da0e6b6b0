"""CPU seconds used by process trees, read from `/proc` (Linux).

A figure of CPU seconds per item does not depend on what else the machine runs (unlike items
per second on a shared machine), so the job benchmark reports where each item's CPU goes:
in NOVA, the animator, the batch worker or the direct client, the broker.

`tree_cpu_s(pid)` is the user + system time of the process and all its living descendants
(a supervisor's worker processes included) plus what its exited, waited-for children used.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from pathlib import Path

_TICKS_PER_S = os.sysconf("SC_CLK_TCK")


def _stat_fields(pid: int) -> list[str] | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    # The command name (field 2) is in parentheses and may hold spaces: split after it.
    return text[text.rindex(")") + 2 :].split()


def _parents() -> dict[int, int]:
    """Each living process's parent pid."""
    parents = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            fields = _stat_fields(int(entry))
            if fields is not None:
                parents[int(entry)] = int(fields[1])
    return parents


def _own_cpu_s(pid: int) -> float:
    """utime + stime + cutime + cstime of one process (fields 14-17 of /proc/<pid>/stat)."""
    fields = _stat_fields(pid)
    if fields is None:
        return 0.0
    # fields[0] is field 3 (state): utime (14) is fields[11] ... cstime (17) is fields[14].
    return sum(int(value) for value in fields[11:15]) / _TICKS_PER_S


def tree_cpu_s(roots: Mapping[str, int]) -> dict[str, float]:
    """CPU seconds of each named root process and its descendants (named by `roots`)."""
    parents = _parents()
    children: dict[int, list[int]] = {}
    for pid, parent in parents.items():
        children.setdefault(parent, []).append(pid)
    return {
        name: sum(_own_cpu_s(pid) for pid in _tree(pid, children)) for name, pid in roots.items()
    }


def _tree(root: int, children: Mapping[int, Iterable[int]]) -> list[int]:
    found, pending = [], [root]
    while pending:
        pid = pending.pop()
        found.append(pid)
        pending.extend(children.get(pid, ()))
    return found


def self_cpu_s() -> float:
    """CPU seconds of this process (all its threads)."""
    times = os.times()
    return times.user + times.system
