"""The sensors' sender delivers on a python-can virtual channel exactly what bus.send delivers."""

from __future__ import annotations

import can
import pytest
from can.interfaces.virtual import VirtualBus

from sim_bus.sensors import new_virtual_channel, sending
from sim_bus.sensors.sending import sender_for

FIELDS = ("timestamp", "arbitration_id", "is_extended_id", "is_remote_frame", "is_error_frame")
FIELDS += ("channel", "dlc", "data", "is_fd", "is_rx", "bitrate_switch", "error_state_indicator")

MESSAGES = [
    can.Message(timestamp=1.5, arbitration_id=0x101, is_extended_id=False, data=bytearray(8)),
    can.Message(timestamp=2.0, arbitration_id=0x1ABCDE, data=b"\x01\x02\x03", channel="x"),
    can.Message(timestamp=3.0, arbitration_id=0x7FF, is_remote_frame=True, dlc=4),
    can.Message(timestamp=4.0, is_fd=True, bitrate_switch=True, data=bytes(range(12))),
    can.Message(timestamp=5.0, is_error_frame=True, error_state_indicator=True, data=b"\x07"),
]
MESSAGES[0].dlc = None  # type: ignore[assignment]  # the copy computes it from the data
MESSAGES[2].data = bytearray(b"\x01")  # a remote frame's copy carries no data


def deliveries(channel: str, use_sender: bool, *, echo: bool) -> list[list[tuple[object, ...]]]:
    """What two other buses on ``channel`` (and the sender, with ``echo``) receive."""
    sender = can.Bus(
        interface="virtual",
        channel=channel,
        receive_own_messages=echo,
        preserve_timestamps=True,
    )
    others = [can.Bus(interface="virtual", channel=channel) for _ in range(2)]
    send = sender_for(sender) if use_sender else sender.send
    try:
        for message in MESSAGES:
            send(message)
        out = []
        for bus in [*others, sender]:
            got = []
            while (message := bus.recv(0.0)) is not None:
                got.append(tuple(getattr(message, name) for name in FIELDS))
            out.append(got)
        return out
    finally:
        for bus in [*others, sender]:
            bus.shutdown()


@pytest.mark.parametrize("echo", [False, True])
def test_virtual_deliveries_equal_bus_send(echo: bool) -> None:
    channel = new_virtual_channel("test-sending")
    fast = deliveries(channel, True, echo=echo)
    assert fast == deliveries(channel, False, echo=echo)
    assert [len(got) for got in fast] == [len(MESSAGES)] * 2 + [len(MESSAGES) if echo else 0]


def test_copies_do_not_share_the_senders_data() -> None:
    channel = new_virtual_channel("test-sending")
    with (
        can.Bus(interface="virtual", channel=channel) as sender,
        can.Bus(interface="virtual", channel=channel) as receiver,
    ):
        message = can.Message(arbitration_id=1, data=bytearray(b"\x01\x02"))
        sender_for(sender)(message)
        message.data[0] = 9
        received = receiver.recv(0.0)
        assert received is not None and received.data == bytearray(b"\x01\x02")
        assert abs(received.timestamp - message.timestamp) > 1.0  # the send time


def test_other_buses_use_their_own_send() -> None:
    class Subclass(VirtualBus):
        pass

    with Subclass(channel=new_virtual_channel("test-sending")) as bus:
        assert sender_for(bus) == bus.send


def test_a_closed_bus_refuses_to_send() -> None:
    bus = can.Bus(interface="virtual", channel=new_virtual_channel("test-sending"))
    send = sender_for(bus)
    bus.shutdown()
    with pytest.raises(can.CanOperationError):
        send(MESSAGES[0])


def test_copies_through_message_init_when_the_slots_differ(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    channel = new_virtual_channel("test-sending")
    expected = deliveries(channel, False, echo=True)
    monkeypatch.setattr(sending, "_BY_SLOTS", False)
    assert deliveries(channel, True, echo=True) == expected
