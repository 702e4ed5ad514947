"""A tiny scripted Transport and a table-backed fake motor for the bus client's unit tests.

The emulator (``sim_bus.dxl``) is the real fake; these stay small so that one test shows one
behaviour of the client (garbage, corruption, error bytes, timeouts) byte for byte.
"""

from __future__ import annotations

from collections.abc import Callable

from protocol import dxl, tables
from protocol.dxl import Instruction, StreamParser

Responder = Callable[[bytes], bytes]


class ScriptedTransport:
    """Answers each write with the next scripted reply (bytes, or a function of the request).

    ``read_into`` returns ``min_size`` bytes when that many are queued, else everything queued
    (what a real port returns at its timeout); every timeout asked for is kept in ``timeouts``.
    """

    def __init__(self, *replies: bytes | Responder) -> None:
        self.replies = list(replies)
        self.written: list[bytes] = []
        self.timeouts: list[float] = []
        self.rx = bytearray()
        self.flushes = 0
        self.closed = False

    def write(self, data: bytes | bytearray | memoryview) -> None:
        request = bytes(data)
        self.written.append(request)
        if self.replies:
            reply = self.replies.pop(0)
            self.rx += reply(request) if callable(reply) else reply

    def read_into(self, buffer: bytearray | memoryview, min_size: int, timeout_s: float) -> int:
        self.timeouts.append(timeout_s)
        n = min(len(self.rx), len(buffer))
        if n >= min_size:
            n = min_size
        buffer[:n] = self.rx[:n]
        del self.rx[:n]
        return n

    def flush_input(self) -> None:
        self.flushes += 1
        self.rx.clear()

    def close(self) -> None:
        self.closed = True


class TableMotor:
    """A fake motor with a control-table memory: answers ping, read and write (as a responder).

    Writes of EEPROM items while torque is on get Access Error, like a real PRO; nothing else
    is modelled (no ranges, no limits): the client must check those before sending.
    """

    def __init__(self, dxl_id: int = 1, model: str = "H54-200-S500-R", firmware: int = 38) -> None:
        self.dxl_id = dxl_id
        self.model = tables.model(model)
        self.firmware = firmware
        self.memory = bytearray(self.model.table.size)
        for item in self.model.table:
            value = item.initial_value()
            if value is not None:
                item.pack_into(self.memory, item.address, value)
        self.model.item("model_number").pack_into(self.memory, 0, self.model.number)

    def set(self, name: str, raw: int) -> None:
        item = self.model.item(name)
        item.pack_into(self.memory, item.address, raw)

    def get(self, name: str) -> int:
        item = self.model.item(name)
        return item.decode(self.memory, item.address)

    def __call__(self, request: bytes) -> bytes:
        (packet,) = StreamParser().feed(request)
        if packet.dxl_id not in (self.dxl_id, dxl.BROADCAST_ID):
            return b""
        code, p = packet.instruction, packet.params
        if code == Instruction.PING:
            body = bytes((self.model.number & 0xFF, self.model.number >> 8, self.firmware))
            return dxl.build_status(self.dxl_id, 0, body)
        if code == Instruction.READ:
            address, length = p[0] | p[1] << 8, p[2] | p[3] << 8
            return dxl.build_status(self.dxl_id, 0, self.memory[address : address + length])
        if code == Instruction.WRITE:
            address, data = p[0] | p[1] << 8, p[2:]
            item = self.model.item_at(address)
            if item is not None and item.eeprom and self.get("torque_enable"):
                return dxl.build_status(self.dxl_id, dxl.ErrorNumber.ACCESS)
            self.memory[address : address + len(data)] = data
            return b"" if packet.dxl_id == dxl.BROADCAST_ID else dxl.build_status(self.dxl_id)
        return dxl.build_status(self.dxl_id, dxl.ErrorNumber.INSTRUCTION)


def motor_transport(motor: TableMotor, requests: int = 64) -> ScriptedTransport:
    """A transport whose next ``requests`` writes are all answered by ``motor``."""
    return ScriptedTransport(*([motor] * requests))
