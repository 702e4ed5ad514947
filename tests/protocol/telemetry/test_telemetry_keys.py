"""The telemetry's Zenoh names and endpoint rule, shared by the robot and the host."""

from __future__ import annotations

import pytest

from protocol.telemetry.keys import TelemetryNameError, parse_endpoint, schema_key, telemetry_key


def test_keys_name_the_robot() -> None:
    assert telemetry_key("strider-1") == "strider/strider-1/telemetry"
    assert schema_key("s_2") == "strider/s_2/telemetry/schema"
    with pytest.raises(TelemetryNameError, match="robot name 'a/b'"):
        telemetry_key("a/b")


@pytest.mark.parametrize(("value", "endpoint"), [
    ("7447", "tcp/127.0.0.1:7447"),
    ("127.0.0.1:7000", "tcp/127.0.0.1:7000"),
    (" tcp/192.168.1.20:7447 ", "tcp/192.168.1.20:7447"),
])
def test_endpoints_are_tcp_unicast_ipv4(value: str, endpoint: str) -> None:
    assert parse_endpoint(value) == endpoint


@pytest.mark.parametrize(("value", "why"), [
    ("udp/127.0.0.1:7447", "only tcp/"),
    ("tcp/0.0.0.0:7447", "not a unicast"),
    ("tcp/224.0.0.224:7447", "not a unicast"),
    ("tcp/255.255.255.255:7447", "not a unicast"),
    ("tcp/localhost:7447", "expected tcp/<IPv4 address>"),
    ("tcp/127.0.0.1:0", "outside 1..65535"),
])
def test_anything_else_is_refused_naming_the_value(value: str, why: str) -> None:
    with pytest.raises(TelemetryNameError, match=why) as info:
        parse_endpoint(value)
    assert repr(value) in str(info.value)
