"""The byte seam: how a bus master reaches a chain of motors.

The same protocol code runs against every backend: the emulator's in-process wire (lockstep),
a pty or TCP socket served by a separate emulator process, or a real USB-RS485 adapter
(``/dev/ttyUSB0``). Swapping them is a change of port name, nothing else.

This module only declares the interface; implementations live with whoever owns the bytes
(``sim_bus`` for the emulated wire, ``firmware_py`` for pyserial ports).
"""

from __future__ import annotations

from typing import Protocol


class Transport(Protocol):
    """A half-duplex byte pipe to one RS-485 chain."""

    def write(self, data: bytes | bytearray | memoryview) -> None:
        """Send ``data`` whole (one instruction packet, or several back to back)."""
        ...

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        """Read at least ``min_size`` bytes into ``buffer`` (at most ``len(buffer)``).

        Returns the number of bytes read, fewer than ``min_size`` only when ``timeout_s``
        [s] passed first. Never allocates a new buffer: the hot path reads into
        preallocated memory.
        """
        ...

    def flush_input(self) -> None:
        """Discard bytes received but not read (stale replies before a new request)."""
        ...

    def close(self) -> None:
        """Release the port."""
        ...
