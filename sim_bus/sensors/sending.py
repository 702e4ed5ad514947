"""Putting the sensor nodes' frames on their python-can bus, cheaply on the ``virtual`` one.

python-can's :class:`can.interfaces.virtual.VirtualBus` delivers a sent message to every other
bus on its channel as a ``copy.deepcopy`` of it, with the send time, the channel and ``is_rx``
set. ``deepcopy`` of a :class:`can.Message` (its bytearray through ``__reduce_ex__``) is most
of the cost of a send. :func:`sender_for` returns, for a plain ``VirtualBus``, a sender that
builds the same copy directly (the Message's slots assigned as its ``__init__`` assigns them,
a copy of the data) and puts it in the same receive queues in the same order, exactly as
``VirtualBus.send`` does; for any other bus (SLCAN pty server, hardware, a subclass) it returns
``bus.send`` itself.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import can
from can.interfaces.virtual import VirtualBus

Send = Callable[[can.Message], None]
#: The Message fields of python-can 4.x; a copy is assembled slot by slot only if they match.
_FIELDS = frozenset(
    (
        "__weakref__",
        "arbitration_id",
        "bitrate_switch",
        "channel",
        "data",
        "dlc",
        "error_state_indicator",
        "is_error_frame",
        "is_extended_id",
        "is_fd",
        "is_remote_frame",
        "is_rx",
        "timestamp",
    )
)
_BY_SLOTS = frozenset(getattr(can.Message, "__slots__", ())) == _FIELDS
#: What the shortcut relies on in a VirtualBus (python-can 4.x); without it, ``bus.send``.
_VIRTUAL_ATTRIBUTES = ("channel", "queue", "channel_id", "receive_own_messages")
_VIRTUAL_ATTRIBUTES += ("preserve_timestamps", "_check_if_open")


def sender_for(bus: can.BusABC) -> Send:
    """``send(message)`` for ``bus`` (see the module docstring)."""
    if type(bus) is not VirtualBus or not all(hasattr(bus, a) for a in _VIRTUAL_ATTRIBUTES):
        return bus.send
    return _VirtualSender(bus).send


class _VirtualSender:
    """``VirtualBus.send`` without ``deepcopy`` (timeout ``None``: a full queue blocks)."""

    def __init__(self, bus: VirtualBus) -> None:
        self._bus = bus

    def send(self, msg: can.Message) -> None:
        bus = self._bus
        bus._check_if_open()
        timestamp = msg.timestamp if bus.preserve_timestamps else time.time()
        own, echo, channel = bus.queue, bus.receive_own_messages, bus.channel_id
        for receiver in bus.channel:
            if receiver is own and not echo:
                continue
            receiver.put(_copy(msg, timestamp, channel, receiver is not own))


def _copy(msg: can.Message, timestamp: float, channel: object, is_rx: bool) -> can.Message:
    """What ``deepcopy(msg)`` then setting timestamp, channel and ``is_rx`` gives."""
    remote, data = msg.is_remote_frame, msg.data
    if not _BY_SLOTS:
        return can.Message(
            timestamp,
            msg.arbitration_id,
            msg.is_extended_id,
            remote,
            msg.is_error_frame,
            channel,
            msg.dlc,
            None if data is None else bytearray(data),
            msg.is_fd,
            is_rx,
            msg.bitrate_switch,
            msg.error_state_indicator,
        )
    # Message.__init__'s assignments, without the call (its data rules: none or remote -> empty)
    copy = _new(can.Message)
    copy.timestamp = timestamp
    copy.arbitration_id = msg.arbitration_id
    copy.is_extended_id = msg.is_extended_id
    copy.is_remote_frame = remote
    copy.is_error_frame = msg.is_error_frame
    copy.channel = channel
    copy.is_fd = msg.is_fd
    copy.is_rx = is_rx
    copy.bitrate_switch = msg.bitrate_switch
    copy.error_state_indicator = msg.error_state_indicator
    copy.data = bytearray() if data is None or remote else bytearray(data)
    copy.dlc = len(copy.data) if msg.dlc is None else msg.dlc
    return copy


_new = can.Message.__new__
