"""The subscriber: never blocks the robot, checks versions, waits politely, survives restarts.

Every session is on its own free loopback port with scouting off; every loop is bounded.
"""

from __future__ import annotations

from types import SimpleNamespace

from host_fakes import (
    FakeRobot,
    collect,
    endpoint,
    free_port,
    wait_until,
    walk_records,
    with_version,
)

from host.subscriber import TelemetrySubscriber
from protocol.telemetry import SCHEMA_VERSION, TelemetrySchema, peek_header


def sample(data: bytes) -> SimpleNamespace:
    """What Zenoh hands the callback: ``sample.payload.to_bytes()``."""
    return SimpleNamespace(payload=SimpleNamespace(to_bytes=lambda: data))


def test_the_callback_only_queues_and_drops_the_oldest_when_full() -> None:
    sub = TelemetrySubscriber("strider", connect=[endpoint(free_port())], capacity=8)
    records = walk_records(20)
    for data in records:
        sub._on_sample(sample(data))  # no session needed: the callback touches only the deque
    stats = sub.stats()
    assert (stats.received, stats.dropped, stats.accepted) == (20, 12, 0)
    taken = sub.poll()
    assert [data for _, data in taken] == records[-8:]  # the newest 8, in order
    stats = sub.stats()
    assert stats.accepted == 8 and stats.missing_cycles == 0  # drops are counted as drops


def test_latest_keeps_only_the_newest_record() -> None:
    sub = TelemetrySubscriber("strider", connect=[endpoint(free_port())], capacity=64)
    records = walk_records(10)
    for data in records:
        sub._on_sample(sample(data))
    schema, newest = sub.latest()
    assert newest == records[-1] and schema == TelemetrySchema()
    assert sub.latest() is None and sub.stats().accepted == 10


def test_without_a_publisher_it_says_where_it_waits() -> None:
    port = free_port()
    with TelemetrySubscriber("rig", connect=[endpoint(port)]) as sub:
        assert sub.poll() == []
        assert sub.status() == (
            f"waiting for telemetry on strider/rig/telemetry at tcp/127.0.0.1:{port} ..."
        )
        assert sub.fetch_description(timeout_s=0.1) is None


def test_a_schema_mismatch_names_both_versions() -> None:
    port = free_port()
    records = [with_version(d, SCHEMA_VERSION + 1) for d in walk_records(5)]
    with FakeRobot(port, "rig") as robot, TelemetrySubscriber(
        "rig", connect=[endpoint(port)]
    ) as sub:
        assert wait_until(robot.matched)
        robot.push(records)
        assert wait_until(lambda: (sub.poll(), sub.stats().refused)[1] == 5)
        status = sub.status()
    assert f"publishes version {SCHEMA_VERSION + 1}" in status
    assert f"decodes version {SCHEMA_VERSION}" in status


def test_records_arrive_byte_identical_and_the_description_is_fetched() -> None:
    port = free_port()
    with FakeRobot(port, "rig") as robot, TelemetrySubscriber(
        "rig", connect=[endpoint(port)]
    ) as sub:
        assert wait_until(robot.matched)
        robot.push(walk_records(200))
        got: list[bytes] = []
        assert collect(sub, got, 200)
        description = sub.fetch_description(timeout_s=2.0)
        assert sub.status().startswith("receiving strider/rig/telemetry")
    assert got == robot.sent
    assert TelemetrySchema.from_description(description) == TelemetrySchema()


def test_it_survives_the_publisher_restarting() -> None:
    port = free_port()
    with TelemetrySubscriber("rig", connect=[endpoint(port)]) as sub:
        got: list[bytes] = []
        for run in range(2):  # start, stop, start again on the same port
            with FakeRobot(port, "rig") as robot:
                assert wait_until(robot.matched, timeout_s=15.0), f"run {run}: not reconnected"
                robot.push(walk_records(50))
                assert collect(sub, got, 50 * (run + 1))
        stats = sub.stats()
    assert [peek_header(d)["cycle"] for d in got] == list(range(50)) * 2
    assert stats.restarts == 1 and stats.missing_cycles == 0 and stats.dropped == 0
