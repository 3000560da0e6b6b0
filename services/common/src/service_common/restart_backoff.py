"""How long a supervisor waits before it restarts a process that died.

The first restart comes quickly (`initial_s`); each further one in a row waits twice as long, up
to `max_s`, so a process that dies at once on every start (a bad setting, a port taken) does not
spin. A process that lived `reset_after_s` or longer before it died starts the count afresh.
Both supervisors use it: the launcher for whole services, `service_common.serve` for workers.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class RestartBackoff:
    initial_s: float = 0.5
    max_s: float = 10.0
    reset_after_s: float = 30.0
    _failures: int = field(default=0, init=False)

    def delay_s(self, lived_s: float) -> float:
        """The wait before restarting a process that died after `lived_s` seconds."""
        if lived_s >= self.reset_after_s:
            self._failures = 0
        delay = min(self.max_s, self.initial_s * 2.0**self._failures)
        self._failures += 1
        return delay
