"""RawClient: the request/response exchanges of DYNAMIXEL Protocol 2.0, by address.

One request, then its reply, on one thread (the bus is half duplex; dynamixel.md §7). Packets
are built by :mod:`protocol.dxl` (spec-correct stuffing) and replies read with its stream
parser through :class:`firmware_py.bus.replies.ReplyReader`; timeouts come from the wire-time
model :class:`firmware_py.bus.timing.ReplyTiming`. Every failure is a
:class:`firmware_py.bus.errors.BusError`: :class:`NoReplyError`, :class:`CorruptReplyError`,
:class:`DeviceStatusError` (the device's error in words).

A status with only the alert bit (0x80) means the instruction worked but the motor has a
hardware error: the call succeeds and the ID is added to :attr:`RawClient.alerts`.

:class:`firmware_py.bus.client.DxlClient` adds models, items by name and SI units.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from firmware_py.bus.errors import (
    BusArgumentError,
    BusError,
    CorruptReplyError,
    DeviceStatusError,
    NoReplyError,
)
from firmware_py.bus.replies import ReplyReader
from firmware_py.bus.timing import MIN_STATUS_SIZE, ReplyTiming
from protocol import dxl, tables
from protocol.dxl import BROADCAST_ID, FactoryResetOption, HardwareAlert, Packet, status_exception
from protocol.tables import Item, Model, UnknownNameError
from protocol.transport import Transport

PING_REPLY_SIZE = 14


@dataclass(frozen=True)
class PingReply:
    """What a ping returns: ``model`` is ``None`` when ``protocol.tables`` lacks the number."""

    dxl_id: int
    model_number: int
    firmware_version: int
    model: Model | None

    @property
    def model_name(self) -> str:
        """The model's name, or ``unknown model N``."""
        return self.model.name if self.model else f"unknown model {self.model_number}"


@dataclass
class ScanResult:
    """Motors that answered (by ID) and the errors of IDs that answered badly."""

    found: list[PingReply] = field(default_factory=list)
    errors: list[BusError] = field(default_factory=list)


def _model_for(number: int) -> Model | None:
    try:
        return tables.model(number)
    except UnknownNameError:
        return None


class RawClient:
    """Request/response driver for one chain; ``baud_bps`` [bit/s] feeds the timing model.

    ``status_return_level`` is what the motors are set to (2: every instruction replies; 1:
    only reads and pings, so writes do not wait). ``rx_capacity`` [bytes] bounds one reply.
    """

    def __init__(
        self,
        transport: Transport,
        *,
        baud_bps: int = 1_000_000,
        timing: ReplyTiming | None = None,
        status_return_level: int = 2,
        rx_capacity: int = 8192,
    ) -> None:
        if baud_bps <= 0:
            raise BusArgumentError(f"baud rate {baud_bps} bps must be positive")
        self.transport = transport
        self.baud_bps = baud_bps
        self.timing = timing or ReplyTiming()
        self.status_return_level = status_return_level
        self.alerts: set[int] = set()
        self._reader = ReplyReader(transport, rx_capacity)

    # --- exchanges ------------------------------------------------------------------------
    def _send(self, packet: bytes) -> None:
        self._reader.start()
        self.transport.write(packet)

    def _status(
        self,
        dxl_id: int,
        request_bytes: int,
        action: str,
        item: Item | None,
        reply_bytes: int = MIN_STATUS_SIZE,
    ) -> Packet:
        """The status of ``dxl_id`` for a request just sent; device errors raised in words.

        The first wait covers the whole expected reply (``reply_bytes``): a byte stream may
        deliver it in one piece at its end (USB adapters, the in-process wire).
        """
        t, baud = self.timing, self.baud_bps
        first = t.reply_timeout_s(request_bytes, reply_bytes, baud)
        packet = self._reader.status(dxl_id, first, t.byte_time_s(baud), t.margin_s)
        exc = status_exception(dxl_id, packet.error or 0, packet.raw)
        if packet.error and packet.error & 0x80:
            self.alerts.add(dxl_id)
        else:
            self.alerts.discard(dxl_id)
        if exc is not None and not isinstance(exc, HardwareAlert):
            raise DeviceStatusError(exc, hint=self._hint(exc, action, item), action=action)
        return packet

    def _exchange(
        self, dxl_id: int, packet: bytes, action: str, item: Item | None = None
    ) -> Packet | None:
        """Send ``packet``; wait for its status unless none comes (broadcast, SRL < 2)."""
        self._send(packet)
        if dxl_id == BROADCAST_ID or self.status_return_level < 2:
            return None
        return self._status(dxl_id, len(packet), action, item)

    @staticmethod
    def _hint(exc: dxl.StatusError, action: str, item: Item | None) -> str:
        """What usually causes ``exc`` when doing ``action`` (``""``: the generic words)."""
        if isinstance(exc, dxl.AccessError) and action.startswith("writing"):
            if item is not None and item.eeprom and item.writable:
                return "write to EEPROM while torque is on?"
            if item is not None and not item.writable:
                return "the item is read-only"
        if isinstance(exc, dxl.AccessError) and action.startswith("reading"):
            return "undefined or write-only address?"
        if isinstance(exc, dxl.ResultFail) and exc.alert:
            return "the motor is in a hardware-error shutdown: reboot it first"
        if isinstance(exc, dxl.DataLimitError) and item is not None and item.limit_max:
            return f"value outside {item.limit_min or item.min}..{item.limit_max}"
        return ""

    # --- instructions ---------------------------------------------------------------------
    def ping(self, dxl_id: int) -> PingReply:
        """Model number and firmware version of ``dxl_id`` (0..252)."""
        packet = dxl.build_ping(_unicast(dxl_id))
        self._send(packet)
        status = self._status(dxl_id, len(packet), "pinging", None, PING_REPLY_SIZE)
        return self._ping_reply(status)

    def _ping_reply(self, status: Packet) -> PingReply:
        p = status.params
        if len(p) != 3:
            why = f"ping reply has {len(p)} parameter bytes, expected 3"
            raise CorruptReplyError(status.dxl_id, why, status.raw)
        number = p[0] | p[1] << 8
        return PingReply(status.dxl_id, number, p[2], _model_for(number))

    def broadcast_ping(self) -> list[PingReply]:
        """Every motor that answers a broadcast ping within the window, by ID."""
        self._send(dxl.build_ping(BROADCAST_ID))
        window = self.timing.broadcast_window_s(self.baud_bps)
        packets, _ = self._reader.window(BROADCAST_ID, PING_REPLY_SIZE * 253, window)
        replies = {p.dxl_id: self._ping_reply(p) for p in packets if len(p.params) == 3}
        return [replies[i] for i in sorted(replies)]

    def scan(self, ids: Iterable[int] = range(dxl.MAX_ID + 1)) -> ScanResult:
        """Ping each of ``ids`` in turn; silent IDs are skipped, bad answers kept as errors."""
        result = ScanResult()
        for dxl_id in ids:
            try:
                result.found.append(self.ping(dxl_id))
            except NoReplyError:
                continue
            except (CorruptReplyError, DeviceStatusError) as exc:
                result.errors.append(exc)
        return result

    def read(self, dxl_id: int, address: int, length: int, item: Item | None = None) -> bytes:
        """``length`` bytes from ``address`` of ``dxl_id``; ``item`` only names it in errors."""
        what = item.name if item is not None else f"{length} bytes"
        action = f"reading {what} @{address}"
        packet = dxl.build_read(_unicast(dxl_id), address, length)
        self._send(packet)
        status = self._status(dxl_id, len(packet), action, item, MIN_STATUS_SIZE + length)
        if len(status.params) != length:
            why = f"{action}: {len(status.params)} data bytes, expected {length}"
            raise CorruptReplyError(dxl_id, why, status.raw)
        return status.params

    def write(self, dxl_id: int, address: int, data: bytes, item: Item | None = None) -> None:
        """Write ``data`` at ``address`` (0xFE: every motor, no reply)."""
        what = item.name if item is not None else f"{len(data)} bytes"
        packet = dxl.build_write(dxl_id, address, data)
        self._exchange(dxl_id, packet, f"writing {what} @{address}", item)

    def reboot(self, dxl_id: int) -> None:
        """Reboot ``dxl_id`` (clears a hardware error shutdown)."""
        self._exchange(dxl_id, dxl.build_reboot(dxl_id), "rebooting")

    def factory_reset(self, dxl_id: int, option: FactoryResetOption) -> None:
        """Factory-reset ``dxl_id`` (``ALL``, ``ALL_EXCEPT_ID``, ``ALL_EXCEPT_ID_AND_BAUD``)."""
        self._exchange(dxl_id, dxl.build_factory_reset(dxl_id, option), "factory-resetting")

    def sync_read(self, address: int, length: int, ids: Iterable[int]) -> dict[int, bytes]:
        """Sync Read ``length`` bytes at ``address`` from ``ids``; replies come in that order."""
        order = list(ids)
        packet = dxl.build_sync_read(address, length, order)
        self._send(packet)
        out: dict[int, bytes] = {}
        for dxl_id in order:
            request = 0 if out else len(packet)
            reply = MIN_STATUS_SIZE + length
            status = self._status(dxl_id, request, "sync reading", None, reply)
            if len(status.params) != length:
                why = f"sync read: {len(status.params)} data bytes, expected {length}"
                raise CorruptReplyError(dxl_id, why, status.raw)
            out[dxl_id] = status.params
        return out

    def sync_write(self, address: int, length: int, data: Mapping[int, bytes]) -> None:
        """Sync Write ``length`` bytes at ``address``: ``data[id]`` to each motor (no reply)."""
        self._send(dxl.build_sync_write(address, length, data.items()))


def _unicast(dxl_id: int) -> int:
    if not isinstance(dxl_id, int) or not 0 <= dxl_id <= dxl.MAX_ID:
        raise BusArgumentError(f"ID {dxl_id!r} must be 0..252 here")
    return dxl_id
