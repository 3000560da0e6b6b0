"""Whether a service is overloaded: how many requests of one kind it refused lately.

A gate (`service_common.admission.RequestGate`) refuses with a 503 and Retry-After once its
places are taken. A few refusals are what a bound costs when demand just passes it: four
clients against four places refuse none, five refuse about one per Retry-After. Many refusals
in one Retry-After interval mean that more clients wait than the service holds, and will go on
waiting. Such a service can take fewer requests at once with no loss of throughput, since the
refused ones are replaced at once, and the requests it takes wait less for the cores (README,
"Overload").

Refusals are counted over the whole service (`service_common.service_wide`), since the clients
that are turned away come back on either worker. Each worker keeps a few samples of that
service-wide count, one per tenth of the window at most, and reads the refusals of the last
window as the count now less the sample at the window's start (or, where it has none that old,
the oldest it has: it then counts fewer, never more). Standard library only.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

from service_common import service_wide

SAMPLES_PER_WINDOW = 10
"""Samples of the refusal count a worker keeps per window: the window's start is known to a
tenth of it, and the samples stay few however many requests come."""


class RefusalWindow:
    """Refusals of one kind of request in the whole service within the last `window_s`."""

    def __init__(
        self, name: str, window_s: float, clock: Callable[[], float] = time.monotonic
    ) -> None:
        if window_s <= 0:
            raise ValueError(f"window_s must be > 0, got {window_s}")
        self.window_s = window_s
        self._clock = clock
        self._refused = service_wide.counter(f"refused:{name}")
        # (time in s, the service's refusals then), oldest first.
        self._samples: deque[tuple[float, int]] = deque()

    def refused(self) -> None:
        """Count one refusal."""
        self._refused.add(1)

    def recent(self) -> int:
        """Refusals in the service within about the last `window_s` (at most a tenth more)."""
        now_s, total = self._clock(), self._refused.total
        samples = self._samples
        slack_s = self.window_s / SAMPLES_PER_WINDOW
        if not samples or now_s - samples[-1][0] >= slack_s:
            samples.append((now_s, total))
        start_s = now_s - self.window_s
        # A sample from well before the window (this worker saw no request for a while) would
        # count refusals of unknown age: fewer are counted instead. The newest sample is never
        # dropped here (it is at most `slack_s` old).
        while samples[0][0] < start_s - slack_s:
            samples.popleft()
        # The newest sample at or before the window's start is the count the window adds to.
        while len(samples) > 1 and samples[1][0] <= start_s:
            samples.popleft()
        return total - samples[0][1]
