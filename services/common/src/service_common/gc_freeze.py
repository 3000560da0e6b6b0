"""Move what a service loaded at startup out of the garbage collector's way (`gc.freeze`).

A worker holds tens of thousands of long-lived objects (NOVA: the analyzer's lemma tables, the
profiles, the lexicons; the animator: characters, meshes). CPython's oldest-generation
collection traverses every one of them, and it runs whenever the objects that survived into
that generation since the last one reach a quarter of it: a request's own objects (its speech,
its plan) live long enough to be promoted, so every few requests one request pays a full
collection of the loaded data (measured in the planning bench: 35 ms per collection of NOVA's
71,000 objects, against a median request of 9 ms). `gc.freeze()` moves every object alive now
into the permanent generation, which no collection traverses; that is CPython's documented use
of it in a server after start-up (and, before `fork`, it keeps collections in the children from
writing to the parent's pages). Objects created later are collected as before; frozen objects
are still freed by reference counting, only cycles among them are not (a loaded table is not
garbage).

`service_common.serve` calls `freeze_loaded_data` after the preload, before it forks the
workers, and `service_common.worker` after the worker built its app; `ServiceSettings.gc_freeze`
(`NOVA_GC_FREEZE=false`, `ANIMATOR_GC_FREEZE=false`) turns both off. `make bench` calls the
same function after its warm-up (`gesture_tools.bench_support.planning`).

**The youngest generation's threshold.** CPython collects the youngest generation whenever the
container objects allocated since the last collection, less those freed, exceed 700. A planning
request builds a few thousand (its speech's words and phonemes, the plan's gestures), which
live until the response is written: every 700 of them set off a collection that traverses
them and promotes them to the next generation, which every tenth such collection traverses
too, though nearly all are freed by reference counting when the request ends.
`set_young_threshold` raises that count for a worker (`ServiceSettings.gc_young_threshold`,
default `YOUNG_THRESHOLD`); cyclic garbage, the only kind the collector is needed for, then
waits a little longer. `make bench`'s planning figures
run with the same value (`bench.in_process`).
"""

from __future__ import annotations

import gc
from typing import Final

YOUNG_THRESHOLD: Final = 20_000
"""Container allocations (less deallocations) between two collections of the youngest
generation in a worker (ours; CPython's default is 700). In `python -m bench --only planning`,
alternated runs of one build: planning median 8.09 and 8.02 ms at 700, 7.43 and 7.45 ms at
20,000, 7.55 ms at 100,000."""


def freeze_loaded_data() -> int:
    """Collect the garbage left by loading, then freeze every object alive now; returns how many
    objects the permanent generation holds (`gc.get_freeze_count()`)."""
    gc.collect()
    gc.freeze()
    return gc.get_freeze_count()


def set_young_threshold(objects: int) -> None:
    """Collect the youngest generation once `objects` container allocations (less
    deallocations) have accumulated; the older generations' thresholds stay as they are."""
    _, older, oldest = gc.get_threshold()
    gc.set_threshold(objects, older, oldest)
