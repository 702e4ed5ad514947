"""A transport wrapper that adds up the wire time the bus master used, cycle by cycle.

The emulator's in-process wire (:class:`sim_bus.dxl.InProcessTransport`) knows how long each
write's transactions take on the wire at the chain's baud rate (``last_wire_time_s``: request,
Return Delay Times, replies). :class:`MeteredTransport` passes every call on unchanged and
sums those durations into ``wire_s`` until the glue takes them (:meth:`take`): the wire time
of one cycle's Sync Read and Sync Write on that chain, which must fit the 5 ms period.
"""

from __future__ import annotations

from sim_bus.dxl import InProcessTransport


class MeteredTransport:
    """``inner`` with the wire time of its writes summed (a ``protocol.transport.Transport``)."""

    def __init__(self, inner: InProcessTransport) -> None:
        self.inner = inner
        self.wire_s = 0.0

    def write(self, data: bytes | bytearray | memoryview) -> None:
        self.inner.write(data)
        self.wire_s += self.inner.last_wire_time_s

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        return self.inner.read_into(buffer, min_size, timeout_s)

    def flush_input(self) -> None:
        self.inner.flush_input()

    def close(self) -> None:
        self.inner.close()

    def take(self) -> float:
        """The wire time summed since the last call [s], and start again from 0."""
        value, self.wire_s = self.wire_s, 0.0
        return value
