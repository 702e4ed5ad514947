"""Telemetry over Zenoh on loopback: byte-identical delivery, schema query, never blocking.

Every session uses explicit ``tcp/127.0.0.1`` endpoints on a port of its own with scouting off.
Loops are bounded in count; every session is closed and every thread joined.
"""

from __future__ import annotations

import socket
import threading
import time

import pytest
import zenoh

from firmware_py.telemetry.errors import TelemetryError
from firmware_py.telemetry.publisher import TelemetryPublisher
from firmware_py.telemetry.ring import DropPolicy, Ring
from firmware_py.telemetry.zenoh_config import (
    schema_key,
    telemetry_endpoint,
    telemetry_key,
    zenoh_config,
    zenoh_settings,
)
from protocol.telemetry import TelemetryRecord, TelemetrySchema, TimeBase, peek_header

SCHEMA = TelemetrySchema(20, 3)


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def record_bytes(record: TelemetryRecord, cycle: int) -> bytes:
    record.views["cycle"][0] = cycle
    record.views["joint_position_rad"][:] = cycle * 1e-3
    record.views["time_ns"][0] = cycle * 5_000_000
    return bytes(record.buffer)


class Subscriber:
    """A host-side session connected to ``port``, collecting payloads (optionally slowly)."""

    def __init__(self, port: int, robot: str, delay_s: float = 0.0, slow_samples: int = 0):
        self.session = zenoh.open(zenoh_config(connect=[f"tcp/127.0.0.1:{port}"]))
        self.payloads: list[bytes] = []
        self.delay_s = delay_s
        self.slow_samples = slow_samples
        self.sub = self.session.declare_subscriber(telemetry_key(robot), self._on_sample)

    def _on_sample(self, sample: zenoh.Sample) -> None:
        self.payloads.append(sample.payload.to_bytes())
        if len(self.payloads) <= self.slow_samples:
            time.sleep(self.delay_s)  # a slow consumer (bounded: only the first few samples)

    def close(self) -> None:
        self.sub.undeclare()
        self.session.close()


def test_settings_are_loopback_peer_without_scouting() -> None:
    assert zenoh_settings(listen=["tcp/127.0.0.1:7501"], connect=["7502"]) == {
        "mode": "peer",
        "listen/endpoints": ["tcp/127.0.0.1:7501"],
        "connect/endpoints": ["tcp/127.0.0.1:7502"],
        "scouting/multicast/enabled": False,
        "scouting/gossip/enabled": False,
    }
    assert zenoh_settings(connect=["127.0.0.2:9"])["listen/endpoints"] == []  # never all NICs
    assert telemetry_endpoint(" 127.0.0.1:80 ") == "tcp/127.0.0.1:80"
    assert telemetry_endpoint("7447") == "tcp/127.0.0.1:7447"  # loopback unless told otherwise


def test_an_explicit_unicast_robot_address_is_accepted_for_a_second_machine() -> None:
    settings = zenoh_settings(listen=["tcp/192.168.1.5:7447"])
    assert settings["listen/endpoints"] == ["tcp/192.168.1.5:7447"]
    assert settings["scouting/multicast/enabled"] is False


@pytest.mark.parametrize(
    "endpoint",
    ["tcp/0.0.0.0:7447", "tcp/224.0.0.224:7447", "tcp/255.255.255.255:7447",
     "udp/127.0.0.1:7447", "localhost:7447", "tcp/[::1]:7447", "tcp/127.0.0.1:0",
     "tcp/127.0.0.1:http"],
)  # fmt: skip
def test_wildcard_multicast_broadcast_names_and_bad_ports_are_refused(endpoint: str) -> None:
    with pytest.raises(TelemetryError, match="zenoh endpoint"):
        zenoh_settings(listen=[endpoint])


def test_no_endpoint_is_refused_and_keys_are_checked() -> None:
    with pytest.raises(TelemetryError, match="at least one"):
        zenoh_settings()
    assert telemetry_key("strider-1") == "strider/strider-1/telemetry"
    assert schema_key("r") == "strider/r/telemetry/schema"
    with pytest.raises(TelemetryError, match="robot name"):
        telemetry_key("a/*")


def test_records_arrive_byte_identical_and_the_schema_can_be_queried() -> None:
    port = free_port()
    ring = Ring(SCHEMA.record_size, 64, DropPolicy.OLDEST)
    record = TelemetryRecord(SCHEMA, TimeBase.SIM)
    sent: dict[int, bytes] = {}
    with TelemetryPublisher(ring, SCHEMA, "rig", listen=[f"tcp/127.0.0.1:{port}"]) as publisher:
        host = Subscriber(port, "rig")
        try:
            for cycle in range(1500):  # until 100 records have arrived (bounded)
                sent[cycle] = record_bytes(record, cycle)
                assert ring.push(sent[cycle])
                time.sleep(0.002)
                if len(host.payloads) >= 100:
                    break
            replies = list(host.session.get(schema_key("rig"), timeout=5.0))
        finally:
            host.close()
    assert len(host.payloads) >= 100
    cycles = [peek_header(p)["cycle"] for p in host.payloads]
    assert cycles == sorted(cycles)  # in order
    for payload, cycle in zip(host.payloads, cycles, strict=True):
        assert payload == sent[cycle]
    assert len(replies) == 1
    described = TelemetrySchema.from_description(replies[0].ok.payload.to_bytes())
    assert described == SCHEMA
    assert publisher.errors == 0 and publisher.published >= 100


def produce(ring: Ring, count: int) -> int:
    """The control loop's side: only copies into the ring (returns the records accepted)."""
    record = TelemetryRecord(SCHEMA, TimeBase.SIM)
    accepted = 0
    for cycle in range(count):
        accepted += ring.push(record_bytes(record, cycle))
    return accepted


def test_producer_never_blocks_without_a_subscriber() -> None:
    port = free_port()
    ring = Ring(SCHEMA.record_size, 32, DropPolicy.OLDEST)
    publisher = TelemetryPublisher(ring, SCHEMA, "alone", listen=[f"tcp/127.0.0.1:{port}"])
    publisher.start()
    try:
        assert produce(ring, 5000) == 5000
    finally:
        publisher.stop()
    assert ring.pushed == 5000
    assert publisher.published + ring.dropped == 5000  # nothing left behind, nothing waited
    assert publisher.errors == 0


def test_producer_and_publisher_never_block_on_a_slow_subscriber() -> None:
    port = free_port()
    ring = Ring(SCHEMA.record_size, 32, DropPolicy.OLDEST)
    publisher = TelemetryPublisher(ring, SCHEMA, "slow", listen=[f"tcp/127.0.0.1:{port}"])
    publisher.start()
    host = Subscriber(port, "slow", delay_s=0.02, slow_samples=25)
    try:
        for _ in range(200):  # wait (bounded) until the subscriber is reached
            ring.push(record_bytes(TelemetryRecord(SCHEMA), 0))
            time.sleep(0.005)
            if host.payloads:
                break
        assert host.payloads, "subscriber never reached"
        assert produce(ring, 5000) == 5000
        publisher_thread_alive = publisher._thread is not None and publisher._thread.is_alive()
    finally:
        publisher.stop()
        host.close()
    assert publisher_thread_alive
    assert publisher.published + ring.dropped == ring.pushed
    assert len(host.payloads) <= publisher.published
    assert not any(t.name == "telemetry-publisher" for t in threading.enumerate())


def test_stop_joins_and_can_be_called_twice() -> None:
    port = free_port()
    ring = Ring(SCHEMA.record_size, 4)
    publisher = TelemetryPublisher(ring, SCHEMA, "twice", listen=[f"127.0.0.1:{port}"])
    publisher.start()
    with pytest.raises(TelemetryError, match="already started"):
        publisher.start()
    publisher.stop()
    publisher.stop()
    assert publisher._thread is None and publisher._session is None


def test_a_busy_port_is_a_clear_error() -> None:
    port = free_port()
    ring = Ring(SCHEMA.record_size, 4)
    with TelemetryPublisher(ring, SCHEMA, "first", listen=[f"tcp/127.0.0.1:{port}"]):
        second = TelemetryPublisher(ring, SCHEMA, "second", listen=[f"tcp/127.0.0.1:{port}"])
        with pytest.raises(TelemetryError, match=f"127.0.0.1:{port}"):
            second.start()
        assert second._session is None and second._thread is None
