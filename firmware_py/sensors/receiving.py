"""Taking the frames that have arrived off the reader's python-can bus, cheaply on ``virtual``.

The reader polls: ``recv(0.0)``, never waiting. On python-can's in-process
:class:`can.interfaces.virtual.VirtualBus` that call goes through ``BusABC.recv`` (two wall
clock reads, the software filters, a logging call) and ``queue.Queue.get(timeout=0.0)`` (a
condition, two more clock reads, and an exception for the empty poll that ends every drain):
about 1.2 us of a frame's 4 us in the reader, 17.5 frames per 5 ms cycle.

:func:`poller_for` returns, for a plain ``VirtualBus`` with no filters on an unbounded receive
queue, a poll that takes the oldest message from that queue under the queue's own lock, as
``Queue.get`` does (unbounded: no sender ever waits for room, so there is nothing to notify),
after the same open check (filters set later send the poll back to ``recv``); the messages
and their order are the ones ``recv(0.0)`` returns.
For any other bus (SLCAN, socketcan, a subclass, a bus with filters) it returns
``bus.recv`` with a zero timeout. It is the receiving twin of ``sim_bus.sensors.sending``.

:func:`taker_for` is the same per drain rather than per message: ``take(out, limit)`` puts up to
``limit`` of the messages that have arrived into the caller's list ``out`` (the same messages,
in the same order, as polling until None or ``limit``); on the virtual bus under one
acquisition of the queue's lock after one open check, else poll by poll.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import can
from can.interfaces.virtual import VirtualBus

Poll = Callable[[], "can.Message | None"]
Take = Callable[[list["can.Message | None"], int], int]
#: What the shortcut relies on in a VirtualBus and its queue (python-can 4.x, CPython's
#: ``queue.Queue``); without it, ``bus.recv``.
_VIRTUAL_ATTRIBUTES = ("queue", "_filters", "_check_if_open")
_QUEUE_ATTRIBUTES = ("queue", "mutex", "maxsize")


def poller_for(bus: can.BusABC) -> Poll:
    """``poll()`` -> the next message that has arrived on ``bus``, or None (never waits)."""
    if (
        type(bus) is not VirtualBus
        or not all(hasattr(bus, a) for a in _VIRTUAL_ATTRIBUTES)
        or not all(hasattr(bus.queue, a) for a in _QUEUE_ATTRIBUTES)
        or bus._filters is not None  # recv's software filtering
        or bus.queue.maxsize > 0  # a bounded queue's get wakes a sender waiting for room
    ):
        return partial(bus.recv, 0.0)
    return _VirtualPoller(bus).poll


def taker_for(bus: can.BusABC) -> Take:
    """``take(out, limit)`` -> count: the next messages that have arrived on ``bus`` (at most
    ``limit``, ``out`` at least that long) into ``out[0:count]``; never waits."""
    poll = poller_for(bus)
    if isinstance(poll, partial):
        return partial(_take_by_poll, poll)
    return _VirtualPoller(bus).take


def _take_by_poll(poll: Poll, out: list[can.Message | None], limit: int) -> int:
    for count in range(limit):
        message = poll()
        if message is None:
            return count
        out[count] = message
    return limit


class _VirtualPoller:
    """``VirtualBus.recv(0.0)`` without ``BusABC.recv`` and ``Queue.get`` around it."""

    def __init__(self, bus: VirtualBus) -> None:
        self._bus = bus
        self._mutex = bus.queue.mutex
        self._messages = bus.queue.queue  # the Queue's deque

    def poll(self) -> can.Message | None:
        """The oldest message waiting, or None; CanOperationError once the bus is shut down."""
        bus = self._bus
        if bus._filters is not None:  # set after this poller was made: recv filters
            return bus.recv(0.0)
        bus._check_if_open()
        with self._mutex:
            messages = self._messages
            return messages.popleft() if messages else None

    def take(self, out: list[can.Message | None], limit: int) -> int:
        """Up to ``limit`` of the messages waiting into ``out``; their count (see :meth:`poll`)."""
        bus = self._bus
        if bus._filters is not None:  # set after this poller was made: recv filters
            return _take_by_poll(self.poll, out, limit)
        bus._check_if_open()
        with self._mutex:
            messages = self._messages
            count = min(len(messages), limit)
            pop = messages.popleft
            for k in range(count):
                out[k] = pop()
        return count
