"""``strider replay``: the recording goes out again byte for byte, with its schema queryable,
and the dashboard of the replayed stream matches the checked-in snapshot."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest
from host_fakes import (
    SNAPSHOT_CYCLE,
    check_snapshot,
    collect,
    endpoint,
    free_port,
    recorded,
    snapshot_text,
)

from host.errors import HostError
from host.replay import ReplayOptions, replay
from host.subscriber import TelemetrySubscriber
from host.zenoh_session import open_session, schema_key
from protocol.telemetry import TelemetrySchema, decode
from tools import cli


def write_recording(tmp_path: Path, count: int) -> tuple[Path, list[bytes]]:
    raw = recorded(tmp_path, count)  # tmp_path/walk.mcap, the snapshot walk
    return tmp_path / "walk.mcap", raw


def fetch_description(port: int) -> bytes | None:
    """Ask the replay's queryable from a session without any subscriber (bounded)."""
    session = open_session(connect=[endpoint(port)])
    try:
        for _ in range(50):
            for reply in session.get(schema_key("strider"), timeout=0.2):
                if reply.ok is not None:
                    return reply.ok.payload.to_bytes()
        return None
    finally:
        session.close()


def test_replayed_stream_equals_the_recording_and_matches_the_snapshot(tmp_path: Path) -> None:
    path, raw = write_recording(tmp_path, SNAPSHOT_CYCLE + 1)
    port = free_port()
    out: dict = {}
    argv = ["replay", str(path), "--listen", endpoint(port), "--speed", "4", "--wait", "20"]
    thread = threading.Thread(target=lambda: out.setdefault("rc", cli.main(argv)))
    thread.start()
    try:
        description = fetch_description(port)  # the replay still waits for a subscriber
        with TelemetrySubscriber("strider", connect=[endpoint(port)]) as sub:
            got: list[bytes] = []
            assert collect(sub, got, len(raw), timeout_s=30.0)
    finally:
        thread.join(timeout=30.0)
    assert out["rc"] == 0
    assert TelemetrySchema.from_description(description) == TelemetrySchema()
    assert got == raw
    check_snapshot(snapshot_text(decode(TelemetrySchema(), got[SNAPSHOT_CYCLE])))


def test_replay_under_another_robot_name_and_a_record_bound(tmp_path: Path) -> None:
    path, raw = write_recording(tmp_path, 40)
    port = free_port()
    with TelemetrySubscriber("twin", connect=[endpoint(port)]) as sub:
        report = replay(ReplayOptions(path, speed=50.0, listen=(endpoint(port),), robot="twin",
                                      wait_subscriber_s=20.0, max_records=25))  # fmt: skip
        got: list[bytes] = []
        assert collect(sub, got, 25)
    assert report.subscriber_matched and report.key == "strider/twin/telemetry"
    assert report.records_published == 25 and got == raw[:25]


def test_a_bad_speed_and_a_bad_file_are_clear_errors(tmp_path: Path) -> None:
    path, _ = write_recording(tmp_path, 5)
    with pytest.raises(HostError, match="speed"):
        replay(ReplayOptions(path, speed=0.0))
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file")
    with pytest.raises(HostError, match=r"junk\.mcap"):
        replay(ReplayOptions(junk, listen=(endpoint(free_port()),)))
