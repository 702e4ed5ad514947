"""The host side of a DYNAMIXEL chain: serial transport, latency check, request/response client.

* :class:`SerialTransport` — a :class:`protocol.transport.Transport` over pyserial
  (``/dev/ttyUSB0``, a pty, ``socket://HOST:PORT``, ``loop://``), exclusive open, clear errors.
* :func:`read_latency_timer` / :func:`latency_warning` — the FTDI latency timer of a USB adapter.
* :class:`DxlClient` — ping, scan, read/write bytes or items by name (SI units, range-checked),
  reboot, factory reset, sync read/write; timeouts from :class:`ReplyTiming`.
* :mod:`firmware_py.bus.errors` — every failure, all :class:`firmware_py.errors.FirmwareError`.
"""

from firmware_py.bus.client import DxlClient
from firmware_py.bus.errors import (
    BusArgumentError,
    BusError,
    CorruptReplyError,
    DeviceStatusError,
    ItemAccessError,
    NoReplyError,
    PortBusyError,
    PortError,
    PortIOError,
    PortNotFoundError,
    PortPermissionError,
    UnknownItemError,
    UnknownModelError,
    ValueRangeError,
    WrongModelError,
)
from firmware_py.bus.latency import (
    LatencyTimer,
    latency_report,
    latency_warning,
    read_latency_timer,
    reply_margin_s,
)
from firmware_py.bus.raw import PingReply, RawClient, ScanResult
from firmware_py.bus.serial_port import SerialTransport
from firmware_py.bus.timing import ReplyTiming

__all__ = [
    "BusArgumentError",
    "BusError",
    "CorruptReplyError",
    "DeviceStatusError",
    "DxlClient",
    "ItemAccessError",
    "LatencyTimer",
    "NoReplyError",
    "PingReply",
    "PortBusyError",
    "PortError",
    "PortIOError",
    "PortNotFoundError",
    "PortPermissionError",
    "RawClient",
    "ReplyTiming",
    "ScanResult",
    "SerialTransport",
    "UnknownItemError",
    "UnknownModelError",
    "ValueRangeError",
    "WrongModelError",
    "latency_report",
    "latency_warning",
    "read_latency_timer",
    "reply_margin_s",
]
