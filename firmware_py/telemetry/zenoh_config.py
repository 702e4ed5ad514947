"""Zenoh session configuration for telemetry: loopback only, no scouting, explicit endpoints.

The project never lets Zenoh pick interfaces: mode ``peer``, ``listen/endpoints`` and
``connect/endpoints`` set from ``--zenoh-listen`` / ``--zenoh-connect`` (both explicitly, an
empty list included, since a peer's default is to listen on every interface), and multicast and
gossip scouting switched off. Endpoints are ``tcp/<IPv4>:<port>``: loopback by default; a
robot that must be watched from a second machine is given its own unicast address explicitly
(``--zenoh-listen tcp/192.168.1.20:7447``). Wildcard (``0.0.0.0``), multicast and broadcast
addresses, names and other protocols are always refused, so nothing is ever discovered or
exposed on an interface nobody named.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import TYPE_CHECKING

from firmware_py.telemetry.errors import TelemetryError
from protocol.telemetry import keys

if TYPE_CHECKING:
    import zenoh

def telemetry_key(robot: str) -> str:
    """``strider/<robot>/telemetry``: the key of the telemetry records
    (:func:`protocol.telemetry.keys.telemetry_key`)."""
    try:
        return keys.telemetry_key(robot)
    except keys.TelemetryNameError as exc:
        raise TelemetryError(str(exc)) from exc


def schema_key(robot: str) -> str:
    """``strider/<robot>/telemetry/schema``: the queryable answering the schema description."""
    return telemetry_key(robot) + "/schema"


def telemetry_endpoint(value: str) -> str:
    """``tcp/A.B.C.D:PORT`` from ``tcp/HOST:PORT``, ``HOST:PORT`` or ``PORT`` (host 127.0.0.1).

    HOST must be a unicast IPv4 address (:func:`protocol.telemetry.keys.parse_endpoint`);
    anything else raises :class:`TelemetryError` naming the value.
    """
    try:
        return keys.parse_endpoint(value)
    except keys.TelemetryNameError as exc:
        raise TelemetryError(str(exc)) from exc


def zenoh_settings(listen: Sequence[str] = (), connect: Sequence[str] = ()) -> dict[str, object]:
    """The configuration keys and values (JSON-ready) for these endpoints."""
    listen_endpoints = [telemetry_endpoint(v) for v in listen]
    connect_endpoints = [telemetry_endpoint(v) for v in connect]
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
