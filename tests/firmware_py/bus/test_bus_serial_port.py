"""SerialTransport: pyserial URLs and ptys, read_into semantics, clear open errors."""

from __future__ import annotations

import errno
import gc
import os
import socket
import sys
import threading
import tty
from collections.abc import Iterator

import pytest
import serial

from firmware_py.bus import (
    BusArgumentError,
    PortBusyError,
    PortError,
    PortIOError,
    PortNotFoundError,
    PortPermissionError,
    SerialTransport,
    serial_port,
)
from firmware_py.errors import FirmwareError


@pytest.fixture
def pty() -> Iterator[tuple[int, str]]:
    """A raw pty: the master fd (the "device" side) and the slave path to open."""
    master, slave = os.openpty()
    for fd in (master, slave):
        tty.setraw(fd)
    yield master, os.ttyname(slave)
    os.close(master)
    os.close(slave)


def test_pty_write_and_read_into_preallocated_buffer(pty: tuple[int, str]) -> None:
    master, path = pty
    with SerialTransport(path, 1_000_000) as port:
        port.write(b"\xff\xff\xfd\x00\x01\x03\x00\x01\x19\x4e")
        assert os.read(master, 64) == b"\xff\xff\xfd\x00\x01\x03\x00\x01\x19\x4e"
        os.write(master, b"0123456789")
        buffer = bytearray(16)
        assert port.read_into(buffer, 4, 1.0) == 4
        assert buffer[:4] == b"0123"
        view = memoryview(buffer)[4:]
        assert port.read_into(view, 6, 1.0) == 6
        assert buffer[:10] == b"0123456789"
        assert port.device_path == os.path.realpath(path)


def test_read_into_returns_short_only_at_the_timeout(pty: tuple[int, str]) -> None:
    master, path = pty
    with SerialTransport(path) as port:
        os.write(master, b"abc")
        buffer = bytearray(8)
        assert port.read_into(buffer, 5, 0.05) == 3
        assert buffer[:3] == b"abc"
        assert port.read_into(buffer, 1, 0.0) == 0


def test_min_size_zero_takes_what_is_waiting(pty: tuple[int, str]) -> None:
    master, path = pty
    with SerialTransport(path) as port:
        buffer = bytearray(4)
        assert port.read_into(buffer, 0, 1.0) == 0
        os.write(master, b"abcdef")
        assert port.read_into(buffer, 4, 1.0) == 4
        assert port.read_into(buffer, 0, 1.0) == 2
        assert buffer[:2] == b"ef"


def test_min_size_larger_than_the_buffer_is_refused(pty: tuple[int, str]) -> None:
    _, path = pty
    with SerialTransport(path) as port, pytest.raises(BusArgumentError, match="min_size 9"):
        port.read_into(bytearray(8), 9, 0.1)


def test_flush_input_drops_stale_bytes(pty: tuple[int, str]) -> None:
    master, path = pty
    with SerialTransport(path) as port:
        os.write(master, b"stale")
        buffer = bytearray(8)
        assert port.read_into(buffer, 1, 1.0) == 1  # the bytes have arrived
        port.flush_input()
        os.write(master, b"new")
        assert port.read_into(buffer, 3, 1.0) == 3
        assert buffer[:3] == b"new"


def test_second_open_of_a_port_is_busy(pty: tuple[int, str]) -> None:
    _, path = pty
    with SerialTransport(path), pytest.raises(PortBusyError, match="busy") as exc:
        SerialTransport(path)
    assert exc.value.port == path
    SerialTransport(path).close()  # free again once the first one closed


def test_missing_port_is_named() -> None:
    with pytest.raises(PortNotFoundError, match="/dev/ttyUSB_missing: no such port"):
        SerialTransport("/dev/ttyUSB_missing")


def test_permission_denied_says_how_to_fix(monkeypatch: pytest.MonkeyPatch) -> None:
    def denied(*args: object, **kwargs: object) -> None:
        raise serial.SerialException(errno.EACCES, "could not open port: Permission denied")

    monkeypatch.setattr(serial_port.serial, "serial_for_url", denied)
    with pytest.raises(PortPermissionError, match="dialout"):
        SerialTransport("/dev/ttyUSB0")


def test_ebusy_is_busy(monkeypatch: pytest.MonkeyPatch) -> None:
    def busy(*args: object, **kwargs: object) -> None:
        raise serial.SerialException(errno.EBUSY, "could not open port: Device or resource busy")

    monkeypatch.setattr(serial_port.serial, "serial_for_url", busy)
    with pytest.raises(PortBusyError):
        SerialTransport("/dev/ttyUSB0")


def test_unknown_url_scheme_and_refused_socket() -> None:
    with pytest.raises(PortError, match="nosuch://x"):
        SerialTransport("nosuch://x")
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    listener.close()  # nobody listens there any more
    with pytest.raises(PortNotFoundError, match="nothing listens"):
        SerialTransport(f"socket://127.0.0.1:{port}")


def test_errors_are_firmware_errors() -> None:
    assert issubclass(PortError, FirmwareError)


def test_loop_url_echoes_and_has_no_device_path() -> None:
    with SerialTransport("loop://", 57_600) as port:
        assert port.device_path is None
        assert port.baud_bps == 57_600
        port.set_baud(1_000_000)
        assert port.baud_bps == 1_000_000
        port.write(b"ping")
        buffer = bytearray(8)
        assert port.read_into(buffer, 4, 1.0) == 4
        assert buffer[:4] == b"ping"
        assert not port.try_low_latency()


def test_low_latency_mode_is_refused_on_a_pty(pty: tuple[int, str]) -> None:
    _, path = pty
    with SerialTransport(path) as port:
        assert port.try_low_latency() is False


def test_socket_url_round_trip() -> None:
    listener = socket.create_server(("127.0.0.1", 0))
    port_number = listener.getsockname()[1]

    def echo_upper() -> None:
        conn, _ = listener.accept()
        with conn:
            conn.sendall(conn.recv(64).upper())

    thread = threading.Thread(target=echo_upper, daemon=True)
    thread.start()
    with SerialTransport(f"socket://127.0.0.1:{port_number}") as port:
        port.write(b"status")
        buffer = bytearray(6)
        assert port.read_into(buffer, 6, 2.0) == 6
        assert buffer == b"STATUS"
    thread.join(2.0)
    listener.close()


def test_io_on_a_closed_peer_is_a_port_io_error() -> None:
    listener = socket.create_server(("127.0.0.1", 0))
    port_number = listener.getsockname()[1]
    with SerialTransport(f"socket://127.0.0.1:{port_number}") as port:
        conn, _ = listener.accept()
        conn.close()
        listener.close()
        with pytest.raises(PortIOError, match="read failed"):
            port.read_into(bytearray(4), 4, 1.0)


def test_request_reply_cycles_do_not_grow_memory(pty: tuple[int, str]) -> None:
    """The runtime reuses this transport every 5 ms: nothing may survive a cycle."""
    master, path = pty
    request, reply = bytes(10), bytes(range(14))
    buffer = bytearray(64)
    view = memoryview(buffer)

    def cycles(n: int) -> int:
        start = sys.getallocatedblocks()
        for _ in range(n):
            port.write(request)
            os.read(master, 64)
            os.write(master, reply)
            port.read_into(buffer, 11, 1.0)
            port.read_into(view[11:], 3, 1.0)
        return sys.getallocatedblocks() - start

    with SerialTransport(path) as port:
        cycles(100)  # warm up
        gc.collect()
        gc.freeze()
        try:
            small, large = cycles(200), cycles(2000)
        finally:
            gc.unfreeze()
    assert large <= small + 16, (small, large)
