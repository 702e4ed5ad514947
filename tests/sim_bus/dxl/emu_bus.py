"""The emulated DYNAMIXEL bus tests' host: one request/response helper over two wires.

:class:`Bus` sends an instruction built with ``protocol.dxl`` and collects the replies with the
protocol's stream parser, over either wire:

* ``inprocess`` — :class:`sim_bus.dxl.InProcessTransport` (lockstep; silence is immediate);
* ``pty`` — a :class:`sim_bus.dxl.BusServer` thread serving a pty, opened with pyserial
  (real time; silence costs ``SILENCE_S``).

The ``bus_factory`` fixture (``conftest.py``, parametrised over both) builds a fresh chain
per call and cleans up.
"""

from __future__ import annotations

import select
import time
from collections.abc import Callable
from contextlib import AbstractContextManager

import serial

from protocol import dxl
from sim_bus.dxl import Chain, InProcessTransport

DEADLINE_S = 2.0
SILENCE_S = 0.03


class InProcessLink:
    def __init__(self, chain: Chain) -> None:
        self.transport = InProcessTransport(chain)
        self._buf = bytearray(4096)

    def write(self, data: bytes) -> None:
        self.transport.write(data)

    def read(self, timeout_s: float) -> bytes:
        count = self.transport.read_into(self._buf, 1, timeout_s)
        return bytes(self._buf[:count])

    def flush_input(self) -> None:
        self.transport.flush_input()

    def wait(self, seconds: float, chain: Chain) -> None:
        chain.advance(seconds)


class PtyLink:
    def __init__(self, path: str) -> None:
        self.port = serial.Serial(path, baudrate=1_000_000, timeout=0)

    def write(self, data: bytes) -> None:
        self.port.write(data)

    def read(self, timeout_s: float) -> bytes:
        ready, _, _ = select.select([self.port.fileno()], [], [], timeout_s)
        return self.port.read(4096) if ready else b""

    def flush_input(self) -> None:
        self.port.reset_input_buffer()

    def wait(self, seconds: float, chain: Chain) -> None:
        time.sleep(seconds)

    def close(self) -> None:
        self.port.close()


class Bus:
    """A tiny synchronous host: send one instruction, collect the replies."""

    def __init__(
        self, chain: Chain, link: InProcessLink | PtyLink, lock: AbstractContextManager
    ) -> None:
        self.chain, self.link, self.lock = chain, link, lock
        self.model = chain.devices[0].model

    def exchange(
        self, packet: bytes, replies: int = 1, fast: tuple[int, ...] | None = None
    ) -> list[dxl.Packet | dxl.FastReply]:
        """The first ``replies`` packets answered to ``packet`` (fewer after a timeout)."""
        parser = dxl.StreamParser()
        if fast is not None:
            parser.expect_fast_reply(fast)
        self.link.flush_input()
        self.link.write(packet)
        out: list[dxl.Packet | dxl.FastReply] = []
        wait_s = SILENCE_S if replies == 0 else DEADLINE_S
        end = time.monotonic() + wait_s
        while len(out) < max(replies, 1) and time.monotonic() < end:
            data = self.link.read(max(0.0, end - time.monotonic()))
            out += [p for p in parser.feed(data) if not isinstance(p, dxl.Discard)]
            if isinstance(self.link, InProcessLink) and not data:
                break
        return out

    def status(self, packet: bytes) -> dxl.Packet:
        """The one status packet answered to ``packet``."""
        got = self.exchange(packet)
        assert len(got) == 1 and isinstance(got[0], dxl.Packet), f"no single reply: {got}"
        return got[0]

    def silent(self, packet: bytes) -> None:
        """Assert that nobody answers ``packet``."""
        got = self.exchange(packet, replies=0)
        assert got == [], f"unexpected reply {got}"

    def write(self, dxl_id: int, name: str, value: int) -> int:
        """Write item ``name``; the ERR byte of the reply."""
        item = self.model.item(name)
        return self.status(dxl.build_write(dxl_id, item.address, item.encode(value))).error

    def read(self, dxl_id: int, name: str) -> int:
        item = self.model.item(name)
        reply = self.status(dxl.build_read(dxl_id, item.address, item.size))
        assert reply.error & 0x7F == 0, f"read {name}: ERR 0x{reply.error:02X}"
        return item.decode(reply.params)

    def wait(self, seconds: float) -> None:
        """Let the motors run for ``seconds`` (lockstep: advance; pty: real time)."""
        self.link.wait(seconds, self.chain)


BusFactory = Callable[..., Bus]
