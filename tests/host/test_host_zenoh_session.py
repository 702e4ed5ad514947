"""The host's Zenoh configuration: peer mode, explicit endpoints, no scouting, same keys."""

from __future__ import annotations

import pytest
from host_fakes import endpoint, free_port

from firmware_py.telemetry import zenoh_config as runtime_config
from host.errors import EndpointError, SessionError
from host.zenoh_session import (
    DEFAULT_ENDPOINT,
    describe_endpoints,
    open_session,
    parse_endpoint,
    schema_key,
    session_settings,
    telemetry_key,
)


def test_settings_mirror_the_runtime_loopback_config() -> None:
    host = session_settings(connect=["tcp/127.0.0.1:7447"])
    runtime = runtime_config.zenoh_settings(connect=["tcp/127.0.0.1:7447"])
    for key, value in runtime.items():
        assert host[key] == value  # mode peer, explicit endpoints, multicast and gossip off
    assert host["listen/endpoints"] == []  # never every interface
    assert host["connect/exit_on_failure"] is False  # keep retrying: the robot may come later
    assert DEFAULT_ENDPOINT == "tcp/127.0.0.1:7447"


def test_keys_are_the_runtime_keys() -> None:
    for robot in ("strider", "rig-2", "a_b"):
        assert telemetry_key(robot) == runtime_config.telemetry_key(robot)
        assert schema_key(robot) == runtime_config.schema_key(robot)
    with pytest.raises(EndpointError, match="robot name"):
        telemetry_key("a/*")


def test_endpoint_forms() -> None:
    assert parse_endpoint("7447") == "tcp/127.0.0.1:7447"
    assert parse_endpoint(" 127.0.0.1:80 ") == "tcp/127.0.0.1:80"
    # A robot on the desk's network is reached only when its address is given explicitly.
    assert parse_endpoint("tcp/192.168.1.20:7447") == "tcp/192.168.1.20:7447"
    assert describe_endpoints(["7000"], ["7001"]) == (
        "tcp/127.0.0.1:7001, listening on tcp/127.0.0.1:7000"
    )


@pytest.mark.parametrize(
    "value",
    ["tcp/0.0.0.0:7447", "tcp/224.0.0.224:7446", "tcp/255.255.255.255:1", "udp/127.0.0.1:7447",
     "localhost:7447", "tcp/[::1]:7447", "tcp/127.0.0.1:0", "tcp/127.0.0.1:http"],
)  # fmt: skip
def test_wildcard_multicast_and_other_protocols_are_refused(value: str) -> None:
    with pytest.raises(EndpointError, match="zenoh endpoint"):
        session_settings(listen=[value])


def test_no_endpoint_is_refused() -> None:
    with pytest.raises(EndpointError, match="at least one"):
        session_settings()


def test_a_busy_listen_port_is_a_session_error_naming_it() -> None:
    port = free_port()
    first = open_session(listen=[endpoint(port)])
    try:
        with pytest.raises(SessionError, match=f"127.0.0.1:{port}"):
            open_session(listen=[endpoint(port)])
    finally:
        first.close()
