"""The SLCAN pty server: commands answered, frames both ways, overrun, clean shutdown."""

from __future__ import annotations

import os
import select
import time
import tty
from collections.abc import Iterator

import can
import pytest

from sim_bus.errors import SimBusError
from sim_bus.sensors import SensorSimError, SlcanPtyServer

DEADLINE_S = 3.0


class RawHost:
    """The host end opened by hand: write command lines, read reply lines (bounded waits)."""

    def __init__(self, path: str) -> None:
        self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.fd)
        self._buffer = b""

    def command(self, line: bytes) -> bytes:
        os.write(self.fd, line + b"\r")
        return self.reply()

    def reply(self) -> bytes:
        """The next line, terminator (CR or BEL) included."""
        end = time.monotonic() + DEADLINE_S
        while time.monotonic() < end:
            for index, byte in enumerate(self._buffer):
                if byte in (0x0D, 0x07):
                    line, self._buffer = self._buffer[: index + 1], self._buffer[index + 1 :]
                    return line
            ready, _, _ = select.select([self.fd], [], [], 0.05)
            if ready:
                self._buffer += os.read(self.fd, 4096)
        raise AssertionError(f"no reply within {DEADLINE_S} s (have {self._buffer!r})")

    def close(self) -> None:
        os.close(self.fd)


@pytest.fixture
def server() -> Iterator[SlcanPtyServer]:
    with SlcanPtyServer(poll_interval_s=0.02) as srv:
        yield srv


@pytest.fixture
def host(server: SlcanPtyServer) -> Iterator[RawHost]:
    raw = RawHost(server.tty_path)
    yield raw
    raw.close()


def _frame(aid: int, data: bytes) -> can.Message:
    return can.Message(arbitration_id=aid, data=data, is_extended_id=False)


def test_commands_of_python_can_slcan_are_answered(server: SlcanPtyServer, host: RawHost) -> None:
    assert server.tty_path.startswith("/dev/")
    assert host.command(b"C") == b"\r"
    assert host.command(b"S8") == b"\r" and server.bitrate_bps == 1_000_000
    assert host.command(b"") == b"\r"
    assert host.command(b"V") == b"V1013\r"
    assert host.command(b"v") == b"v1013\r"
    assert host.command(b"N") == b"NSTRD\r"
    assert host.command(b"O") == b"\r" and server.wait_open(DEADLINE_S)
    assert host.command(b"S6") == b"\a"  # no bit-rate change while open
    assert host.command(b"F") == b"F00\r"
    assert host.command(b"M00000000") == b"\r"
    assert host.command(b"Q") == b"\a" and server.bad_lines == 1
    assert host.command(b"C") == b"\r" and not server.is_open


def test_frames_reach_the_host_only_while_open(server: SlcanPtyServer, host: RawHost) -> None:
    server.send(_frame(0x100, b"\x01\x02"))
    assert server.frames_dropped_closed == 1
    assert host.command(b"O") == b"\r"
    server.send(_frame(0x121, bytes.fromhex("0011223344556677")))
    assert host.reply() == b"t12180011223344556677\r"
    assert host.command(b"Z1") == b"\r"
    server.send(_frame(0x7FF, b""))
    line = host.reply()
    assert line.startswith(b"t7FF0") and len(line) == len(b"t7FF0") + 4 + 1


def test_host_frames_are_acknowledged_and_received(server: SlcanPtyServer, host: RawHost) -> None:
    assert host.command(b"t1232AABB") == b"\a"  # channel closed
    assert host.command(b"O") == b"\r"
    assert host.command(b"t1232AABB") == b"z\r"
    assert host.command(b"T1234567881122334455667788") == b"Z\r"
    assert host.command(b"t12") == b"\a"  # malformed
    first, second = server.recv(DEADLINE_S), server.recv(DEADLINE_S)
    assert first is not None and second is not None
    assert (first.arbitration_id, bytes(first.data), first.is_extended_id) == (
        0x123,
        b"\xaa\xbb",
        False,
    )
    assert second.arbitration_id == 0x12345678 and second.is_extended_id
    assert server.recv(0) is None
    assert host.command(b"L") == b"\r"
    assert host.command(b"t1000") == b"\a"  # listen-only: no transmit


def test_a_host_that_does_not_read_causes_counted_overruns() -> None:
    with SlcanPtyServer(tx_buffer_bytes=256, poll_interval_s=0.02) as server:
        host = RawHost(server.tty_path)
        try:
            assert host.command(b"O") == b"\r"
            for _ in range(20_000):  # far more than the pty and the buffer hold
                server.send(_frame(0x100, bytes(8)))
                if server.frames_overrun:
                    break
            assert server.frames_overrun > 0
        finally:
            host.close()


def test_python_can_slcan_talks_to_it_both_ways(server: SlcanPtyServer) -> None:
    bus = can.Bus(
        interface="slcan", channel=server.tty_path, bitrate=1_000_000, sleep_after_open=0, timeout=0
    )
    try:
        assert server.wait_open(DEADLINE_S) and server.bitrate_bps == 1_000_000
        assert bus.get_version(DEADLINE_S) == (10, 13)
        server.send(_frame(0x102, bytes(range(8))))
        received = bus.recv(DEADLINE_S)
        assert received is not None and received.arbitration_id == 0x102
        assert bytes(received.data) == bytes(range(8))
        bus.send(_frame(0x321, b"\x05"))
        echoed = server.recv(DEADLINE_S)
        assert echoed is not None and (echoed.arbitration_id, bytes(echoed.data)) == (
            0x321,
            b"\x05",
        )
    finally:
        bus.shutdown()
    end = time.monotonic() + DEADLINE_S
    while server.is_open and time.monotonic() < end:
        time.sleep(0.01)
    assert not server.is_open  # python-can closes the channel on shutdown


def test_shutdown_stops_the_thread_and_closes_the_pty() -> None:
    server = SlcanPtyServer(poll_interval_s=0.02)
    thread, master = server._thread, server._master
    server.shutdown()
    assert not thread.is_alive()
    with pytest.raises(OSError):
        os.fstat(master)
    server.shutdown()  # twice is harmless


def test_server_errors_belong_to_sim_bus() -> None:
    assert issubclass(SensorSimError, SimBusError)
