"""The in-process wire: a :class:`protocol.transport.Transport` straight into a :class:`Chain`.

Lockstep and deterministic: :meth:`InProcessTransport.write` hands the bytes to the chain,
which executes them and produces the reply bytes at once; nothing waits on a clock. The
transport keeps a *virtual* wire clock so that timing still means something:

* each reply becomes readable at its simulated arrival time (request bytes, Return Delay
  Times, reply bytes at the chain's baud rate, injected delays);
* :meth:`read_into` with ``timeout_s`` returns the bytes that arrive within ``timeout_s`` of
  virtual time after the previous read or write; fewer than ``min_size`` means a timeout, and
  the virtual clock moves to the deadline (a late reply stays queued and shows up in a later
  read, like a stale reply on a real bus, unless :meth:`flush_input` drops it);
* ``last_wire_time_s`` is the simulated duration of the transactions completed by the last
  write (what a lockstep bus master reports as its round-trip time); ``last_transaction`` the
  chain's record of the last one; ``now_s`` the virtual clock [s].

With ``timing=False`` every reply is readable at once. Not thread-safe (one bus, one thread).
"""

from __future__ import annotations

from collections import deque

from sim_bus.dxl.chain import Chain
from sim_bus.dxl.errors import DxlSimError
from sim_bus.dxl.wire import Transaction


class InProcessTransport:
    """A Transport whose other end is ``chain`` (see the module docstring)."""

    def __init__(self, chain: Chain, *, timing: bool = True) -> None:
        self.chain = chain
        self.timing = timing
        self.now_s = 0.0
        self.last_wire_time_s = 0.0
        self.last_transaction: Transaction | None = None
        self._busy_until_s = 0.0
        self._queue: deque[tuple[float, bytes]] = deque()
        self._closed = False

    def write(self, data: bytes | bytearray | memoryview) -> None:
        """Send ``data``; the chain executes every instruction it completes."""
        if self._closed:
            raise DxlSimError(f"{self.chain.name}: write on a closed transport")
        now = self.now_s
        start = max(now, self._busy_until_s)
        total = 0.0
        queue, timing = self._queue, self.timing
        for tx in self.chain.process(data):
            for reply in tx.replies:
                queue.append((start + reply.end_s if timing else now, reply.data))
            start += tx.duration_s
            total += tx.duration_s
            self.last_transaction = tx
        self._busy_until_s = start
        self.last_wire_time_s = total

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        """Copy up to ``len(buffer)`` arrived bytes into ``buffer``; see the module docstring."""
        if self._closed:
            raise DxlSimError(f"{self.chain.name}: read on a closed transport")
        deadline = self.now_s + max(0.0, timeout_s)
        size = len(buffer)
        count = 0
        queue = self._queue
        while queue and count < size:
            arrival, chunk = queue[0]
            if arrival > deadline:
                break
            take = min(size - count, len(chunk))
            if take == len(chunk):
                buffer[count : count + take] = chunk
                queue.popleft()
            else:
                buffer[count : count + take] = chunk[:take]
                queue[0] = (arrival, chunk[take:])
            count += take
            self.now_s = max(self.now_s, arrival)
            if count >= min_size and (not queue or queue[0][0] > self.now_s):
                break
        if count < min_size:
            self.now_s = deadline
        return count

    @property
    def in_waiting(self) -> int:
        """Bytes queued (arrived or still on their way)."""
        return sum(len(chunk) for _, chunk in self._queue)

    def flush_input(self) -> None:
        """Drop every queued reply byte."""
        self._queue.clear()

    def advance(self, dt_s: float) -> None:
        """Move the virtual wire clock on by ``dt_s`` [s] (e.g. the rest of a 5 ms cycle)."""
        self.now_s += dt_s

    def close(self) -> None:
        self._queue.clear()
        self._closed = True
