"""Service-wide admission counts: what one worker process admits, the others see; a dead
worker's counts can be cleared; a gate bounds the service, not each worker."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from service_common import service_wide
from service_common.admission import RequestGate
from service_common.errors import ServiceUnavailableError
from service_common.serve import WorkerSupervisor, bind_listener
from service_common.service_wide import SharedCounts


def test_a_forked_workers_counts_are_seen_by_the_other_and_can_be_cleared() -> None:
    counts = SharedCounts(workers=2)
    counts.add(0, 3, 2)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # worker 1: adds to its own slot, reports the total it sees
        counts.add(1, 3, 5)
        os.write(write, str(counts.total(3)).encode())
        os._exit(0)
    os.waitpid(pid, 0)
    assert os.read(read, 16) == b"7"
    assert counts.total(3) == 7 and counts.total(4) == 0
    counts.clear(1)
    assert counts.total(3) == 2


def test_a_gate_admits_up_to_its_bound_times_the_workers_wherever_they_are(
    two_workers: SharedCounts,
) -> None:
    gate = RequestGate("animate", max_in_flight=2)
    index = service_wide._attached.names["gate:animate"]
    two_workers.add(1, index, 1)  # the other worker holds one
    with gate.admitted(), gate.admitted(), gate.admitted():  # this one takes three
        assert gate.in_flight == 4
        with (
            pytest.raises(ServiceUnavailableError, match="serving 4 animate requests"),
            gate.admitted(),
        ):
            pass
    assert gate.in_flight == 1
    two_workers.clear(1)  # the other worker died
    assert gate.in_flight == 0


def test_a_gate_with_turns_admits_no_more_than_its_own_share(two_workers: SharedCounts) -> None:
    """A worker that ran its requests one at a time and held more than its share would keep
    them waiting while the other worker had a free turn: it refuses beyond its own bound,
    though the service has room."""
    gate = RequestGate("turns", max_in_flight=2, running=1)
    with gate.admitted(), gate.admitted():
        assert (gate.in_flight, gate.own_in_flight) == (2, 2)
        with (
            pytest.raises(ServiceUnavailableError, match="This worker is serving 2 turns"),
            gate.admitted(),
        ):
            pass
    index = service_wide._attached.names["gate:turns"]
    two_workers.add(1, index, 2)  # the other worker is full: the service is, once this one is
    with (
        gate.admitted(),
        gate.admitted(),
        pytest.raises(ServiceUnavailableError, match="service is serving 4"),
        gate.admitted(),
    ):
        pass
    two_workers.clear(1)


def test_outside_the_supervisor_a_gate_counts_this_process_alone() -> None:
    gate = RequestGate("solo", max_in_flight=1)
    with gate.admitted(), pytest.raises(ServiceUnavailableError), gate.admitted():
        pass
    assert gate.in_flight == 0


def test_the_supervisor_forgets_what_a_dead_worker_held(tmp_path: Path) -> None:
    listener = bind_listener("127.0.0.1", 0)
    supervisor = WorkerSupervisor("unused:factory", listener, 2, tmp_path)
    pid = os.fork()
    if pid == 0:  # stands in for worker 1, which dies at once
        os._exit(1)
    supervisor.slots[1].pid = pid
    supervisor.counts.add(0, 0, 2)  # worker 0 holds two requests
    supervisor.counts.add(1, 0, 3)  # worker 1 held three when it died
    os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT)  # dead, not yet reaped
    supervisor.step(time.monotonic())
    listener.close()
    assert supervisor.slots[1].pid is None  # noticed, restart pending after its backoff
    assert supervisor.counts.total(0) == 2
