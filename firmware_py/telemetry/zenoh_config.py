"""Zenoh session configuration for telemetry: loopback only, no scouting, explicit endpoints.

The project never lets Zenoh pick interfaces: mode ``peer``, ``listen/endpoints`` and
``connect/endpoints`` set from ``--zenoh-listen`` / ``--zenoh-connect`` (both explicitly, an
empty list included, since a peer's default is to listen on every interface), and multicast and
gossip scouting switched off. Every endpoint must be ``tcp/127.x.y.z:<port>``.
"""

from __future__ import annotations

import ipaddress
import json
import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

from firmware_py.telemetry.errors import TelemetryError

if TYPE_CHECKING:
    import zenoh

_ROBOT_NAME = re.compile(r"[A-Za-z0-9_\-]+")


def telemetry_key(robot: str) -> str:
    """``strider/<robot>/telemetry``: the key of the telemetry records."""
    if not _ROBOT_NAME.fullmatch(robot):
        raise TelemetryError(f"robot name {robot!r}: use letters, digits, '_' and '-' only")
    return f"strider/{robot}/telemetry"


def schema_key(robot: str) -> str:
    """``strider/<robot>/telemetry/schema``: queryable answering the schema description."""
    return telemetry_key(robot) + "/schema"


def loopback_endpoint(value: str) -> str:
    """``tcp/127.x.y.z:port`` from ``tcp/HOST:PORT``, ``HOST:PORT`` or ``PORT``.

    Raises :class:`TelemetryError` naming the value for anything not on 127.0.0.0/8.
    """
    text = value.strip()
    if text.startswith("tcp/"):
        text = text[4:]
    elif "/" in text:
        raise TelemetryError(f"zenoh endpoint {value!r}: only tcp/ endpoints are allowed")
    host, sep, port_text = text.rpartition(":")
    if not sep:
        host, port_text = "127.0.0.1", text
    try:
        address = ipaddress.IPv4Address(host)
        port = int(port_text)
    except ValueError as exc:
        raise TelemetryError(
            f"zenoh endpoint {value!r}: expected tcp/127.0.0.1:<port> ({exc})"
        ) from exc
    if not address.is_loopback:
        raise TelemetryError(f"zenoh endpoint {value!r}: {address} is not a loopback address")
    if not 1 <= port <= 65535:
        raise TelemetryError(f"zenoh endpoint {value!r}: port {port} outside 1..65535")
    return f"tcp/{address}:{port}"


def zenoh_settings(listen: Sequence[str] = (), connect: Sequence[str] = ()) -> dict[str, object]:
    """The configuration keys and values (JSON-ready) for these endpoints."""
    listen_endpoints = [loopback_endpoint(v) for v in listen]
    connect_endpoints = [loopback_endpoint(v) for v in connect]
    if not listen_endpoints and not connect_endpoints:
        raise TelemetryError("zenoh: give at least one --zenoh-listen or --zenoh-connect endpoint")
    return {
        "mode": "peer",
        "listen/endpoints": listen_endpoints,
        "connect/endpoints": connect_endpoints,
        "scouting/multicast/enabled": False,
        "scouting/gossip/enabled": False,
    }


def zenoh_config(listen: Sequence[str] = (), connect: Sequence[str] = ()) -> zenoh.Config:
    """A ``zenoh.Config`` from ``--zenoh-listen`` / ``--zenoh-connect`` values."""
    import zenoh

    config = zenoh.Config()
    for key, value in zenoh_settings(listen, connect).items():
        config.insert_json5(key, json.dumps(value))
    return config
