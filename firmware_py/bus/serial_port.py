"""A :class:`protocol.transport.Transport` over pyserial's ``serial_for_url``.

One class for every way to reach a chain: a real USB-RS485 adapter (``/dev/ttyUSB0``, or a
stable ``/dev/serial/by-id/...`` link), the pty of an emulator (``/dev/pts/N``), a TCP socket
(``socket://127.0.0.1:PORT``) or pyserial's in-process loopback (``loop://``, which echoes
every byte written). 8N1, no flow control, as DYNAMIXEL wants.

Native ports are opened exclusively (``flock``): a second program on the same chain would
corrupt every exchange, so it gets :class:`~firmware_py.bus.errors.PortBusyError` instead.
Open failures become :class:`~firmware_py.bus.errors.PortNotFoundError`,
:class:`~firmware_py.bus.errors.PortBusyError` or
:class:`~firmware_py.bus.errors.PortPermissionError` naming the port and the usual fix.

Time: the only waiting is pyserial's blocking read with a timeout (no clock is read here).
"""

from __future__ import annotations

import errno
import os

import serial

from firmware_py.bus.errors import (
    BusArgumentError,
    PortBusyError,
    PortError,
    PortIOError,
    PortNotFoundError,
    PortPermissionError,
)

#: Default write timeout [s]: a write blocks at most this long (a pty nobody reads fills up).
WRITE_TIMEOUT_S = 1.0

_NOT_FOUND = frozenset((errno.ENOENT, errno.ENODEV, errno.ENXIO, errno.ECONNREFUSED))
_BUSY = frozenset((errno.EBUSY, errno.EAGAIN, errno.EWOULDBLOCK))
_DENIED = frozenset((errno.EACCES, errno.EPERM))


def is_url(port: str) -> bool:
    """True for pyserial URLs (``socket://``, ``loop://``, ``rfc2217://``, ``spy://``...)."""
    return "://" in port


def _errno_of(exc: BaseException) -> int | None:
    """The OS error number behind a pyserial exception (pyserial drops it for sockets)."""
    for cause in (exc, exc.__cause__, exc.__context__):
        number = getattr(cause, "errno", None)
        if isinstance(number, int):
            return number
    return None


def port_error(port: str, exc: BaseException) -> PortError:
    """The :class:`PortError` subclass for a failed open of ``port``, with the usual fix."""
    number = _errno_of(exc)
    if number == errno.ECONNREFUSED:
        return PortNotFoundError(
            f"{port}: nothing listens there (is `strider sim serve --tcp` running?)", port=port
        )
    if number in _NOT_FOUND:
        return PortNotFoundError(
            f"{port}: no such port (adapter unplugged? see ls /dev/serial/by-id/)", port=port
        )
    if number in _BUSY:
        return PortBusyError(
            f"{port}: port is busy: another program has it open (find it with fuser {port})",
            port=port,
        )
    if number in _DENIED:
        return PortPermissionError(
            f"{port}: permission denied (add the user to the dialout group: "
            "sudo usermod -aG dialout $USER, then log in again)",
            port=port,
        )
    return PortError(f"{port}: cannot open: {exc}", port=port)


class SerialTransport:
    """A half-duplex byte pipe to one chain over a pyserial port (see the module docstring).

    ``baud_bps`` is the line rate [bit/s] (a pty or socket ignores it); ``exclusive`` locks a
    native port against a second opener; ``write_timeout_s`` [s] bounds a blocked write.
    """

    def __init__(
        self,
        port: str,
        baud_bps: int = 1_000_000,
        *,
        exclusive: bool = True,
        write_timeout_s: float = WRITE_TIMEOUT_S,
    ) -> None:
        self.port = port
        try:
            self._serial = serial.serial_for_url(
                port,
                baudrate=baud_bps,
                timeout=0,
                write_timeout=write_timeout_s,
                exclusive=exclusive,
            )
        except ValueError as exc:  # unknown URL scheme, impossible settings
            raise PortError(f"{port}: cannot open: {exc}", port=port) from exc
        except (serial.SerialException, OSError) as exc:
            raise port_error(port, exc) from exc
        self._timeout_s = 0.0  # the pyserial read timeout currently set [s]

    # --- properties ----------------------------------------------------------------------
    @property
    def baud_bps(self) -> int:
        """The line rate [bit/s] the port is set to."""
        return int(self._serial.baudrate)

    def set_baud(self, baud_bps: int) -> None:
        """Change the line rate [bit/s] (e.g. to scan several rates)."""
        try:
            self._serial.baudrate = baud_bps
        except (ValueError, serial.SerialException, OSError) as exc:
            message = f"{self.port}: cannot set {baud_bps} bps: {exc}"
            raise PortError(message, port=self.port) from exc

    @property
    def device_path(self) -> str | None:
        """The real device file behind a native port (symlinks resolved), ``None`` for URLs."""
        return None if is_url(self.port) else os.path.realpath(self.port)

    def try_low_latency(self) -> bool:
        """Ask the kernel for ASYNC_LOW_LATENCY (Linux, real UARTs); False where refused.

        pyserial raises on a pty and on URLs; this returns False there instead. It does not
        replace setting the FTDI latency timer (see :mod:`firmware_py.bus.latency`).
        """
        setter = getattr(self._serial, "set_low_latency_mode", None)
        if setter is None:
            return False
        try:
            setter(True)
        except (ValueError, OSError, serial.SerialException):
            return False
        return True

    # --- Transport -----------------------------------------------------------------------
    def write(self, data: bytes | bytearray | memoryview) -> None:
        """Send ``data`` whole."""
        try:
            self._serial.write(data)
        except (serial.SerialException, OSError) as exc:
            raise PortIOError(f"{self.port}: write failed: {exc}", port=self.port) from exc

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        """Read ``min_size`` bytes into the start of ``buffer``; fewer only on ``timeout_s`` [s].

        ``min_size == 0`` returns at once with the bytes already waiting (up to
        ``len(buffer)``). The caller's buffer is filled in place; the only allocation is the
        ``bytes`` pyserial's ``read`` returns.
        """
        if not 0 <= min_size <= len(buffer):
            raise BusArgumentError(
                f"{self.port}: min_size {min_size} does not fit a {len(buffer)}-byte buffer"
            )
        ser = self._serial
        try:
            if min_size == 0:
                size = min(ser.in_waiting, len(buffer))
                if size == 0:
                    return 0
            else:
                size = min_size
                timeout = timeout_s if timeout_s > 0.0 else 0.0
                if timeout != self._timeout_s:  # a native port reconfigures on every change
                    ser.timeout = timeout
                    self._timeout_s = timeout
            data = ser.read(size)
        except (serial.SerialException, OSError) as exc:
            raise PortIOError(f"{self.port}: read failed: {exc}", port=self.port) from exc
        n = len(data)
        buffer[:n] = data
        return n

    def flush_input(self) -> None:
        """Discard bytes received but not read yet."""
        try:
            self._serial.reset_input_buffer()
        except (serial.SerialException, OSError) as exc:
            raise PortIOError(f"{self.port}: flush failed: {exc}", port=self.port) from exc

    def close(self) -> None:
        """Release the port (and its exclusive lock); closing twice is harmless."""
        self._serial.close()

    def __enter__(self) -> SerialTransport:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"SerialTransport({self.port!r}, {self.baud_bps})"
