"""The host's Zenoh session: peer mode, explicit TCP endpoints, no scouting of any kind.

This mirrors the runtime's configuration (``firmware_py.telemetry.zenoh_config``) without
importing it: mode ``peer``, ``listen/endpoints`` and ``connect/endpoints`` always set
explicitly (an empty list included, since a peer's default is to listen on every interface),
``scouting/multicast/enabled`` and ``scouting/gossip/enabled`` false. A connecting session keeps
retrying in the background (``connect/exit_on_failure`` false, retry every 0.25..1 s), so a
host started before the robot, or a robot that restarts, is picked up without a restart.

Endpoints default to loopback (``tcp/127.0.0.1:7447``). Watching a robot from a second
machine needs its unicast address given explicitly (``--connect tcp/192.168.1.20:7447``);
wildcard, multicast and broadcast addresses and non-TCP protocols are always refused.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import TYPE_CHECKING

from host.errors import EndpointError, SessionError
from protocol.telemetry import keys

if TYPE_CHECKING:
    import zenoh

DEFAULT_PORT = 7447
DEFAULT_ENDPOINT = f"tcp/127.0.0.1:{DEFAULT_PORT}"
"""Where the runtime listens unless told otherwise, and where the host connects by default."""

CONNECT_RETRY = {"period_init_ms": 250, "period_max_ms": 1000, "period_increase_factor": 2}
"""Background reconnection of ``connect`` endpoints: first retry after 0.25 s, then up to 1 s."""

def telemetry_key(robot: str) -> str:
    """``strider/<robot>/telemetry``: the key of the telemetry records
    (:func:`protocol.telemetry.keys.telemetry_key`)."""
    try:
        return keys.telemetry_key(robot)
    except keys.TelemetryNameError as exc:
        raise EndpointError(str(exc)) from exc


def schema_key(robot: str) -> str:
    """``strider/<robot>/telemetry/schema``: the queryable answering the schema description."""
    return telemetry_key(robot) + "/schema"


def parse_endpoint(value: str) -> str:
    """``tcp/A.B.C.D:PORT`` from ``tcp/HOST:PORT``, ``HOST:PORT`` or ``PORT`` (host 127.0.0.1).

    HOST must be a unicast IPv4 address (:func:`protocol.telemetry.keys.parse_endpoint`);
    anything else raises :class:`EndpointError` naming the value.
    """
    try:
        return keys.parse_endpoint(value)
    except keys.TelemetryNameError as exc:
        raise EndpointError(str(exc)) from exc


def session_settings(
    listen: Sequence[str] = (), connect: Sequence[str] = ()
) -> dict[str, object]:
    """The configuration keys and values (JSON-ready) for these endpoints."""
    listen_endpoints = [parse_endpoint(v) for v in listen]
    connect_endpoints = [parse_endpoint(v) for v in connect]
    if not listen_endpoints and not connect_endpoints:
        raise EndpointError("zenoh: give at least one --listen or --connect endpoint")
    return {
        "mode": "peer",
        "listen/endpoints": listen_endpoints,
        "connect/endpoints": connect_endpoints,
        "connect/exit_on_failure": False,
        "connect/retry": dict(CONNECT_RETRY),
        "scouting/multicast/enabled": False,
        "scouting/gossip/enabled": False,
    }


def session_config(listen: Sequence[str] = (), connect: Sequence[str] = ()) -> zenoh.Config:
    """A ``zenoh.Config`` with :func:`session_settings` applied."""
    import zenoh

    config = zenoh.Config()
    for key, value in session_settings(listen, connect).items():
        config.insert_json5(key, json.dumps(value))
    return config


def open_session(listen: Sequence[str] = (), connect: Sequence[str] = ()) -> zenoh.Session:
    """Open a session; :class:`SessionError` naming the endpoints if Zenoh refuses."""
    import zenoh

    config = session_config(listen, connect)
    try:
        return zenoh.open(config)
    except zenoh.ZError as exc:
        raise SessionError(
            f"cannot open zenoh with listen {list(listen)} connect {list(connect)}: {exc}"
        ) from exc


def describe_endpoints(listen: Sequence[str] = (), connect: Sequence[str] = ()) -> str:
    """``tcp/127.0.0.1:7447`` (connect) or ``listening on tcp/...`` for messages."""
    parts = [parse_endpoint(v) for v in connect]
    parts += [f"listening on {parse_endpoint(v)}" for v in listen]
    return ", ".join(parts)
