"""The telemetry's Zenoh names and the endpoint rule, shared by the robot and the host.

Key expressions: ``strider/<robot>/telemetry`` for the records, ``.../schema`` for the
queryable that answers the schema description. Endpoints: ``tcp/A.B.C.D:PORT`` only, the host
a unicast IPv4 address (loopback by default, a robot's address when given); wildcard,
multicast and broadcast addresses, host names and other protocols are refused. Pure functions;
each raises :class:`TelemetryNameError` naming the value, which the firmware and the host turn
into their own package's error.
"""

from __future__ import annotations

import ipaddress
import re

from protocol.errors import ProtocolError

_ROBOT_NAME = re.compile(r"[A-Za-z0-9_\-]+")
_BROADCAST = ipaddress.IPv4Address("255.255.255.255")


class TelemetryNameError(ProtocolError, ValueError):
    """A robot name or a Zenoh endpoint the telemetry does not accept (names the value)."""


def telemetry_key(robot: str) -> str:
    """``strider/<robot>/telemetry``: the key of the telemetry records."""
    if not _ROBOT_NAME.fullmatch(robot):
        raise TelemetryNameError(f"robot name {robot!r}: use letters, digits, '_' and '-' only")
    return f"strider/{robot}/telemetry"


def schema_key(robot: str) -> str:
    """``strider/<robot>/telemetry/schema``: the queryable answering the schema description."""
    return telemetry_key(robot) + "/schema"


def parse_endpoint(value: str) -> str:
    """``tcp/A.B.C.D:PORT`` from ``tcp/HOST:PORT``, ``HOST:PORT`` or ``PORT`` (host 127.0.0.1)."""
    text = value.strip()
    if text.startswith("tcp/"):
        text = text[4:]
    elif "/" in text:
        raise TelemetryNameError(f"zenoh endpoint {value!r}: only tcp/ endpoints are allowed")
    host, sep, port_text = text.rpartition(":")
    if not sep:
        host, port_text = "127.0.0.1", text
    try:
        address = ipaddress.IPv4Address(host)
        port = int(port_text)
    except ValueError as exc:
        raise TelemetryNameError(
            f"zenoh endpoint {value!r}: expected tcp/<IPv4 address>:<port> ({exc})"
        ) from exc
    if address.is_unspecified or address.is_multicast or address == _BROADCAST:
        raise TelemetryNameError(
            f"zenoh endpoint {value!r}: {address} is not a unicast address "
            "(wildcard, multicast and broadcast are never used)"
        )
    if not 1 <= port <= 65535:
        raise TelemetryNameError(f"zenoh endpoint {value!r}: port {port} outside 1..65535")
    return f"tcp/{address}:{port}"
