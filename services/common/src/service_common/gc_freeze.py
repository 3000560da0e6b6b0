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
"""

from __future__ import annotations

import gc


def freeze_loaded_data() -> int:
    """Collect the garbage left by loading, then freeze every object alive now; returns how many
    objects the permanent generation holds (`gc.get_freeze_count()`)."""
    gc.collect()
    gc.freeze()
    return gc.get_freeze_count()
