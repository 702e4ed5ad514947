"""The reader's poll: the virtual bus's shortcut returns what ``recv(0.0)`` returns."""

from __future__ import annotations

from functools import partial

import can
import pytest

from firmware_py.sensors.receiving import poller_for, taker_for
from sim_bus.sensors import new_virtual_channel


def _pair() -> tuple[can.BusABC, can.BusABC]:
    channel = new_virtual_channel("test-receiving")
    return (can.Bus(interface="virtual", channel=channel),
            can.Bus(interface="virtual", channel=channel))


def _send(bus: can.BusABC, ids: range) -> None:
    for i in ids:
        bus.send(can.Message(arbitration_id=i, data=bytes([i & 0xFF]), is_extended_id=False))


def test_the_shortcut_takes_the_messages_in_order_then_none() -> None:
    sender, receiver = _pair()
    try:
        poll = poller_for(receiver)
        assert not isinstance(poll, partial)  # the virtual bus's shortcut
        _send(sender, range(0x100, 0x110))
        got = [poll() for _ in range(17)]
        assert [m.arbitration_id for m in got[:16]] == list(range(0x100, 0x110))
        assert [bytes(m.data) for m in got[:16]] == [bytes([i & 0xFF]) for i in range(16)]
        assert got[16] is None
    finally:
        sender.shutdown()
        receiver.shutdown()


def test_the_shortcut_and_recv_see_the_same_messages() -> None:
    sender, receiver = _pair()
    try:
        poll = poller_for(receiver)
        _send(sender, range(0x200, 0x206))
        mixed = [poll(), receiver.recv(0.0), poll(), receiver.recv(0.0), poll(), poll(), poll()]
        assert [m.arbitration_id for m in mixed[:6]] == list(range(0x200, 0x206))
        assert mixed[6] is None
    finally:
        sender.shutdown()
        receiver.shutdown()


def _ids(results: list[can.Message | None]) -> list[int | None]:
    return [None if m is None else m.arbitration_id for m in results]


@pytest.mark.parametrize("filters_first", [True, False])
def test_with_filters_the_poll_is_recv(filters_first: bool) -> None:
    """Filters set before or after the poller was made: the poll gives what ``recv(0.0)`` of
    a twin receiver gives (one message looked at per call, the filtered ones as None)."""
    channel = new_virtual_channel("test-receiving-filters")
    sender, polled, twin = (can.Bus(interface="virtual", channel=channel) for _ in range(3))
    filters = [{"can_id": 0x301, "can_mask": 0x7FF}]
    try:
        if filters_first:
            polled.set_filters(filters)
        poll = poller_for(polled)
        assert isinstance(poll, partial) == filters_first
        if not filters_first:
            polled.set_filters(filters)
        twin.set_filters(filters)
        _send(sender, range(0x300, 0x304))
        got = _ids([poll() for _ in range(5)])
        assert got == _ids([twin.recv(0.0) for _ in range(5)])
        assert 0x301 in got and 0x300 not in got
    finally:
        for bus in (sender, polled, twin):
            bus.shutdown()


def test_a_shut_down_bus_raises_like_recv() -> None:
    sender, receiver = _pair()
    poll = poller_for(receiver)
    receiver.shutdown()
    sender.shutdown()
    with pytest.raises(can.CanOperationError):
        receiver.recv(0.0)
    with pytest.raises(can.CanOperationError):
        poll()


@pytest.mark.parametrize("filters", [False, True])
def test_take_gives_the_messages_the_poll_gives(filters: bool) -> None:
    """``take`` (the virtual bus's batch shortcut, or poll by poll with filters) returns what
    polling until None or the limit returns, and leaves the rest for the next take."""
    channel = new_virtual_channel("test-receiving-take")
    sender, taken, polled = (can.Bus(interface="virtual", channel=channel) for _ in range(3))
    try:
        if filters:
            for bus in (taken, polled):
                bus.set_filters([{"can_id": 0x400, "can_mask": 0x700}])
        take, poll = taker_for(taken), poller_for(polled)
        assert isinstance(take, partial) == filters
        _send(sender, range(0x3FC, 0x40C))
        out: list[can.Message | None] = [None] * 8
        expected: list[int | None] = []
        for _ in range(10):  # with filters, each filtered message ends one take (a None)
            count = take(out, 5)
            got = _ids(out[:count])
            want = []
            for _ in range(5):
                message = poll()
                if message is None:
                    break
                want.append(message.arbitration_id)
            assert got == want
            expected += got
        assert expected == ([i for i in range(0x3FC, 0x40C) if i >= 0x400] if filters
                            else list(range(0x3FC, 0x40C)))  # fmt: skip
    finally:
        for bus in (sender, taken, polled):
            bus.shutdown()


def test_take_on_a_shut_down_bus_raises_as_recv_does() -> None:
    sender, receiver = _pair()
    take = taker_for(receiver)
    receiver.shutdown()
    try:
        with pytest.raises(can.CanOperationError):
            take([None], 1)
    finally:
        sender.shutdown()
