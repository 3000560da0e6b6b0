"""Overload: the refusals of the last window, counted over the service; a gate that takes
fewer requests while it refuses many, and its full bound again once they stop."""

from __future__ import annotations

from contextlib import ExitStack

import pytest

from service_common import service_wide
from service_common.admission import RequestGate
from service_common.errors import ServiceUnavailableError
from service_common.overload import RefusalWindow
from service_common.service_wide import SharedCounts


class Clock:
    """A monotonic clock the test moves by hand, in s."""

    def __init__(self) -> None:
        self.now_s = 100.0

    def __call__(self) -> float:
        return self.now_s


def test_refusals_leave_the_window_once_it_has_passed_them() -> None:
    clock = Clock()
    window = RefusalWindow("solo", window_s=1.0, clock=clock)
    assert window.recent() == 0
    for _ in range(3):
        window.refused()
        clock.now_s += 0.3
        window.recent()  # requests keep coming: the worker samples as it goes
    assert window.recent() == 3  # at 100.9 s, all three within the last second
    clock.now_s += 0.25  # 101.15 s: the refusal at 100.0 s is out of it
    assert window.recent() == 2
    for _ in range(10):
        clock.now_s += 0.2
        window.recent()
    assert window.recent() == 0


def test_a_worker_that_saw_no_request_for_a_while_counts_none_of_unknown_age() -> None:
    clock = Clock()
    window = RefusalWindow("idle", window_s=1.0, clock=clock)
    window.recent()
    for _ in range(5):
        window.refused()
    clock.now_s += 30.0  # nothing asked for 30 s: when those five came is not known
    assert window.recent() == 0
    window.refused()
    clock.now_s += 0.5
    assert window.recent() == 1


def test_the_refusals_of_every_worker_count(two_workers: SharedCounts) -> None:
    clock = Clock()
    window = RefusalWindow("animate", window_s=1.0, clock=clock)
    assert window.recent() == 0
    index = service_wide._attached.names["refused:animate"]
    two_workers.add(1, index, 4)  # the other worker refused four
    clock.now_s += 0.5
    assert window.recent() == 4
    two_workers.clear(1)


def _hold(stack: ExitStack, gate: RequestGate, n: int) -> None:
    for _ in range(n):
        stack.enter_context(gate.admitted())


def _refuse(gate: RequestGate, n: int) -> None:
    for _ in range(n):
        with pytest.raises(ServiceUnavailableError), gate.admitted():
            pass


def test_an_overloaded_gate_takes_fewer_and_its_full_bound_once_refusals_stop(
    two_workers: SharedCounts,
) -> None:
    clock = Clock()
    gate = RequestGate("animate", max_in_flight=2, overload_in_flight=3, clock=clock)
    with ExitStack() as stack:  # demand that fits: four clients, four places, no refusal
        _hold(stack, gate, 4)
        assert gate.in_flight == 4
    with ExitStack() as stack:  # more clients than places: the bound of four refuses four
        _hold(stack, gate, 4)
        _refuse(gate, 4)
    clock.now_s += 0.2
    with ExitStack() as stack:  # overloaded: three places, the fourth refused
        _hold(stack, gate, 3)
        with (
            pytest.raises(ServiceUnavailableError, match="most it takes while overloaded"),
            gate.admitted(),
        ):
            pass
        assert gate.in_flight == 3
    clock.now_s += 1.3  # no refusal for longer than one Retry-After
    with ExitStack() as stack:
        _hold(stack, gate, 4)
        assert gate.in_flight == 4


def test_a_few_refusals_are_not_overload(two_workers: SharedCounts) -> None:
    """Five clients against four places refuse about one per Retry-After: the bound stays."""
    clock = Clock()
    gate = RequestGate("animate", max_in_flight=2, overload_in_flight=3, clock=clock)
    for _ in range(5):
        with ExitStack() as stack:
            _hold(stack, gate, 4)
            _refuse(gate, 1)
        clock.now_s += 0.4
        with ExitStack() as stack:
            _hold(stack, gate, 4)  # three requests of the last second refused, < 4
            assert gate.in_flight == 4


def test_without_an_overload_bound_the_full_bound_always_holds(
    two_workers: SharedCounts,
) -> None:
    clock = Clock()
    gate = RequestGate("animate", max_in_flight=2, clock=clock)
    with ExitStack() as stack:
        _hold(stack, gate, 4)
        _refuse(gate, 20)
    with ExitStack() as stack:
        _hold(stack, gate, 4)
        assert gate.in_flight == 4
