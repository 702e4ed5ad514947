"""python-can's SLCAN bus, reading what has arrived in one system call instead of per byte.

python-can 4.x (``can.interfaces.slcan.slcanBus._read``) reads a serial port one byte per
``read(1)``: about 20 system calls per sensor frame, 17.5 frames per 5 ms cycle, which is
1-7 ms of every cycle on a pty (``strider bench can``: median 1.2 ms, p99 7.4 ms). In real time
that alone can miss the deadline. :class:`ChunkedSlcanBus` takes everything waiting at once and
hands out one line (with its terminator, as python-can's own parser expects) per call; waits
with a timeout (python-can's start-up exchanges) fall back to python-can's own reader, which
shares the same buffer. Frames and their order are unchanged.
"""

from __future__ import annotations

import can
from can.interfaces.slcan import slcanBus

from firmware_py.sensors import CanBusConfig, SensorBusError, open_bus

_TERMINATORS = (b"\r", b"\a")


class ChunkedSlcanBus(slcanBus):
    """An SLCAN bus whose non-blocking reads take every waiting byte at once."""

    def _line(self) -> str | None:
        """The first complete line in the buffer (removed from it), or None."""
        buffer = self._buffer
        ends = [i for i in (buffer.find(t) for t in _TERMINATORS) if i >= 0]
        if not ends:
            return None
        end = min(ends) + 1
        line = buffer[:end].decode()
        del buffer[:end]
        return line

    def _read(self, timeout: float | None) -> str | None:
        line = self._line()
        if line is not None:
            return line
        if timeout is not None and timeout > 0.0:
            return super()._read(timeout)
        port = self.serialPortOrig
        waiting = port.in_waiting
        if waiting:
            self._buffer += port.read(waiting)
        return self._line()


def open_sensor_bus(config: CanBusConfig) -> can.BusABC:
    """The sensor bus of ``config``: :class:`ChunkedSlcanBus` for ``slcan``, else python-can's."""
    if config.interface != "slcan":
        return open_bus(config)
    try:
        return ChunkedSlcanBus(
            channel=config.channel,
            bitrate=config.bitrate_bps,
            sleep_after_open=config.slcan_sleep_after_open_s,
            timeout=0.0,
        )
    except (can.CanError, OSError, ValueError) as exc:
        raise SensorBusError(f"cannot open CAN bus {config.spec!r}: {exc}") from exc
