"""`LaneSpec`: how much of one kind of CPU-bound work a worker process runs and queues.

The settings of a service say it (`nova.settings`, `animator.settings`); the work lanes of
`service_common.work_lanes` run it. Standard library only, so settings that a pure core reads
stay free of the web framework.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class LaneSpec:
    """How much of one kind of work a worker process runs and queues."""

    name: str
    threads: int
    max_queued: int
    retry_after_s: float = 1.0
    nice: int = 0
    """Added to the threads' CPU niceness (Linux: per thread): 10 lets other lanes go first."""

    def __post_init__(self) -> None:
        if self.threads < 1 or self.max_queued < 0 or not 0 <= self.nice <= 19:
            raise ValueError(
                f"lane {self.name!r}: threads >= 1, max_queued >= 0 and nice 0..19 are needed, "
                f"got {self.threads}, {self.max_queued}, {self.nice}"
            )
