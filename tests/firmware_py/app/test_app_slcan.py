"""The chunked SLCAN reader gives exactly python-can's frames, in order, from a pty, with far
fewer system calls (the whole backlog in one read)."""

from __future__ import annotations

import os
import tty
from collections.abc import Iterator

import can
import pytest
from can.interfaces.slcan import slcanBus

from firmware_py.app.slcan import ChunkedSlcanBus, open_sensor_bus
from firmware_py.sensors import CanBusConfig
from protocol.can.slcan import SlcanFrame, format_frame


@pytest.fixture
def pty() -> Iterator[tuple[int, str]]:
    master, slave = os.openpty()
    tty.setraw(master)
    tty.setraw(slave)
    path = os.ttyname(slave)
    yield master, path
    os.close(master)
    os.close(slave)


def lines(count: int) -> bytes:
    out = b""
    for k in range(count):
        data = bytes((k * 7 + i) % 256 for i in range(k % 9))
        out += format_frame(SlcanFrame(0x100 + k % 7, data, False, False))
    return out + b"\a" + format_frame(SlcanFrame(0x7FF, b"\xff" * 8, False, False))


def drain(bus: can.BusABC) -> list[tuple[int, bytes]]:
    frames = []
    while (message := bus.recv(0.0)) is not None:
        frames.append((message.arbitration_id, bytes(message.data)))
    return frames


def test_chunked_reader_gives_python_can_s_frames(pty: tuple[int, str]) -> None:
    master, path = pty
    stream = lines(40)
    reference = slcanBus(channel=path, bitrate=1_000_000, sleep_after_open=0.0, timeout=0.0)
    try:
        os.write(master, stream)
        expected: list[tuple[int, bytes]] = []
        for _ in range(10_000):  # bounded: the pty delivers at once
            expected += drain(reference)
            if len(expected) >= 41:
                break
    finally:
        reference.shutdown()
    bus = open_sensor_bus(CanBusConfig("slcan", path))
    assert isinstance(bus, ChunkedSlcanBus)
    try:
        os.read(master, 4096)  # the bus's own S8 / O commands
        os.write(master, stream[:37])  # a line split across two reads
        got = drain(bus)
        os.write(master, stream[37:])
        for _ in range(10_000):
            if len(got) >= 41:
                break
            got += drain(bus)
        assert got == expected and len(got) == 41
        assert bus.recv(0.0) is None
    finally:
        bus.shutdown()


def test_other_interfaces_open_through_python_can() -> None:
    bus = open_sensor_bus(CanBusConfig("virtual", "strider-app-test"))
    try:
        assert not isinstance(bus, ChunkedSlcanBus)
    finally:
        bus.shutdown()
