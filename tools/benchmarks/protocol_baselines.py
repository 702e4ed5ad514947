"""Baselines for ``strider bench protocol``: the same cycle done by other means.

* :class:`SdkCycle` — ROBOTIS ``dynamixel_sdk`` (GroupSyncWrite with ``changeParam`` per motor,
  GroupSyncRead ``txRxPacket`` over an in-memory port, ``getData`` plus sign conversion for
  every field), the reference a user would reach for;
* :class:`GenericCycle` — :mod:`protocol.dxl`'s allocating general API (``build_sync_write``
  and the :class:`protocol.dxl.StreamParser`, fields decoded by the control-table block).

Both take the chain ID lists and a workload with ``goal`` (the control-table item written),
``block`` (the block layout read), ``goals`` (one int array per chain, raw units) and
``replies`` (the reply bytes per chain).
"""

from __future__ import annotations

import importlib.metadata
import struct
from collections.abc import Sequence
from typing import Any

from protocol.dxl import Packet, StreamParser, build_sync_write


class GenericCycle:
    """The same work through the allocating general API: builders and the stream parser."""

    name = "protocol.dxl builders + StreamParser"

    def __init__(self, chains: Sequence[Sequence[int]], work: Any) -> None:
        self.chains = chains
        self.work = work
        self.parser = StreamParser()
        fmt = {1: "b", 2: "h", 4: "i"}[work.goal.size]
        self.item = struct.Struct("<" + (fmt if work.goal.signed else fmt.upper()))

    def __call__(self) -> None:
        work = self.work
        for k, ids in enumerate(self.chains):
            values = work.goals[k].tolist()
            build_sync_write(
                work.goal.address,
                work.goal.size,
                [(i, self.item.pack(v)) for i, v in zip(ids, values, strict=True)],
            )
            decoded = [
                work.block.decode(item.params)
                for item in self.parser.feed(work.replies[k])
                if isinstance(item, Packet)
            ]
            if len(decoded) != len(ids):
                raise RuntimeError(f"{len(decoded)} replies parsed for {len(ids)} motors")


class _SdkPort:
    """In-memory port for ``dynamixel_sdk``: serves a prepared reply after each request."""

    def __init__(self) -> None:
        self.is_using = False
        self.reply = b""
        self.rx = bytearray()

    def clearPort(self) -> None:
        self.rx.clear()

    def writePort(self, packet: list[int]) -> int:
        self.rx += self.reply
        return len(packet)

    def readPort(self, length: int) -> bytes:
        out = bytes(self.rx[:length])
        del self.rx[:length]
        return out

    def setPacketTimeout(self, packet_length: int) -> None:
        pass

    def isPacketTimeout(self) -> bool:
        return not self.rx


class SdkCycle:
    """The same work through ROBOTIS ``dynamixel_sdk``: GroupSyncWrite, GroupSyncRead, getData."""

    def __init__(self, chains: Sequence[Sequence[int]], work: Any) -> None:
        import dynamixel_sdk as sdk

        try:
            version = importlib.metadata.version("dynamixel-sdk")
        except importlib.metadata.PackageNotFoundError:
            version = "(version unknown)"
        self.name = f"dynamixel_sdk {version}"
        self.chains = chains
        self.work = work
        ph = sdk.Protocol2PacketHandler()
        self.writes: list[Any] = []
        self.reads: list[Any] = []
        self.ports: list[_SdkPort] = []
        b, g = work.block, work.goal
        for ids in self.chains:
            write_port, read_port = _SdkPort(), _SdkPort()
            write = sdk.GroupSyncWrite(write_port, ph, g.address, g.size)
            read = sdk.GroupSyncRead(read_port, ph, b.address, b.length)
            for i in ids:
                write.addParam(i, [0] * g.size)
                read.addParam(i)
            self.writes.append(write)
            self.reads.append(read)
            self.ports.append(read_port)

    def __call__(self) -> None:
        work = self.work
        b, size = work.block, work.goal.size
        for k, ids in enumerate(self.chains):
            write = self.writes[k]
            for i, v in zip(ids, work.goals[k].tolist(), strict=True):
                # GroupSyncWrite takes the item bytes already split little-endian.
                write.changeParam(i, [(v >> (8 * n)) & 0xFF for n in range(size)])
            write.txPacket()
            self.ports[k].reply = work.replies[k]
            read = self.reads[k]
            read.txRxPacket()
            for i in ids:
                for field in b.fields:
                    raw = read.getData(i, b.address + field.offset, field.size)
                    if field.signed and raw >= 1 << (8 * field.size - 1):
                        raw -= 1 << (8 * field.size)
